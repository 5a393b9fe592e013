// Compact groove data of one grooved surface (paper section 3): profiles,
// paths cut into pieces (line segments or cubic Bezier segments), the
// common bounding values w, h, d and the path grid of section 4.1.
#pragma once
#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "grooves/path_grid.h"

namespace furrow {

struct GrooveProfileData {
  int32_t firstPoint = 0, pointCount = 0;  // into GrooveSurface::profilePoints
  int32_t firstFacet = 0;                  // into GrooveSurface::facetMaterials
  double bMin = 0, bMax = 0;               // b-range of the cross-section (unscaled)
  double wMin = 0, wMax = 0;               // deepest point (<= 0), highest peak (>= 0)
  bool flat() const { return wMin == 0 && wMax == 0; }
};

// One piece of a path: a line segment (p[0], p[1]) or a cubic Bezier
// (p[0..3]); scales at the same control points (the paper's f(t), a
// linear / cubic Bernstein interpolation along the piece).
struct PathPiece {
  Vec2d p[4];
  double s[4] = {1, 1, 1, 1};
  int32_t path = 0;
  bool cubic = false;
};

struct GroovePath {
  int32_t profile = 0;
  int32_t firstPiece = 0, pieceCount = 0;
  bool periodic = false;  // closed loop: no ends
};

struct GrooveSurface {
  std::vector<Vec2d> profilePoints;     // (b, w) per profile, concatenated
  std::vector<int32_t> facetMaterials;  // core material per facet (surface material resolved)
  std::vector<GrooveProfileData> profiles;
  std::vector<GroovePath> paths;
  std::vector<PathPiece> pieces;
  PathGrid grid;
  bool repeat = false;       // groove:uvWrap = repeat: the pattern tiles with period 1
  int surfaceMaterial = -1;  // the mesh's bound material (ground facets)
  // Common bounding values (section 3), scales included: the largest
  // half-width w (max |b|), height h (max w > 0) and depth d (max -w).
  double w = 0, h = 0, d = 0;
  bool curved = false;        // some piece is a Bezier or a polyline bends
  bool varyingScale = false;  // scales differ along some path
  bool anyEnds = false;       // some path is nonperiodic
  bool anyNonParallel = false;

  size_t memoryBytes() const {
    return profilePoints.size() * sizeof(Vec2d) + facetMaterials.size() * sizeof(int32_t) +
           profiles.size() * sizeof(GrooveProfileData) + paths.size() * sizeof(GroovePath) +
           pieces.size() * sizeof(PathPiece) + grid.memoryBytes();
  }
};

}  // namespace furrow
