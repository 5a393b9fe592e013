// Cross-sections in the (b, w) plane of a path frame (paper section 3):
// b = signed offset along B, w = height along W (negative = into the surface).
// Pure 2-D value types shared by footprint clipping (4.2) and occlusion (4.3).
#pragma once
#include <algorithm>
#include <cmath>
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
//
// Normals and shading frames should be derived from `points` (a facet may be
// a jump wall created by the heightfield rule that is no facet of any
// profile); `sources` only says whose material/BRDF the facet uses.
struct UnifiedSection {
  std::vector<Vec2d> points;
  std::vector<FacetSource> sources;  // points.size() - 1 entries
  // Working buffers of unifySection, reused across calls (not part of the
  // result; clear() keeps them and their capacity).
  struct Scratch {
    std::vector<int32_t> order;  // profiles sorted by first b (when unsorted)
    std::vector<double> breaks;  // vertex b's of one overlap cluster
    std::vector<double> sub;     // breakpoints inside one vertex interval (s in (0,1))
    struct Line {                // one groove's facet over one vertex interval
      double y0, y1;             // heights at the interval ends
      int32_t groove, facet;     // FacetSource of that facet
      int32_t profile;           // index into the profiles array
    };
    std::vector<Line> lines;
  } scratch;
  void clear() { points.clear(); sources.clear(); }
  int facetCount() const { return points.empty() ? 0 : int(points.size()) - 1; }
};

// 4.4: the normal (N_b, N_w) of section facet i, in texture space
// N_b B + N_w W (the rotation of equation 5 applied to (0, N_b, N_w)).
inline Vec3d sectionNormal(const UnifiedSection& sec, int i, const Vec2d& B0) {
  const Vec2d d = sec.points[size_t(i) + 1] - sec.points[size_t(i)];
  // Scaled by its largest component first: |d|^2 of a facet shorter than
  // ~1e-154 underflows to 0 and normalize() would return a zero normal
  // (docs/numerics.md). Unified sections have no repeated points (dm > 0).
  const double dm = std::max(std::abs(d.x), std::abs(d.y));
  const Vec2d n = dm > 0 ? normalize(Vec2d{-d.y / dm, d.x / dm}) : Vec2d{0, 1};
  return {n.x * B0.x, n.x * B0.y, n.y};
}

}  // namespace furrow
