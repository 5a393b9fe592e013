// Vertical walls where the heightfield jumps (phase 4, docs/geometry.md).
//
// H is discontinuous along profile walls (equal consecutive b), at the end
// lines of a nonperiodic piece, and where a penetrating groove cuts a
// protrusion (the rule switches from max to min). In the complex such a line
// is made of cell edges whose two cells give different heights at the
// edge's ends. On each such edge a wall joins the two lifted edges: a quad,
// or one triangle where the heights agree at one end, with every welded
// vertex in between on its sides (other walls end there: no T-junctions).
// An edge whose jump changes sign along it is first split at the crossing
// (into both cells), so walls never twist.
//
// Material (as the grooves method's unified section): the profile's
// vertical facet lying on the edge that overlaps the jump the most, else the
// material of the higher side (the wall is the side of the cut material).
#include <algorithm>
#include <cmath>

#include "geometry/fan.h"
#include "geometry/phases.h"

namespace furrow::geometry {
namespace {

struct Pair {
  int32_t a, b, C, D;
};

// f(pair) for every interior edge between cells of different winners, by
// ascending key, as they are found (not stored: a floor has millions). f may
// split the edge it is given (insertOnEdge): that changes no other edge's cells.
template <class F>
void forEachPair(const CellComplex& cx, const std::vector<Member>& winner, PeakMeter& meter,
                 F&& f) {
  std::vector<int32_t> cells;
  const std::vector<uint64_t> keys = cx.edges.sortedKeys();
  meter.note(keys.capacity() * sizeof(uint64_t));
  for (uint64_t key : keys) {
    cx.edges.cells(key, cells);
    if (cells.size() == 2 && winner[size_t(cells[0])] != winner[size_t(cells[1])])
      f(Pair{keyFirst(key), keySecond(key), cells[0], cells[1]});
  }
}

int32_t wallMaterial(const CellComplex& cx, const std::vector<Strip>& strips,
                     const std::vector<Member>& winner, const std::vector<int32_t>& facetMaterials,
                     int32_t surfaceMaterial, const Pair& p, double hc, double hd,
                     std::vector<Member>& members, std::vector<int32_t>& pieces) {
  const Vec2d A = cx.vertex(p.a), B = cx.vertex(p.b);
  const double mu = 0.5 * (A.x + B.x), mv = 0.5 * (A.y + B.y);
  const double lo = std::min(hc, hd), hi = std::max(hc, hd);
  Member best;
  double bestOverlap = cx.eps;
  pieces.clear();
  for (int32_t c : {p.C, p.D}) {
    cx.members(c, members);
    for (const Member& m : members) pieces.push_back(m.strip);
  }
  std::sort(pieces.begin(), pieces.end());
  pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
  for (int32_t k : pieces) {
    const Strip& s = strips[size_t(k)];
    if (s.vertical.empty() || !s.inside(mu, mv, cx.eps)) continue;
    const double sc = s.scaleAt(mu, mv);
    for (int f : s.vertical) {
      const Line& l = s.breaklines[size_t(f)];
      if (std::abs(l.at(A.x, A.y)) > 10 * cx.eps || std::abs(l.at(B.x, B.y)) > 10 * cx.eps) continue;
      const double w0 = std::min(sc * s.w(f), sc * s.w(f + 1)), w1 = std::max(sc * s.w(f), sc * s.w(f + 1));
      const double overlap = std::min(hi, w1) - std::max(lo, w0);
      if (overlap > bestOverlap) {
        best = {k, f};
        bestOverlap = overlap;
      }
    }
  }
  if (!best.ground()) return materialOf(strips, facetMaterials, surfaceMaterial, best);
  return materialOf(strips, facetMaterials, surfaceMaterial, winner[size_t(hc >= hd ? p.C : p.D)]);
}

// World ids at one wall end from height hFrom to hTo: every welded vertex
// of complex vertex v in between, in that order.
void side(const Welded& w, const Lifted& lifted, int32_t v, double hFrom, double hTo, double eps,
          double x, std::vector<Vec2d>& coords, std::vector<int32_t>& ids) {
  const double lo = std::min(hFrom, hTo), hi = std::max(hFrom, hTo);
  const size_t start = ids.size();
  for (int32_t id = w.levelStart[size_t(v)]; id < w.levelStart[size_t(v) + 1]; ++id) {
    const double h = lifted.height[size_t(id)];
    if (lo - eps <= h && h <= hi + eps) {
      coords.push_back({x, h});
      ids.push_back(id);
    }
  }
  if (hFrom > hTo) {
    std::reverse(coords.begin() + std::ptrdiff_t(start), coords.end());
    std::reverse(ids.begin() + std::ptrdiff_t(start), ids.end());
  }
}

}  // namespace

void splitTwistingJumps(CellComplex& cx, const std::vector<Member>& winner,
                        const std::vector<Strip>& strips, PeakMeter& meter) {
  const double eps = cx.eps;
  forEachPair(cx, winner, meter, [&](const Pair& p) {
    const Vec2d A = cx.vertex(p.a), B = cx.vertex(p.b);
    const Member mc = winner[size_t(p.C)], md = winner[size_t(p.D)];
    const double da = heightOf(strips, mc, A.x, A.y) - heightOf(strips, md, A.x, A.y);
    const double db = heightOf(strips, mc, B.x, B.y) - heightOf(strips, md, B.x, B.y);
    if ((da > eps && db < -eps) || (da < -eps && db > eps)) {
      const double t = da / (da - db);
      const int32_t k = cx.addVertex(A.x + t * (B.x - A.x), A.y + t * (B.y - A.y));
      cx.insertOnEdge(p.a, p.b, k);
    }
  });
}

void buildWalls(const CellComplex& cx, const std::vector<Member>& winner,
                const std::vector<Strip>& strips, const std::vector<int32_t>& facetMaterials,
                int32_t surfaceMaterial, const Welded& welded, Lifted& lifted, Triangles& out,
                PeakMeter& meter) {
  const double eps = cx.eps;
  std::vector<Vec2d> coords;
  std::vector<int32_t> ids, pieces;
  std::vector<Member> members;
  forEachPair(cx, winner, meter, [&](const Pair& p) {
    const int32_t aC = welded.at(cx, p.C, p.a), aD = welded.at(cx, p.D, p.a);
    const int32_t bC = welded.at(cx, p.C, p.b), bD = welded.at(cx, p.D, p.b);
    if (aC == aD && bC == bD) return;
    const Vec2d A = cx.vertex(p.a), B = cx.vertex(p.b);
    const double mu = 0.5 * (A.x + B.x), mv = 0.5 * (A.y + B.y);
    const double hc = heightOf(strips, winner[size_t(p.C)], mu, mv);
    const double hd = heightOf(strips, winner[size_t(p.D)], mu, mv);
    const int32_t mat = wallMaterial(cx, strips, winner, facetMaterials, surfaceMaterial, p, hc, hd,
                                     members, pieces);
    // The polygon in the wall's plane, coordinates (position along a-b, height).
    coords.clear();
    ids.clear();
    side(welded, lifted, p.a, lifted.height[size_t(aC)], lifted.height[size_t(aD)], eps, 0.0,
         coords, ids);  // C -> D
    side(welded, lifted, p.b, lifted.height[size_t(bD)], lifted.height[size_t(bC)], eps, 1.0,
         coords, ids);  // D -> C
    const int k = fan(coords.data(), ids.data(), int(ids.size()), [&] {
      double hm = 0;
      for (const Vec2d& q : coords) hm += q.y;
      return lifted.add({mu, mv}, hm / double(coords.size()), cx.tri(p.C));
    }, out.index);
    out.material.insert(out.material.end(), size_t(k), mat);
    // Oriented so that its right-hand side (the wall's texture-space
    // normal, build_geometry.cpp) is the lower cell's: a wall faces the air
    // above the lower side, which is where glass is entered from (section 6).
    const Vec2d c = cx.centroid(hc < hd ? p.C : p.D);
    const bool lowerOnLeft = cross(B - A, c - A) > 0;
    out.wallDir.insert(out.wallDir.end(), size_t(k), lowerOnLeft ? A - B : B - A);
  });
  meter.note();
}

}  // namespace furrow::geometry
