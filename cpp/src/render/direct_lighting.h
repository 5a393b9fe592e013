// Light sampling shared by every surface model: one LightSample per light
// with its shadow ray already traced, so that the plain BRDF and the groove
// kernel only differ in how they turn the samples into radiance.
#pragma once
#include <embree3/rtcore.h>

#include <cstdint>

#include "core/rng.h"
#include "render/interaction.h"
#include "scene/scene.h"

namespace furrow {

// Fills out[0..n) with one sample of each light that reaches si (unoccluded
// by the scene and above the geometric surface); returns n. out must hold
// scene.lightCount() entries. Area and dome lights draw their sample
// positions from rng; a pixel's samples average them (--spp converges).
// deltaMask (when not null) receives the hard-shadow signature of si: bit j
// set when the j-th light (scene order, j < 32) is a delta light (a point,
// a sharp distant light) whose shadow ray is unoccluded. Those rays are the
// same whatever rng draws, so deltaLightMask gives the same bits.
// keepOccluded: samples whose shadow ray is blocked are kept too, marked
// LightSample::occluded (a grooved surface re-traces them from its facets).
int sampleLights(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si, Rng& rng,
                 LightSample* out, uint64_t& shadowRays, uint32_t* deltaMask = nullptr,
                 bool keepOccluded = false);

// Whether the segment from p (offset along the geometric normal ng against
// self-intersection, as every shadow ray's origin) along the unit dir meets
// the scene before tfar (infinite: anywhere). Counts one shadow ray.
bool shadowRayBlocked(RTCScene rtc, const Vec3d& p, const Vec3d& ng, const Vec3d& dir,
                      double tfar, uint64_t& shadowRays);

// The same with multiple importance sampling for a plain surface of material
// m (Veach's power heuristic): each light's sample is weighted against the
// density of m's BSDF sampling, and one BSDF-sampled direction, traced once,
// adds what it finds on each light (area, sphere, soft distant and dome
// lights) weighted against the light's density. Glossy reflections of large
// lights converge much faster. out must hold 2 scene.lightCount() entries.
int sampleLightsMis(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si,
                    const PreviewSurface& m, Rng& rng, LightSample* out, uint64_t& shadowRays,
                    uint32_t* deltaMask = nullptr);

// The hard-shadow signature of si alone (sampleLights' deltaMask), tracing
// only the delta lights' shadow rays: for pixels whose shading is not
// rendered (the apron of a bucket).
uint32_t deltaLightMask(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si,
                        uint64_t& shadowRays);

// UsdPreviewSurface response of a smooth surface with normal si.ns
// (occluded samples skipped).
Rgb shadePlain(const PreviewSurface& m, const SurfaceInteraction& si, const LightSample* lights,
               int n);

// What a ray that leaves the scene sees: the visible dome lights.
Rgb background(const Scene& scene, const Vec3d& dir);

// What a reflected ray from org along dir sees of the lights before it
// meets a surface at distance tHit (infinite: it leaves the scene and sees
// the dome lights too), scaled by each light's inputs:specular.
Rgb lightsSeenAlong(const Scene& scene, const Vec3d& org, const Vec3d& dir, double tHit);

}  // namespace furrow
