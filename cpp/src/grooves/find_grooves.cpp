// Paper section 4.1: the footprint's UV bounding box, enlarged by the
// common width w and, for protruding profiles, by h tan(theta) towards the
// viewer and each light above the surface; then the path grid's boundary
// cells of that box, and the copies of the procedural arrays that meet it
// (array_copies.h). Section 5's detection finds its own strips
// (find_strips.cpp); this visit only notes a path end the footprint centre
// lies beyond, which section 4 drops and section 5 may render.
#include <algorithm>
#include <cmath>

#include "grooves/array_copies.h"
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

// The nearest point of candidate c's piece to the footprint centre F, its
// scale times the copy's.
PathPoint nearestOn(const GrooveSurface& surface, const PieceCandidate& c, const Vec2d& F) {
  const PathPiece pc = surface.piece(c.piece, surface.cubic(c.csrPath));
  PathPoint at = nearestPoint(pc, F - c.shift);
  at.scale *= c.scale;
  at.scaleRate *= c.scale;
  return at;
}

// With repeat, can one copy meet the box [lo, hi] in two tiles with F
// inside both instances' segments? Not if, on each axis the tiles are
// tried along (a box narrower than a tile), either the piece's and the
// box's extents sum below a tile, or the piece runs along that axis and is
// at most a tile long (F's parameters on two instances a tile apart along
// it then differ by >= 1).
bool twinFree(const GrooveSurface& surface, const PieceBounds& pb, const Vec2d& lo,
              const Vec2d& hi) {
  if (!surface.repeat) return true;
  const Vec2d e = pb.hi - pb.lo, box = hi - lo;
  const auto safe = [](double piece, double other, double boxExtent) {
    return !(boxExtent < 1) || piece + boxExtent < 1 || (other == 0 && piece <= 1);
  };
  return safe(e.x, e.y, box.x) && safe(e.y, e.x, box.y);
}

// Fewer copies than this are found one by one: the periodic path needs at
// least 4m + 2 >= 10 of them (periodic_run.cpp) and below that a run would
// only be expanded again.
constexpr long kMinRunCopies = 10;

}  // namespace

