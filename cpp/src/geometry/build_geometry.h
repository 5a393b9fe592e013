// The geometry method (docs/geometry.md): a grooved surface built as plain
// triangles by the heightfield rule, the reference the grooves method is
// measured against. Everything happens in the UV space of the mesh:
//   pieces.cpp        paths -> straight pieces (Bezier tessellated, periodic
//                     closed, uvWrap repeat copies)
//   strip.cpp         each piece's groove as lines (breaklines, ends) and planes
//   cell_complex.cpp  the base triangles as a conforming complex of convex cells
//   quadtree.cpp .. walls.cpp  the phases (phases.h)
// Exact (to float rounding) for straight pieces on planar meshes with affine
// UVs; Bezier paths are exact for their tessellation.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "geometry/base_mesh.h"
#include "grooves/build_groove_surface.h"

namespace furrow::geometry {

struct GeometryInfo {
  int64_t triangles = 0, wallTriangles = 0, cells = 0, pieces = 0, strips = 0;
  int64_t quadtreeSplits = 0, merges = 0;
  double chordalTolerance = 0;
  double buildSeconds = 0;  // the whole build, this function's wall clock
  // The largest sum of the builder's own structures (vector capacities,
  // the output's included) noted by every phase where its scratch is
  // largest (peak_meter.h).
  int64_t peakBytes = 0;
};

struct GrooveGeometry {
  std::vector<float> points;       // 3 per vertex, world
  std::vector<uint32_t> indices;   // 3 per triangle
  std::vector<float> normals;      // 9 per triangle (corner normals), or empty = flat facets
  std::vector<float> uvs;          // 6 per triangle, or empty
  std::vector<int32_t> materials;  // per triangle, core material ids
  GeometryInfo info;
  size_t bytes() const {
    return (points.capacity() + normals.capacity() + uvs.capacity()) * sizeof(float) +
           indices.capacity() * sizeof(uint32_t) + materials.capacity() * sizeof(int32_t);
  }
};

// Triangles of `mesh` grooved by `grooves` (its grid fields are unused).
// keepUvs: also return corner UVs. onPieces(n) is called with the number of
// straight pieces before any cell is built (a memory budget may refuse
// there by throwing). Throws std::invalid_argument on bad input.
GrooveGeometry buildGrooveGeometry(const MeshInput& mesh, const GrooveSurfaceInput& grooves,
                                   double chordalTolerance, bool keepUvs,
                                   const std::function<void(size_t)>& onPieces);

}  // namespace furrow::geometry
