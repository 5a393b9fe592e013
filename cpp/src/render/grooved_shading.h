// The bridge between the renderer (world space) and the groove kernel
// (texture space): builds the footprint query at a hit, runs the kernel and
// evaluates each facet's UsdPreviewSurface with its own normal (4.4).
#pragma once
#include "grooves/footprint_kernel.h"
#include "render/interaction.h"
#include "scene/scene.h"

namespace furrow {

// Returns the radiance of the footprint; `plain` tells whether no groove
// affected it (then the base surface was shaded).
Rgb shadeGrooved(const Scene& scene, const GrooveSurface& surface, const EffectPlan& plan,
                 const SurfaceInteraction& si, const LightSample* lights, int n,
                 GrooveScratch& scratch, GrooveCounters& counters);

// The groove AOVs of a footprint, seen from the viewer (no lights).
struct GrooveAov {
  double coverage = 0;  // sum of the visible ratios of groove (not ground) facets
  int facet = -1;       // profile facet index with the largest visible ratio
  int path = -1;        // the found groove whose nearest point is closest to the centre
};
GrooveAov grooveAov(const Scene& scene, const GrooveSurface& surface, const EffectPlan& plan,
                    const SurfaceInteraction& si, GrooveScratch& scratch,
                    GrooveCounters& counters);

}  // namespace furrow