void findGrooves(const GrooveSurface& surface, const EffectPlan& plan, const GrooveQuery& q,
                 GrooveScratch& s, GrooveCounters& counters, bool runs) {
  s.found.clear();
  s.pastEnd = false;
  const size_t paths = surface.pathIdCount();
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
  const uint32_t stamp = s.stamp;
  const auto single = [&](const PieceCandidate& c) {
    const uint32_t path = c.csrPath, piece = c.piece;
    const Vec2d shift = c.shift;
    const Vec2d F = q.F - shift;
    const PathPoint at = nearestOn(surface, c, q.F);
    // Section 4 ends a groove at footprint resolution: a footprint centre
    // beyond an end of its piece, along the end tangent, is not in that
    // piece, at a path end and at a polyline's joint (the next segment
    // holds it, or it lies in the corner beyond both): the piece's tangent
    // line must not carry the groove on past where it turns. Section 5
    // renders ends and joints exactly where they are in reach.
    const bool open = !surface.periodic(path), jointed = !surface.cubic(path);
    // An end on the UV border runs off the surface: the groove goes on there.
    const bool startEnds = at.t == 0.0 && (jointed || (open && surface.startsPath(path, piece))) &&
                           !(surface.openStart(path) && surface.startsPath(path, piece));
    const bool endEnds = at.t == 1.0 && (jointed || (open && surface.endsPath(path, piece))) &&
                         !(surface.openEnd(path) && surface.endsPath(path, piece));
    if (startEnds || endEnds) {
      const double along = dot(F - at.P, at.T);
      if ((startEnds && along < 0) || (endEnds && along > 0)) {
        const Vec2d e = at.P + shift;
        s.pastEnd = s.pastEnd || (e.x >= lo.x && e.x <= hi.x && e.y >= lo.y && e.y <= hi.y);
        return;
      }
    }
    const size_t id = size_t(c.path);
    int32_t& slot = s.pathSlot[id];
    if (s.pathStamp[id] != stamp) {  // first piece of this path
      s.pathStamp[id] = stamp;
      slot = int32_t(s.found.size());
      s.found.push_back({c.path, c.profile, shift, at});
      return;
    }
    FoundGroove& g = s.found[size_t(slot)];  // keep the piece nearest to F
    if (at.distance2 < g.at.distance2) {
      g.at = at;
      g.shift = shift;
    }
  };
  visitCandidates(surface, lo, hi, false, [&](const PieceCandidate& c) {
    if (c.copies < kMinRunCopies) {
      for (long k = c.copy0; k < c.copy0 + c.copies; ++k)
        single(c.copies == 1 ? c : copyCandidate(surface, size_t(c.array), c.piece, k, c.tile));
      return;
    }
    // A uniform array's copies c.copy0 .. k1: a run when F lies strictly
    // inside the first and the last copy's segment (then inside every one:
    // the parameter is linear in k), so that no copy has an end to drop,
    // and no copy can be met again in another tile; else copy by copy.
    const size_t ai = size_t(c.array);
    const long k0 = c.copy0, k1 = c.copy0 + c.copies - 1;
    const PieceCandidate last = copyCandidate(surface, ai, c.piece, k1, c.tile);
    const PathPoint a0 = nearestOn(surface, c, q.F), a1 = nearestOn(surface, last, q.F);
    const PieceBounds& pb = surface.arrayPieces[surface.arrays[ai].firstPiece];
    if (!(a0.t > 0 && a0.t < 1 && a1.t > 0 && a1.t < 1) || !twinFree(surface, pb, lo, hi)) {
      for (long k = k0; k <= k1; ++k) single(copyCandidate(surface, ai, c.piece, k, c.tile));
      return;
    }
    // The copy nearest to F: the distance across is linear in k (the first
    // of equals wins, as in k order copy by copy).
    const Vec2d n{-a0.T.y, a0.T.x};
    const double across0 = dot(q.F - c.shift - a0.P, n);
    const double stepAcross = dot(c.shift - last.shift, n) / double(k1 - k0);
    const double guess = stepAcross != 0 ? -across0 / stepAcross : 0.0;
    const long kc = long(std::clamp(std::round(guess), 0.0, double(k1 - k0))) + k0;
    long best = -1;
    PathPoint bestAt;
    for (long k = std::max(k0, kc - 1); k <= std::min(k1, kc + 1); ++k) {
      const PathPoint at = nearestOn(surface, copyCandidate(surface, ai, c.piece, k, c.tile), q.F);
      if (best < 0 || at.distance2 < bestAt.distance2) best = k, bestAt = at;
    }
    const PieceCandidate r = copyCandidate(surface, ai, c.piece, best, c.tile);
    FoundGroove g{r.path, r.profile, r.shift, bestAt};
    g.array = int32_t(ai);
    g.before = int32_t(best - k0);
    g.after = int32_t(k1 - best);
    g.tile = c.tile;
    s.found.push_back(g);
  }, runs);
}

void expandRun(const GrooveSurface& surface, const GrooveQuery& q, size_t index,
               GrooveScratch& s) {
  const FoundGroove run = s.found[index];  // a copy: push_back may move it
  const GrooveArray& a = surface.arrays[size_t(run.array)];
  const uint32_t piece = surface.arrayPieces[a.firstPiece].id;
  const long k = long(run.path) - long(surface.pathCount()) - long(a.firstCopy);
  for (long j = k - run.before; j <= k + run.after; ++j) {
    const PieceCandidate c = copyCandidate(surface, size_t(run.array), piece, j, run.tile);
    s.found.push_back({c.path, c.profile, c.shift, nearestOn(surface, c, q.F)});
  }
}

}  // namespace furrow
