// Paper 5.1: the straight strips of every path piece that reaches a
// section-5 footprint's region, and what the footprint holds (crossings,
// intersected and isolated ends, corners: the paper's distance test).
#include <algorithm>
#include <cmath>

#include "grooves/footprint_kernel.h"
#include "grooves/intersections.h"

namespace furrow {
namespace {

double halfWidth(const GrooveSurface& surf, const Strip& st) {
  const GrooveProfileData& pr = surf.profiles[size_t(st.profile)];
  return st.scale * std::max(std::abs(pr.bMin), std::abs(pr.bMax));
}

// Distance from point p to the strip's centre line over [l0, l1].
double distanceToPath(const Strip& st, const Vec2d& p) {
  const Vec2d d = p - st.O;
  const double l = std::clamp(dot(d, st.T), st.l0, st.l1);
  const Vec2d q = d - st.T * l;
  return length(q);
}

}  // namespace

Section5Kinds findStrips(const GrooveSurface& surf, const GrooveQuery& q, const Vec2d& lo,
                         const Vec2d& hi, IntersectionScratch& s) {
  s.strips.clear();
  s.pieceKeys.clear();
  const Vec2d lo2{lo.x - surf.w, lo.y - surf.w}, hi2{hi.x + surf.w, hi.y + surf.w};
  // Pieces are listed in several cells: collect (piece, tile) once each.
  surf.grid.visitBoxBoundary(lo2 + q.F, hi2 + q.F, [&](uint32_t piece, Vec2d shift) {
    s.pieceKeys.push_back({piece, shift});
  }, true);
  auto less = [](const IntersectionScratch::PieceKey& a, const IntersectionScratch::PieceKey& b) {
    return a.piece != b.piece ? a.piece < b.piece
                              : (a.shift.x != b.shift.x ? a.shift.x < b.shift.x : a.shift.y < b.shift.y);
  };
  auto same = [](const IntersectionScratch::PieceKey& a, const IntersectionScratch::PieceKey& b) {
    return a.piece == b.piece && a.shift.x == b.shift.x && a.shift.y == b.shift.y;
  };
  std::sort(s.pieceKeys.begin(), s.pieceKeys.end(), less);
  s.pieceKeys.erase(std::unique(s.pieceKeys.begin(), s.pieceKeys.end(), same), s.pieceKeys.end());
  const Vec2d centre = (lo + hi) * 0.5;
  const double reach = length(hi - lo) * 0.5;
  for (const IntersectionScratch::PieceKey& pk : s.pieceKeys) {
    const uint32_t piece = pk.piece;
    const Vec2d shift = pk.shift;
    const uint32_t path = surf.pathOfPiece(piece);
    const bool cubic = surf.cubic(path);
    const PathPiece pc = surf.piece(piece, cubic);
    const Vec2d F = q.F - shift;  // footprint centre in the piece's tile
    const PathPoint at = nearestPoint(pc, F + centre);
    Strip st;
    st.path = int32_t(path);
    st.profile = surf.pathProfile[path];
    st.scale = at.scale;
    if (!(st.scale > 0)) continue;
    const bool periodic = surf.periodic(path);
    const bool first = !periodic && surf.startsPath(path, piece);
    const bool last = !periodic && surf.endsPath(path, piece);
    if (!cubic) {
      // A polyline is the union of its segments, each with perpendicular
      // ends (docs/grooves.md): a joint is two strips that meet.
      const Vec2d d = pc.p[1] - pc.p[0];
      const double len = length(d);
      if (!(len > 0)) continue;
      st.T = d * (1.0 / len);
      st.O = pc.p[0] - F;
      st.l0 = 0;
      st.l1 = len;
    } else {
      // A curved piece is straight within the footprint (4.2): its tangent
      // line at the nearest point, ending only at a path end.
      st.T = at.T;
      st.O = at.P - F;
      st.l0 = first ? std::min(0.0, dot(pc.p[0] - at.P, at.T)) : -INFINITY;
      st.l1 = last ? std::max(0.0, dot(pc.p[3] - at.P, at.T)) : INFINITY;
    }
    st.B = {-st.T.y, st.T.x};
    st.end0 = first;
    st.end1 = last;
    if (distanceToPath(st, centre) > reach + halfWidth(surf, st)) continue;
    s.strips.push_back(st);
  }

  Section5Kinds k;
  const size_t n = s.strips.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (std::abs(cross(s.strips[i].T, s.strips[j].T)) > kParallelSin) ++k.crossings;
  // An end matters where its end wall (the end line, a half-width either
  // side of the end point) reaches the region.
  auto inBox = [&](const Vec2d& p, double r) {
    return p.x >= lo.x - r && p.x <= hi.x + r && p.y >= lo.y - r && p.y <= hi.y + r;
  };
  for (size_t i = 0; i < n; ++i) {
    const Strip& a = s.strips[i];
    for (int e = 0; e < 2; ++e) {
      if (!(e == 0 ? a.end0 : a.end1)) continue;
      const Vec2d p = a.O + a.T * (e == 0 ? a.l0 : a.l1);
      if (!std::isfinite(p.x) || !inBox(p, halfWidth(surf, a))) continue;
      // The paper's test: an end within the sum of the widths of another
      // groove's path intersects it; two such ends make a corner.
      bool intersected = false, corner = false;
      for (size_t j = 0; j < n && !corner; ++j) {
        if (j == i || s.strips[j].path == a.path) continue;
        const Strip& b = s.strips[j];
        const double reachAB = halfWidth(surf, a) + halfWidth(surf, b);
        if (distanceToPath(b, p) > reachAB) continue;
        intersected = true;
        for (int f = 0; f < 2 && !corner; ++f) {
          if (!(f == 0 ? b.end0 : b.end1)) continue;
          const Vec2d pb = b.O + b.T * (f == 0 ? b.l0 : b.l1);
          corner = length(pb - p) <= reachAB;
        }
      }
      if (corner) ++k.corners;
      else if (intersected) ++k.intersectedEnds;
      else ++k.isolatedEnds;
    }
  }
  return k;
}

}  // namespace furrow
