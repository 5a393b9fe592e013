// Cross-sections in the (b, w) plane of a path frame (paper section 3):
// b = signed offset along B, w = height along W (negative = into the surface).
// Pure 2-D value types shared by footprint clipping (4.2) and occlusion (4.3).
#pragma once
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace furrow {

// Where a facet of a unified cross-section came from: a facet of one groove's
// profile, or the ground (the base surface between and around grooves).
struct FacetSource {
  int32_t groove = -1;  // index of the groove in the footprint, -1 = ground
  int32_t facet = -1;   // facet index within that groove's profile
};

// One groove placed on the common cross-section plane: its profile points
// already scaled, mirrored if its tangent opposes the reference tangent, and
// translated so that b is measured from the footprint centre.
struct PlacedProfile {
  const Vec2d* points = nullptr;  // (b, w), b non-decreasing
  int count = 0;
  int32_t groove = 0;             // written into FacetSource::groove
  bool mirrored = false;          // facet k of the placed points is facet count-2-k of the profile
};

// A unified cross-section (paper 4.2, figure 5b): a polyline over b, from
// the left ground to the right ground, with one source per facet. Facets
// may be vertical (equal b) where a profile has vertical walls.
struct UnifiedSection {
  std::vector<Vec2d> points;
  std::vector<FacetSource> sources;  // points.size() - 1 entries
  void clear() { points.clear(); sources.clear(); }
  int facetCount() const { return points.empty() ? 0 : int(points.size()) - 1; }
};

}  // namespace furrow
