// The bridge between the renderer (world space) and the groove kernel
// (texture space): builds the footprint query at a hit, runs the kernel and
// evaluates each facet's UsdPreviewSurface with its own normal (4.4), its
// material (textures included) evaluated once per footprint.
#pragma once
#include <embree3/rtcore.h>

#include <cstdint>

#include "grooves/footprint_kernel.h"
#include "render/footprint_materials.h"
#include "render/interaction.h"
#include "scene/scene.h"

namespace furrow {

// The footprint's radiance from the direct lights (section 4.4, and 6.1 for
// the facets that mirror facets show). `plain`: no groove affects the
// footprint (nothing was shaded; the caller shades the base surface).
// Section 6.2 is the caller's: scratch.beams.escapes lists the parts whose
// chains leave the surface, their directions already in world space.
// `bounces`: specular bounces before this footprint (of the budget).
// `filter`: the pixel filter weighing the footprint (GrooveQuery::filter).
// `ddx`, `ddy`: how the view ray's direction changes over the footprint's
// half-axes si.dpdx, si.dpdy (the differential rays' minus the ray's; 0 for
// an orthographic camera): a facet seen off the footprint's centre is seen
// and lit along its own rays (FacetContribution::seenSum).
// `lights` holds the samples occluded at si too (LightSample::occluded):
// facets below the surface trace their own shadow rays in rtc (counted in
// shadowRays). `rng`: the pixel's stream, that glossy lobes are sampled
// from (6.3).
struct GroovedRadiance {
  Rgb radiance;
  bool plain = true;
};
GroovedRadiance shadeGrooved(const Scene& scene, const GrooveSurface& surface,
                             const GrooveSettings& settings, const EffectPlan& plan,
                             const SurfaceInteraction& si, const PixelFilter* filter,
                             const Vec3d& ddx, const Vec3d& ddy, const LightSample* lights,
                             int n, int bounces, Rng& rng, RTCScene rtc,
                             GrooveScratch& scratch, FootprintMaterials& materials,
                             GrooveCounters& counters, uint64_t& shadowRays);

// The groove AOVs of a footprint, seen from the viewer (no lights).
struct GrooveAov {
  double coverage = 0;  // sum of the visible ratios of groove (not ground) facets
  int facet = -1;       // profile facet index with the largest visible ratio
  int path = -1;        // the found groove whose nearest point is closest to the centre
};
GrooveAov grooveAov(const GrooveSurface& surface, const GrooveSettings& settings,
                    const EffectPlan& plan, const SurfaceInteraction& si, GrooveScratch& scratch,
                    GrooveCounters& counters);

}  // namespace furrow
