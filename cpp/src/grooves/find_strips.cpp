// Paper 5.1: a footprint's region (what can be seen through it or shadow
// what is seen), the straight strips of every path piece that reaches it,
// and what the footprint holds (crossings, intersected and isolated ends,
// corners: the paper's distance test). This is the detection itself: a
// footprint takes the polygon path only when these strips hold a crossing
// or an end, so one grid visit (and the arrays' analytic copies) both
// decides and feeds the path.
#include <algorithm>
#include <cmath>
#include <utility>

#include "grooves/array_copies.h"
#include "grooves/footprint_kernel.h"
#include "grooves/intersections.h"

namespace furrow {
namespace {

double halfWidth(const GrooveSurface& surf, const Strip& st) {
  const GrooveProfileData& pr = surf.profiles[size_t(st.profile)];
  return st.scale * std::max(std::abs(pr.bMin), std::abs(pr.bMax));
}

// Does the strip's band, b in scale [bMin, bMax] and l in [l0, l1], meet
// the box (centre c, half-extents e)? Two rectangles are disjoint iff one
// of their four edge normals separates them (B, T, and the UV axes, on
// which the band's extent is an interval sum; l may be unbounded).
bool meetsBox(const GrooveSurface& surf, const Strip& st, const Vec2d& c, const Vec2d& e) {
  const GrooveProfileData& pr = surf.profiles[size_t(st.profile)];
  const double b0 = st.scale * pr.bMin, b1 = st.scale * pr.bMax;
  const Vec2d d = c - st.O;
  const double rb = std::abs(st.B.x) * e.x + std::abs(st.B.y) * e.y;
  const double b = dot(d, st.B);
  if (b + rb < b0 || b - rb > b1) return false;
  const double rl = std::abs(st.T.x) * e.x + std::abs(st.T.y) * e.y;
  const double l = dot(d, st.T);
  if (l + rl < st.l0 || l - rl > st.l1) return false;
  // Along a UV axis: O + T l + B b over the band (a zero tangent component
  // contributes nothing, also over an unbounded l).
  auto apart = [&](double o, double t, double bb, double lo, double hi) {
    const double l0 = t == 0 ? 0 : std::min(t * st.l0, t * st.l1);
    const double l1 = t == 0 ? 0 : std::max(t * st.l0, t * st.l1);
    const double m0 = o + l0 + std::min(bb * b0, bb * b1), m1 = o + l1 + std::max(bb * b0, bb * b1);
    return m1 < lo || m0 > hi;
  };
  return !apart(st.O.x, st.T.x, st.B.x, c.x - e.x, c.x + e.x) &&
         !apart(st.O.y, st.T.y, st.B.y, c.y - e.y, c.y + e.y);
}

// Distance from point p to the strip's centre line over [l0, l1].
double distanceToPath(const Strip& st, const Vec2d& p) {
  const Vec2d d = p - st.O;
  const double l = std::clamp(dot(d, st.T), st.l0, st.l1);
  const Vec2d q = d - st.T * l;
  return length(q);
}

}  // namespace

bool segmentStrip(const GrooveSurface& surf, uint32_t piece, const Vec2d& shift,
                  const Vec2d& origin, Strip& st) {
  const uint32_t path = surf.pathOfPiece(piece);
  const PathPiece pc = surf.piece(piece, false);
  // A polyline is the union of its segments, each with perpendicular ends
  // (docs/grooves.md): a joint is two strips that meet.
  const Vec2d d = pc.p[1] - pc.p[0];
  const double len = length(d);
  if (!(len > 0)) return false;
  st = Strip{};
  st.path = int32_t(path);
  st.profile = surf.pathProfile[path];
  st.scale = pc.s[0];
  st.T = d * (1.0 / len);
  st.B = {-st.T.y, st.T.x};
  st.O = pc.p[0] - (origin - shift);
  // An end on the UV border runs off the surface: the strip goes on past
  // it, as far as the pattern reaches (GrooveSurface::runOff; its faces
  // stay finite polygons), which a footprint overlapping the surface
  // cannot outgrow unless it holds the whole pattern.
  st.l0 = surf.openStart(path) && surf.startsPath(path, piece) ? -surf.runOff : 0.0;
  st.l1 = surf.openEnd(path) && surf.endsPath(path, piece) ? len + surf.runOff : len;
  st.end0 = surf.closedStart(path, piece);
  st.end1 = surf.closedEnd(path, piece);
  st.piece = piece;
  st.shift = shift;
  st.reusable = pc.s[0] == pc.s[1];
  return true;
}

bool Section5Region::needs(const GrooveQuery& q, const Vec3d& n, const Vec2d& flo,
                           const Vec2d& fhi) const {
  // Open faces (clipped to the UV border) shadow from either side.
  for (int k = 0; k < q.lightCount; ++k)
    if (q.L[k].z > 0 && (dot(n, q.L[k]) > 0 || (open && dot(n, q.L[k]) < 0))) return true;
  return dot(n, q.E) > 0 && !(fhi.x < seenLo.x || flo.x > seenHi.x || fhi.y < seenLo.y ||
                              flo.y > seenHi.y);
}

bool section5Region(const GrooveSurface& surf, const GrooveQuery& q, const ConvexPolygon& foot,
                    Section5Region& r) {
  Vec2d footLo, footHi;
  foot.bounds(footLo, footHi);
  Vec2d& lo = r.lo;
  Vec2d& hi = r.hi;
  lo = r.seenLo = footLo;
  hi = r.seenHi = footHi;
  // Within ~0.06 degrees of grazing (tan > 1e3) the projections onto the
  // UV plane stretch the faces by more than 1e3 against the footprint and
  // the polygons lose the precision the section-4 sweeps keep: such a
  // footprint is evaluated by groups (docs/numerics.md), and detected in its
  // own box.
  auto grazing = [](const Vec3d& d) { return !(d.z * kMaxSection5Slope > std::hypot(d.x, d.y)); };
  bool steep = grazing(q.E);
  for (int k = 0; k < q.lightCount; ++k) steep = steep || (q.L[k].z > 0 && grazing(q.L[k]));
  if (steep) return false;
  // Points at heights z in [-d, h] seen through the footprint lie at
  // p + z e, their shadowers up to (h + d) further towards each light (5.1:
  // w'_E against the view, w_L towards the lights).
  // The box [lo, hi] swept by direction d's UV slope over heights [z0, z1]
  // (finite: steeper directions returned above).
  auto sweep = [](Vec2d a, Vec2d b, const Vec3d& d, double z0, double z1) {
    if (d.z > 0) {
      const double kx = d.x / d.z, ky = d.y / d.z;
      a = {a.x + std::min(kx * z0, kx * z1), a.y + std::min(ky * z0, ky * z1)};
      b = {b.x + std::max(kx * z0, kx * z1), b.y + std::max(ky * z0, ky * z1)};
    }
    return std::pair<Vec2d, Vec2d>{a, b};
  };
  const auto [vlo, vhi] = sweep(footLo, footHi, q.E, -surf.d, surf.h);
  lo = vlo;
  hi = vhi;
  double lightReach = 0;
  for (int k = 0; k < q.lightCount; ++k) {
    const Vec3d& L = q.L[k];
    if (!(L.z > 0)) continue;
    const auto [llo, lhi] = sweep(vlo, vhi, L, 0.0, surf.h + surf.d);
    lo = {std::min(lo.x, llo.x), std::min(lo.y, llo.y)};
    hi = {std::max(hi.x, lhi.x), std::max(hi.y, lhi.y)};
    lightReach = std::max(lightReach, std::hypot(L.x / L.z, L.y / L.z) * (surf.h + surf.d));
  }
  if (!surf.repeat) {
    // Nothing but ground lies beyond the grooves, and of that only the
    // strip a shadow ray needs to leave the solid: the region ends there.
    const Vec2d cells = surf.grid.cellSize();
    const double m = surf.w + lightReach;
    const Vec2d glo = surf.grid.origin() - q.F - Vec2d{m, m};
    const Vec2d ghi = surf.grid.origin() - q.F +
                      Vec2d{cells.x * surf.grid.resU() + m, cells.y * surf.grid.resV() + m};
    lo = {std::min(std::max(lo.x, glo.x), footLo.x), std::min(std::max(lo.y, glo.y), footLo.y)};
    hi = {std::max(std::min(hi.x, ghi.x), footHi.x), std::max(std::min(hi.y, ghi.y), footHi.y)};
  }
  r.seenLo = {std::max(vlo.x, lo.x), std::max(vlo.y, lo.y)};
  r.seenHi = {std::min(vhi.x, hi.x), std::min(vhi.y, hi.y)};
  return true;
}

Section5Kinds findStrips(const GrooveSurface& surf, const GrooveQuery& q, const Vec2d& lo,
                         const Vec2d& hi, IntersectionScratch& s) {
  s.strips.clear();
  s.pieceKeys.clear();
  const Vec2d lo2{lo.x - surf.w, lo.y - surf.w}, hi2{hi.x + surf.w, hi.y + surf.w};
  // Pieces are listed in several cells: collect (path, piece, shift) once
  // each, ordered by path id (CSR paths by piece, as the grid names them).
  visitCandidates(surf, lo2 + q.F, hi2 + q.F, true,
                  [&](const PieceCandidate& c) { s.pieceKeys.push_back(c); });
  auto less = [](const PieceCandidate& a, const PieceCandidate& b) {
    if (a.path != b.path) return a.path < b.path;
    if (a.piece != b.piece) return a.piece < b.piece;
    return a.shift.x != b.shift.x ? a.shift.x < b.shift.x : a.shift.y < b.shift.y;
  };
  auto same = [](const PieceCandidate& a, const PieceCandidate& b) {
    return a.path == b.path && a.piece == b.piece && a.shift.x == b.shift.x &&
           a.shift.y == b.shift.y;
  };
  std::sort(s.pieceKeys.begin(), s.pieceKeys.end(), less);
  s.pieceKeys.erase(std::unique(s.pieceKeys.begin(), s.pieceKeys.end(), same), s.pieceKeys.end());
  const Vec2d centre = (lo + hi) * 0.5, half = (hi - lo) * 0.5;
  for (const PieceCandidate& pk : s.pieceKeys) {
    const uint32_t piece = pk.piece;
    const Vec2d shift = pk.shift;
    const uint32_t path = pk.csrPath;
    const bool cubic = surf.cubic(path);
    const PathPiece pc = surf.piece(piece, cubic);
    const Vec2d F = q.F - shift;  // footprint centre in the piece's frame (tile, array copy)
    const PathPoint at = nearestPoint(pc, F + centre);
    Strip st;
    if (!cubic) {
      if (!segmentStrip(surf, piece, shift, q.F, st)) continue;
      st.scale = at.scale * pk.scale;  // pc.s[0] exactly where the scale is constant
      if (!(st.scale > 0)) continue;
      if (pk.path != int32_t(path)) {
        // An array copy has its own path id, profile and scale; the face
        // cache (5.6) rebuilds strips from the template's data alone, so a
        // copy's faces are built per footprint.
        st.path = pk.path;
        st.profile = pk.profile;
        st.reusable = false;
      }
    } else {
      st.path = pk.path;
      st.profile = pk.profile;
      st.scale = at.scale * pk.scale;
      if (!(st.scale > 0)) continue;
      const bool periodic = surf.periodic(path);
      const bool starts = !periodic && surf.startsPath(path, piece);
      const bool ends = !periodic && surf.endsPath(path, piece);
      const bool first = starts && !surf.openStart(path), last = ends && !surf.openEnd(path);
      // A curved piece is straight within the footprint (4.2): its tangent
      // line at the nearest point, ending only at a path end (one on the UV
      // border runs on: it has no end). Where that point is the piece's
      // joint with the next and the footprint lies beyond it, the next piece
      // holds the curve there (its tangent line is the right one; this
      // one's would cross the neighbouring grooves).
      const double along = dot(F + centre - at.P, at.T);
      if ((at.t >= 1.0 && !ends && along > 0) || (at.t <= 0.0 && !starts && along < 0)) continue;
      st.T = at.T;
      st.O = at.P - F;
      st.l0 = first ? std::min(0.0, dot(pc.p[0] - at.P, at.T)) : -INFINITY;
      st.l1 = last ? std::max(0.0, dot(pc.p[3] - at.P, at.T)) : INFINITY;
      st.B = {-st.T.y, st.T.x};
      st.end0 = first;
      st.end1 = last;
    }
    // A polyline segment joins the next at a joint: where the one's end
    // wall reaches the region, the other (holding the joint point, within
    // w of the region) is part of the surface there too, even if its band
    // misses the region itself. (An end on the UV border joins nothing.)
    const bool joint = !cubic && (!(st.end0 || (surf.openStart(path) && surf.startsPath(path, piece))) ||
                                  !(st.end1 || (surf.openEnd(path) && surf.endsPath(path, piece))));
    if (!meetsBox(surf, st, centre, half) &&
        !(joint && meetsBox(surf, st, centre, half + Vec2d{surf.w, surf.w})))
      continue;
    s.strips.push_back(st);
  }

  Section5Kinds k;
  const size_t n = s.strips.size();
  // Where a polyline turns, even by less than kParallelSin, its segments
  // leave the notch and overlap of their straight ends (docs/grooves.md),
  // which one straight section-4 groove does not have.
  auto joined = [&](const Strip& a, const Strip& b) {
    const Vec2d d = a.O + a.T * a.l1 - (b.O + b.T * b.l0);
    const double tol = 1e-9 * halfWidth(surf, a);
    return a.path == b.path && std::isfinite(a.l1) && std::isfinite(b.l0) && dot(d, d) <= tol * tol;
  };
  // Two pieces of one curved path near the footprint are the curve on
  // either side of a smooth joint (each is its own tangent line here, 4.2),
  // not a crossing: a Bezier circle's joints would otherwise send every
  // footprint near them to the polygon path. (A curved path that crosses
  // itself is not split, docs/grooves.md.)
  auto curved = [](const Strip& a) { return std::isinf(a.l0) || std::isinf(a.l1); };
  // One family of parallel strips (a periodic run) has no pair turning by
  // more than 1e-12, so neither crossings nor bends: |sin(a - b)| <=
  // |sin a| + |sin b| against the first strip settles it in O(n) instead
  // of the O(n^2) pairs (1000 grooves in a footprint).
  bool oneFamily = true;
  for (size_t i = 1; i < n && oneFamily; ++i)
    oneFamily = std::abs(cross(s.strips[0].T, s.strips[i].T)) <= 4e-13;
  for (size_t i = 0; i < n && !oneFamily; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const Strip &a = s.strips[i], &b = s.strips[j];
      if (a.path == b.path && curved(a) && curved(b)) continue;
      const double turn = std::abs(cross(a.T, b.T));
      if (turn > kParallelSin) ++k.crossings;
      else if (turn > 1e-12 && (joined(a, b) || joined(b, a))) ++k.bends;
    }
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
