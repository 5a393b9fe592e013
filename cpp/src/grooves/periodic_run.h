// Bounded cost per footprint on a periodic run (docs/grooves.md, cost per
// footprint): a uniform array's copies inside a footprint are one period
// repeated, so one interior period is clipped, occluded (4.2-4.3) and
// weighed once for all of them, and only the run's two ends are evaluated
// copy by copy. Also declares the steps of a group's evaluation that
// footprint_kernel.cpp and periodic_run.cpp share.
#pragma once
#include <vector>

#include "grooves/footprint_kernel.h"

namespace furrow {

// One group's cross-section plane and footprint segment (4.2).
struct SectionFrame {
  Vec2d T0, B0;                            // the reference groove's tangent, B = W x T
  double s0 = 0, s1 = 0;                   // footprint segment S
  const FootprintWeight* weight = nullptr; // S weighed as the projected box filter, or uniform
  double tView = 0;                        // view slope (of the flipped section when inside)
  double reach = 0;                        // (h + d) tan: how far occlusion reaches along B
  bool inside = false;                     // viewed from within the solid (section 6)
};

// 4.3 for one direction: the visible intervals of every facet, or all of
// every facet when nothing can be occluded from there (no sweep at all).
// Returns whether a sweep was made.
bool occlusionIntervals(const UnifiedSection& sec, double t, bool enabled,
                        std::vector<FacetInterval>& out);

// 4.3-4.4 on section sec: s.ratios = r_view per facet, then r_lit per
// light (light-major, facetCount() apart). With spans (same layout, or
// null) also each facet's visible (and lit) x-interval before the clip to
// S (facetSpans).
void sectionRatios(const UnifiedSection& sec, const SectionFrame& f, const GrooveQuery& q,
                   const EffectPlan& plan, GrooveScratch& s, GrooveCounters& counters,
                   FacetInterval* spans);

// 4.4: facet i of sec with ratios r[0] (view) and r[stride (k + 1)] (light
// k) into the contributions from `first` on, as a facet of `profile`
// (mirrored or not), or of the ground for profile -1. False (nothing
// added) when every ratio is 0. A periodic run's period stands for
// `copies` copies of the facet, `pitch` apart along B (where it is seen).
bool addSectionFacet(const GrooveSurface& surf, const UnifiedSection& sec, int i,
                     const SectionFrame& f, int32_t profile, bool mirrored, const double* r,
                     size_t stride, const GrooveQuery& q, double weight, size_t first,
                     GrooveScratch& s, long copies = 1, double pitch = 0);

// The group s.group = {one run} (FoundGroove::array >= 0) evaluated once
// per period: adds its contributions times `weight`, sets coverage (sum
// of r_view over groove facets, unweighted) and returns true; false,
// having done nothing, where the shortcut does not apply (viewed from
// inside, specular facets with indirect light on, or too few copies
// between the ends for it to pay); the caller then expands the run.
bool evaluatePeriodicRun(const GrooveSurface& surf, const GrooveSettings& settings,
                         const EffectPlan& plan, const GrooveQuery& q, const SectionFrame& f,
                         double weight, GrooveScratch& s, GrooveCounters& counters,
                         double& coverage);

}  // namespace furrow
