// Triangulating a convex polygon that may have straight (180 degree)
// vertices, without degenerate triangles and without T-junctions: fan from
// a corner whose two neighbours are corners too (then no fan triangle has
// three collinear vertices), else from a new centroid vertex. Used for the
// lifted cells (lift.cpp) and the walls (walls.cpp).
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace furrow::geometry {

constexpr double kFanStraightSin = 1e-9;

// Appends the triangles (3 ids each) of the polygon coords[0..n) with
// vertex ids ids[0..n) to out; centroidVertex() returns the id of a new
// vertex at the centroid, called only when no suitable corner exists.
// Returns the number of triangles.
template <class CentroidVertex>
int fan(const Vec2d* coords, const int32_t* ids, int n, CentroidVertex&& centroidVertex,
        std::vector<uint32_t>& out) {
  if (n < 3) return 0;
  thread_local std::vector<uint8_t> corner;
  corner.resize(size_t(n));
  bool all = true;
  for (int i = 0; i < n; ++i) {
    const Vec2d a = coords[(i + n - 1) % n], b = coords[i], c = coords[(i + 1) % n];
    const double e1u = b.x - a.x, e1v = b.y - a.y, e2u = c.x - b.x, e2v = c.y - b.y;
    const double cr = std::abs(e1u * e2v - e1v * e2u);
    corner[size_t(i)] = cr > kFanStraightSin * std::hypot(e1u, e1v) * std::hypot(e2u, e2v);
    all = all && corner[size_t(i)];
  }
  int apex = all ? 0 : -1;
  for (int i = 0; apex < 0 && i < n; ++i)
    if (corner[size_t(i)] && corner[size_t((i + n - 1) % n)] && corner[size_t((i + 1) % n)]) apex = i;
  if (apex >= 0) {
    for (int i = 1; i < n - 1; ++i) {
      out.push_back(uint32_t(ids[apex]));
      out.push_back(uint32_t(ids[(apex + i) % n]));
      out.push_back(uint32_t(ids[(apex + i + 1) % n]));
    }
    return n - 2;
  }
  const int32_t mid = centroidVertex();
  for (int i = 0; i < n; ++i) {
    out.push_back(uint32_t(mid));
    out.push_back(uint32_t(ids[i]));
    out.push_back(uint32_t(ids[(i + 1) % n]));
  }
  return n;
}

}  // namespace furrow::geometry
