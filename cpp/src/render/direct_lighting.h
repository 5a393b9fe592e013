// Light sampling shared by every surface model: one LightSample per light
// with its shadow ray already traced, so that the plain BRDF and the groove
// kernel only differ in how they turn the samples into radiance.
#pragma once
#include <embree3/rtcore.h>

#include <cstdint>

#include "render/interaction.h"
#include "scene/scene.h"

namespace furrow {

// Fills out[0..n) with the lights that reach si (unoccluded by the scene and
// above the geometric surface); returns n. out must hold
// scene.distantLights.size() + scene.pointLights.size() entries.
int sampleLights(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si,
                 LightSample* out, uint64_t& shadowRays);

// UsdPreviewSurface response of a smooth surface with normal si.ns.
Rgb shadePlain(const PreviewSurface& m, const SurfaceInteraction& si, const LightSample* lights,
               int n);

}  // namespace furrow
