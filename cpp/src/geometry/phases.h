// The geometry builder's phases over one cell complex (build_geometry.cpp
// runs them in this order; docs/geometry.md):
//   quadtree.cpp  phase 0: cut cells where carving would cut far and wide
//   carve.cpp     phase 1: split cells by each strip's boundary and breaklines
//   resolve.cpp   phase 2: split until one plane wins each cell (the rule)
//   merge.cpp     phase 2b: merge neighbours on the same plane
//   walls.cpp     split twisting jumps; phase 4: vertical walls along jumps
//   lift.cpp      phase 3: raise cells by height * s, weld, fan-triangulate
#pragma once
#include <cstdint>
#include <vector>

#include "geometry/cell_complex.h"
#include "geometry/strip.h"

namespace furrow::geometry {

class BaseMesh;

// The plane a membership stands for (never a vertical facet).
inline const Plane& planeOf(const std::vector<Strip>& strips, Member m) {
  return strips[size_t(m.strip)].planes[size_t(m.facet)];
}
inline double heightOf(const std::vector<Strip>& strips, Member m, double u, double v) {
  return m.ground() ? 0.0 : planeOf(strips, m).at(u, v);
}

// Phase 0; returns the number of quadtree nodes split.
int subdivide(CellComplex& cx, const std::vector<Strip>& strips);
// Phase 1.
// Notes the meter with the carving index at its largest, then compacts cx.
void carve(CellComplex& cx, const std::vector<Strip>& strips, PeakMeter& meter);
// Phase 2: winner[c] for every live cell (indexed by cell id; ground or a member).
void resolve(CellComplex& cx, const std::vector<Strip>& strips, std::vector<Member>& winner,
             PeakMeter& meter);
// Phase 2b: returns the number of merges; updates winner. A merged cell keeps
// only the memberships of strips with vertical facets (all that the walls'
// materials read after the rule is resolved).
// Shrinks the edge map and packs the arena to the cells left (the last
// phase that makes cells).
int mergeCells(CellComplex& cx, std::vector<Member>& winner, const BaseMesh& base,
               const std::vector<Strip>& strips, PeakMeter& meter);
// Split every edge whose jump changes sign along it at the crossing.
void splitTwistingJumps(CellComplex& cx, const std::vector<Member>& winner,
                        const std::vector<Strip>& strips, PeakMeter& meter);

// World vertices being built (UV point, height, base triangle), lifted to
// world points at the end.
struct Lifted {
  std::vector<Vec2d> uv;
  std::vector<double> height;
  std::vector<int32_t> tri;
  int32_t add(Vec2d p, double h, int32_t t) {
    uv.push_back(p);
    height.push_back(h);
    tri.push_back(t);
    return int32_t(height.size()) - 1;
  }
  size_t bytes() const {
    return uv.capacity() * sizeof(Vec2d) + height.capacity() * 8 + tri.capacity() * 4;
  }
};

// Phase 3's weld: one world vertex per complex vertex and distinct height
// (heights within eps welded). corner[c] lists the world ids of live cell
// c's vertices in order (offsets cornerStart[c]); the world ids of complex
// vertex v are levelStart[v] .. levelStart[v + 1], by ascending height.
struct Welded {
  std::vector<int32_t> cornerStart;  // per cell id, into corner (< 2^31 corners)
  std::vector<int32_t> corner;
  std::vector<int32_t> levelStart;   // per vertex id + 1
  int32_t at(const CellComplex& cx, int32_t c, int32_t v) const;
  size_t bytes() const {
    return (cornerStart.capacity() + corner.capacity() + levelStart.capacity()) * 4;
  }
};
void weld(const CellComplex& cx, const std::vector<Member>& winner,
          const std::vector<Strip>& strips, Lifted& lifted, Welded& welded, PeakMeter& meter);

// Triangles of the lifted surface: three world ids each, and per triangle
// its cell (cell triangles) or its UV edge direction (walls).
struct Triangles {
  std::vector<uint32_t> index;
  std::vector<int32_t> material;
  std::vector<int32_t> cell;       // cell triangles: the cell
  std::vector<Vec2d> wallDir;      // wall triangles: b - a of their edge
  size_t bytes() const {
    return index.capacity() * 4 + material.capacity() * 4 + cell.capacity() * 4 +
           wallDir.capacity() * sizeof(Vec2d);
  }
};
// Phase 3: fan every live cell. materialOf: core material of a member.
void triangulate(const CellComplex& cx, const std::vector<Member>& winner,
                 const std::vector<Strip>& strips, const std::vector<int32_t>& facetMaterials,
                 int32_t surfaceMaterial, const Welded& welded, Lifted& lifted, Triangles& out);
// Phase 4: walls along jumps (after triangulate: appended to out).
void buildWalls(const CellComplex& cx, const std::vector<Member>& winner,
                const std::vector<Strip>& strips, const std::vector<int32_t>& facetMaterials,
                int32_t surfaceMaterial, const Welded& welded, Lifted& lifted, Triangles& out,
                PeakMeter& meter);

inline int32_t materialOf(const std::vector<Strip>& strips, const std::vector<int32_t>& facetMaterials,
                          int32_t surfaceMaterial, Member m) {
  return m.ground() ? surfaceMaterial
                    : facetMaterials[size_t(strips[size_t(m.strip)].firstFacet + m.facet)];
}

}  // namespace furrow::geometry
