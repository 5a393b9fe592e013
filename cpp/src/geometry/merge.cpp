// Phase 2b: merge neighbouring cells that the carving cut needlessly
// (docs/geometry.md).
//
// Lines of one strip cross the cells of its neighbours (a split line crosses
// its whole cell), so after the rule is resolved many adjacent cells of the
// same base triangle carry the same plane. Two such cells sharing exactly
// one edge are merged when their union is convex, and a vertex left
// straight (180 degrees) with only two edges is removed from every cell
// around it. The surface is unchanged; the complex stays conforming. Cells
// of different base triangles merge when the triangles share one affine
// UV -> world map (BaseMesh::group).
#include <algorithm>
#include <cmath>

#include "geometry/base_mesh.h"
#include "geometry/phases.h"

namespace furrow::geometry {
namespace {

constexpr double kStraightSin = 1e-9;

// Cross product of (b - a) and (c - b), and the edge lengths' product.
void turn(const CellComplex& cx, int32_t a, int32_t b, int32_t c, double& cr, double& ln) {
  const double e1u = cx.us[size_t(b)] - cx.us[size_t(a)], e1v = cx.vs[size_t(b)] - cx.vs[size_t(a)];
  const double e2u = cx.us[size_t(c)] - cx.us[size_t(b)], e2v = cx.vs[size_t(c)] - cx.vs[size_t(b)];
  cr = e1u * e2v - e1v * e2u;
  ln = std::sqrt((e1u * e1u + e1v * e1v) * (e2u * e2u + e2v * e2v));
}

int indexOf(const std::vector<int32_t>& v, int32_t x) {
  return int(std::find(v.begin(), v.end(), x) - v.begin());
}

// The vertex ring of C u D across their edge a-b into ring; false if not convex.
bool unionRing(const CellComplex& cx, int32_t C, int32_t D, int32_t a, int32_t b,
               std::vector<int32_t>& pc, std::vector<int32_t>& pd, std::vector<int32_t>& ring) {
  pc.assign(cx.verts(C), cx.verts(C) + cx.size(C));
  pd.assign(cx.verts(D), cx.verts(D) + cx.size(D));
  const int nc = int(pc.size()), nd = int(pd.size());
  int i = indexOf(pc, a), j = indexOf(pd, b);
  if (pc[size_t((i + 1) % nc)] != b) {  // walk C so that it runs ... a, b
    std::reverse(pc.begin(), pc.end());
    i = indexOf(pc, a);
  }
  if (pd[size_t((j + 1) % nd)] != a) {  // and D so that it runs ... b, a
    std::reverse(pd.begin(), pd.end());
    j = indexOf(pd, b);
  }
  // C from b round to a, then D from after a round to before b.
  ring.clear();
  for (int k = 0; k < nc; ++k) ring.push_back(pc[size_t((i + 1 + k) % nc)]);
  for (int k = 0; k < nd - 2; ++k) ring.push_back(pd[size_t((j + 2 + k) % nd)]);
  thread_local std::vector<int32_t> sorted;
  sorted = ring;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
  const int n = int(ring.size());
  double sgn = 0.0;
  for (int k = 0; k < n; ++k) {
    double cr, ln;
    turn(cx, ring[size_t((k + n - 1) % n)], ring[size_t(k)], ring[size_t((k + 1) % n)], cr, ln);
    if (std::abs(cr) <= kStraightSin * ln) continue;
    if (sgn == 0.0) sgn = cr;
    else if ((cr > 0) != (sgn > 0)) return false;
  }
  return true;
}

bool sameSet(const std::vector<int32_t>& x, const std::vector<int32_t>& y) {
  thread_local std::vector<int32_t> a, b;
  a = x;
  b = y;
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return a == b;
}

// Remove vertex v from every cell if it has two collinear edges only.
void dropStraight(CellComplex& cx, int32_t v, int32_t cell) {
  const int32_t* vs = cx.verts(cell);
  const int n = cx.size(cell);
  const int i = int(std::find(vs, vs + n, v) - vs);
  const int32_t x = vs[(i + n - 1) % n], y = vs[(i + 1) % n];
  const uint64_t k1 = edgeKey(x, v), k2 = edgeKey(v, y);
  thread_local std::vector<int32_t> around1, around2;
  cx.edges.cells(k1, around1);
  cx.edges.cells(k2, around2);
  if (!sameSet(around1, around2)) return;
  double cr, ln;
  turn(cx, x, v, y, cr, ln);
  if (std::abs(cr) > kStraightSin * ln) return;
  for (int32_t d : around1)
    if (cx.size(d) <= 3) return;
  const uint64_t k = edgeKey(x, y);
  if (cx.edges.contains(k)) return;  // x-y is already an edge: removing v would fold cells
  for (int32_t d : around1) cx.removeVertex(d, v);
  cx.edges.erase(k1);
  cx.edges.erase(k2);
  for (int32_t d : around1) cx.edges.add(k, d);
}

}  // namespace

int mergeCells(CellComplex& cx, std::vector<Member>& winner, const BaseMesh& base,
               const std::vector<Strip>& strips, PeakMeter& meter) {
  int merges = 0;
  // The work list: every edge by descending key, the edges of each merged
  // cell taken first (a stack over the sorted keys, without copying them).
  std::vector<uint64_t> sorted = cx.edges.sortedKeys();
  size_t next = sorted.size();
  std::vector<uint64_t> work;
  std::vector<int32_t> cells, pc, pd, ring;
  std::vector<Member> mc, md;
  while (!work.empty() || next > 0) {
    uint64_t key;
    if (!work.empty()) {
      key = work.back();
      work.pop_back();
    } else {
      key = sorted[--next];
    }
    cx.edges.cells(key, cells);
    if (cells.size() != 2) continue;
    const int32_t C = cells[0], D = cells[1];
    if (winner[size_t(C)] != winner[size_t(D)] ||
        base.group(size_t(cx.tri(C))) != base.group(size_t(cx.tri(D))))
      continue;
    const int32_t a = keyFirst(key), b = keySecond(key);
    int shared = 0;
    for (int i = 0; i < cx.size(C); ++i) {
      const int32_t* dv = cx.verts(D);
      shared += std::find(dv, dv + cx.size(D), cx.verts(C)[i]) != dv + cx.size(D);
    }
    if (shared != 2) continue;
    if (!unionRing(cx, C, D, a, b, pc, pd, ring)) continue;
    // Memberships: C's, then D's not in C's, of strips with vertical facets
    // (only the walls' materials read them now).
    cx.members(C, mc);
    cx.members(D, md);
    mc.insert(mc.end(), md.begin(), md.end());
    size_t kept = 0;
    for (size_t i = 0; i < mc.size(); ++i)
      if (!strips[size_t(mc[i].strip)].vertical.empty() &&
          std::find(mc.begin(), mc.begin() + std::ptrdiff_t(kept), mc[i]) == mc.begin() + std::ptrdiff_t(kept))
        mc[kept++] = mc[i];
    mc.resize(kept);
    const Member w = winner[size_t(C)];
    const int32_t tri = cx.tri(C);
    cx.kill(C);
    cx.kill(D);
    const int32_t U = cx.addCell(ring.data(), int(ring.size()), tri, cx.makeMembers(mc));
    if (winner.size() <= size_t(U)) winner.resize(size_t(U) + 1 + size_t(U) / 2);
    winner[size_t(U)] = w;
    for (int32_t v : {a, b}) {
      const int32_t* uv = cx.verts(U);
      if (std::find(uv, uv + cx.size(U), v) != uv + cx.size(U)) dropStraight(cx, v, U);
    }
    const int32_t* uv = cx.verts(U);
    const int n = cx.size(U);
    for (int i = 0; i < n; ++i) work.push_back(edgeKey(uv[i], uv[(i + 1) % n]));
    ++merges;
  }
  meter.note((sorted.capacity() + work.capacity()) * sizeof(uint64_t));
  std::vector<uint64_t>().swap(sorted);
  std::vector<uint64_t>().swap(work);
  winner.resize(cx.cellCount());
  // Merging freed most blocks and edges: pack the arena first, so that the
  // edge map's rehash (two tables at once) comes on top of the smaller one.
  cx.pack(meter);
  cx.edges.shrink();
  meter.note();
  return merges;
}

}  // namespace furrow::geometry
