// Phase 3: lift the resolved cells to world triangles (docs/geometry.md).
//
// Each cell's vertices get the height of the cell's winning plane (0 on
// ground); a vertex shared by cells gets one world vertex per distinct
// height (heights within eps are welded), so continuous parts of the
// surface share vertices and jumps leave two vertices one above the other
// for a wall. A cell is a convex polygon, possibly with collinear vertices
// inserted by its neighbours' splits: it is fanned from a corner whose two
// edges have no such vertex, or else from its centroid, so that no triangle
// is degenerate and no edge passes through another triangle's vertex (a
// watertight mesh).
#include <algorithm>
#include <stdexcept>

#include "geometry/fan.h"
#include "geometry/phases.h"

namespace furrow::geometry {

int32_t Welded::at(const CellComplex& cx, int32_t c, int32_t v) const {
  const int32_t* vs = cx.verts(c);
  const int i = int(std::find(vs, vs + cx.size(c), v) - vs);
  return corner[size_t(cornerStart[size_t(c)] + i)];
}

void weld(const CellComplex& cx, const std::vector<Member>& winner,
          const std::vector<Strip>& strips, Lifted& lifted, Welded& w, PeakMeter& meter) {
  // Every live cell corner (cell order), then grouped by vertex id (a
  // counting sort) and by height within a vertex.
  const size_t ncell = cx.cellCount(), nvert = cx.us.size();
  w.cornerStart.assign(ncell, -1);
  int64_t total = 0;
  for (size_t c = 0; c < ncell; ++c)
    if (cx.alive(int32_t(c))) {
      w.cornerStart[c] = int32_t(total);  // checked below
      total += cx.size(int32_t(c));
    }
  if (total >= INT32_MAX) throw std::length_error("geometry: more than 2^31 cell corners");
  std::vector<double> height(static_cast<size_t>(total));
  std::vector<int32_t> count(nvert + 1, 0);
  for (size_t c = 0; c < ncell; ++c) {
    if (w.cornerStart[c] < 0) continue;
    const int32_t* v = cx.verts(int32_t(c));
    const Member m = winner[c];
    for (int i = 0, n = cx.size(int32_t(c)); i < n; ++i) {
      height[size_t(w.cornerStart[c] + i)] =
          heightOf(strips, m, cx.us[size_t(v[i])], cx.vs[size_t(v[i])]);
      ++count[size_t(v[i]) + 1];
    }
  }
  for (size_t v = 0; v < nvert; ++v) count[v + 1] += count[v];
  std::vector<int32_t> order(static_cast<size_t>(total));  // corner indices grouped by vertex
  {
    std::vector<int32_t> fill(count.begin(), count.end() - 1);
    for (size_t c = 0; c < ncell; ++c) {
      if (w.cornerStart[c] < 0) continue;
      const int32_t* v = cx.verts(int32_t(c));
      for (int i = 0, n = cx.size(int32_t(c)); i < n; ++i)
        order[size_t(fill[size_t(v[i])]++)] = int32_t(w.cornerStart[c] + i);
    }
  }
  // cell of each corner, for the lifted vertex's base triangle
  std::vector<int32_t> cellOf(static_cast<size_t>(total));
  for (size_t c = 0; c < ncell; ++c)
    if (w.cornerStart[c] >= 0)
      std::fill_n(cellOf.begin() + w.cornerStart[c], cx.size(int32_t(c)), int32_t(c));
  w.corner.assign(size_t(total), -1);
  w.levelStart.assign(nvert + 1, 0);
  lifted.uv.reserve(size_t(total) / 2);
  lifted.height.reserve(size_t(total) / 2);
  lifted.tri.reserve(size_t(total) / 2);
  for (size_t v = 0; v < nvert; ++v) {
    w.levelStart[v] = int32_t(lifted.height.size());
    const auto first = order.begin() + count[v], last = order.begin() + count[v + 1];
    // ascending height; ties keep the cell order
    std::stable_sort(first, last, [&](int32_t a, int32_t b) { return height[size_t(a)] < height[size_t(b)]; });
    double prev = 0;
    int32_t id = -1;
    for (auto it = first; it != last; ++it) {
      const double h = height[size_t(*it)];
      if (it == first || h - prev > cx.eps)
        id = lifted.add(cx.vertex(int32_t(v)), h, cx.tri(cellOf[size_t(*it)]));
      prev = h;
      w.corner[size_t(*it)] = id;
    }
  }
  w.levelStart[nvert] = int32_t(lifted.height.size());
  meter.note(height.capacity() * sizeof(double) +
             (count.capacity() + order.capacity() + cellOf.capacity()) * sizeof(int32_t));
}

void triangulate(const CellComplex& cx, const std::vector<Member>& winner,
                 const std::vector<Strip>& strips, const std::vector<int32_t>& facetMaterials,
                 int32_t surfaceMaterial, const Welded& welded, Lifted& lifted, Triangles& out) {
  std::vector<Vec2d> coords;
  std::vector<int32_t> ids;
  for (int32_t c = 0; c < int32_t(cx.cellCount()); ++c) {
    if (!cx.alive(c)) continue;
    const int32_t* v = cx.verts(c);
    const int n = cx.size(c);
    coords.resize(size_t(n));
    ids.resize(size_t(n));
    for (int i = 0; i < n; ++i) {
      coords[size_t(i)] = cx.vertex(v[i]);
      ids[size_t(i)] = welded.corner[size_t(welded.cornerStart[size_t(c)] + i)];
    }
    const Member m = winner[size_t(c)];
    const int k = fan(coords.data(), ids.data(), n, [&] {
      const Vec2d p = cx.centroid(c);
      return lifted.add(p, heightOf(strips, m, p.x, p.y), cx.tri(c));
    }, out.index);
    out.cell.insert(out.cell.end(), size_t(k), c);
    out.material.insert(out.material.end(), size_t(k),
                        materialOf(strips, facetMaterials, surfaceMaterial, m));
  }
}

}  // namespace furrow::geometry
