// Paper section 4.1: the footprint's UV bounding box, enlarged by the
// common width w and, for protruding profiles, by h tan(theta) towards the
// viewer and each light above the surface; then the path grid's boundary
// cells of that box.
#include <algorithm>
#include <cmath>

#include "grooves/footprint_kernel.h"

namespace furrow {
namespace {

// Enlarge [lo, hi] towards the UV direction of d by height * tan(theta),
// only for d above the surface (equation 1, d.z = cos(theta)).
void enlargeTowards(const Vec3d& d, double height, double limit, Vec2d& lo, Vec2d& hi) {
  if (!(d.z > 0) || height <= 0) return;
  // tan(theta) * unit UV direction = (d.x, d.y) / d.z; clamped at grazing.
  const double ex = std::clamp(height * d.x / d.z, -limit, limit);
  const double ey = std::clamp(height * d.y / d.z, -limit, limit);
  lo = {lo.x + std::min(0.0, ex), lo.y + std::min(0.0, ey)};
  hi = {hi.x + std::max(0.0, ex), hi.y + std::max(0.0, ey)};
}

}  // namespace

void findGrooves(const GrooveSurface& surface, const EffectPlan& plan, const GrooveQuery& q,
                 GrooveScratch& s, GrooveCounters& counters) {
  s.found.clear();
  const size_t paths = surface.pathCount();
  if (paths == 0) return;
  if (s.pathStamp.size() < paths) {
    s.pathStamp.assign(paths, 0);
    s.pathSlot.assign(paths, -1);
  }
  if (++s.stamp == 0) {  // wrapped: reset so stale stamps cannot match
    std::fill(s.pathStamp.begin(), s.pathStamp.end(), 0);
    s.stamp = 1;
  }
  const double ex = std::abs(q.A1.x) + std::abs(q.A2.x) + surface.w;
  const double ey = std::abs(q.A1.y) + std::abs(q.A2.y) + surface.w;
  Vec2d lo{q.F.x - ex, q.F.y - ey}, hi{q.F.x + ex, q.F.y + ey};
  if (q.E.z < 0 && surface.d > 0) {
    // Seen from within the solid (section 6) the grooves' depths stand up
    // towards the viewer as peaks do from above.
    const Vec2d cells = surface.grid.cellSize();
    const double limit = std::max(cells.x * surface.grid.resU(), cells.y * surface.grid.resV());
    enlargeTowards(Vec3d{q.E.x, q.E.y, -q.E.z}, surface.d, limit, lo, hi);
  }
  if (plan.enabled(Effect::Peaks) && surface.h > 0) {
    // Beyond the grid's own extent an enlargement finds nothing new.
    const Vec2d cells = surface.grid.cellSize();
    const double limit = std::max(cells.x * surface.grid.resU(), cells.y * surface.grid.resV());
    enlargeTowards(q.E, surface.h, limit, lo, hi);
    for (int k = 0; k < q.lightCount; ++k) enlargeTowards(q.L[k], surface.h, limit, lo, hi);
    // Section 6: a peak may also stand in the way of what the ground
    // between the grooves reflects (the mirror image of E).
    if (plan.enabled(Effect::Indirect))
      enlargeTowards(Vec3d{-q.E.x, -q.E.y, q.E.z}, surface.h, limit, lo, hi);
    ++counters.peakEnlargements;
  }
  // Section 6: what the ground between the grooves refracts runs on
  // under the surface (away from the viewer) and may meet a groove's wall
  // from inside down to depth d; d tan(theta) bounds it for ior >= 1.
  if (plan.enabled(Effect::Transmission) && surface.d > 0) {
    const Vec2d cells = surface.grid.cellSize();
    const double limit = std::max(cells.x * surface.grid.resU(), cells.y * surface.grid.resV());
    enlargeTowards(Vec3d{-q.E.x, -q.E.y, q.E.z}, surface.d, limit, lo, hi);
  }
  const Vec2d boxCentre = (lo + hi) * 0.5;
  const double reach2 = 0.25 * dot(hi - lo, hi - lo);
  const uint32_t stamp = s.stamp;
  surface.grid.visitBoxBoundary(lo, hi, [&](uint32_t piece, Vec2d shift) {
    const uint32_t path = surface.pathOfPiece(piece);
    const PathPiece pc = surface.piece(piece, surface.cubic(path));
    const Vec2d F = q.F - shift;
    const PathPoint at = nearestPoint(pc, F);
    bool end = false;
    if (!surface.periodic(path)) {
      // Section 4 ends a groove at footprint resolution: a footprint centre
      // beyond an end of its path, along the end tangent, is not in that
      // groove (section 5 renders the end exactly where it is in reach).
      const bool first = surface.startsPath(path, piece), last = surface.endsPath(path, piece);
      const double along = dot(F - at.P, at.T);
      if ((first && at.t == 0.0 && along < 0) || (last && at.t == 1.0 && along > 0)) return;
      end = pieceEndInBox(pc, first, last, lo - shift, hi - shift);
    }
    int32_t& slot = s.pathSlot[path];
    if (s.pathStamp[path] != stamp) {  // first piece of this path
      s.pathStamp[path] = stamp;
      slot = int32_t(s.found.size());
      s.found.push_back({int32_t(path), shift, at, end, false});
      return;
    }
    FoundGroove& g = s.found[size_t(slot)];  // keep the piece nearest to F
    g.end = g.end || end;
    // A bend of the path in the box (polyline joint, loop) crosses itself
    // as two grooves would (5.1).
    if (!g.bend && std::abs(cross(at.T, g.at.T)) > kParallelSin) {
      const Vec2d dc = at.P - (boxCentre - shift);
      const Vec2d dg = g.at.P - (boxCentre - g.shift);
      g.bend = dot(dc, dc) <= reach2 && dot(dg, dg) <= reach2;
    }
    if (at.distance2 < g.at.distance2) {
      g.at = at;
      g.shift = shift;
    }
  });

  // 5.1: where grooves cross or end, a penetrating facet far from its path
  // may be seen through the crossing (w'_E = d tan(theta_r), against the
  // view) and a crossing groove may break a shadow (w_L = (h + d)
  // tan(theta_i), towards each light). The grooves of section 4 stay those
  // of its own box; this larger box only decides whether the footprint
  // takes the polygon path (which finds its strips itself).
  s.nearEnd = s.nearCrossing = false;
  const bool section5 = (plan.enabled(Effect::Intersections) && surface.anyNonParallel) ||
                        (plan.enabled(Effect::Ends) && surface.anyEnds);
  if (!section5) return;
  const Vec2d cells = surface.grid.cellSize();
  const double limit = std::max(cells.x * surface.grid.resU(), cells.y * surface.grid.resV());
  Vec2d lo5 = lo, hi5 = hi;
  enlargeTowards(Vec3d{-q.E.x, -q.E.y, q.E.z}, surface.d, limit, lo5, hi5);
  for (int k = 0; k < q.lightCount; ++k) enlargeTowards(q.L[k], surface.h + surface.d, limit, lo5, hi5);
  const Vec2d centre5 = (lo5 + hi5) * 0.5;
  const double reach5 = std::sqrt(0.25 * dot(hi5 - lo5, hi5 - lo5));
  bool haveT = false;
  Vec2d T0;
  surface.grid.visitBoxBoundary(lo5, hi5, [&](uint32_t piece, Vec2d shift) {
    if (s.nearEnd && s.nearCrossing) return;
    const uint32_t path = surface.pathOfPiece(piece);
    const PathPiece pc = surface.piece(piece, surface.cubic(path));
    const PathPoint at = nearestPoint(pc, centre5 - shift);
    if (at.distance2 > reach5 * reach5) return;  // listed in a cell, not in the box
    if (!surface.periodic(path))
      s.nearEnd = s.nearEnd || pieceEndInBox(pc, surface.startsPath(path, piece),
                                             surface.endsPath(path, piece), lo5 - shift,
                                             hi5 - shift);
    if (!haveT) {
      T0 = at.T;
      haveT = true;
    }
    s.nearCrossing = s.nearCrossing || std::abs(cross(T0, at.T)) > kParallelSin;
  });
}

}  // namespace furrow
