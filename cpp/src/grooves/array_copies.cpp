#include "grooves/array_copies.h"

#include <algorithm>

namespace furrow {

bool copyRange(const GrooveSurface& surf, const GrooveArray& a, const PieceBounds& pb,
               const Vec2d& lo, const Vec2d& hi, long& k0, long& k1) {
  // The offsets u for which d u lies in [a0, a1] (d = the direction's
  // component on some axis), intersected into [u0, u1].
  double u0 = -INFINITY, u1 = INFINITY;
  auto within = [&](double d, double a0, double a1) {
    if (d == 0) {  // the copies do not move along this axis
      if (a0 > 0 || a1 < 0) u0 = INFINITY, u1 = -INFINITY;
      return;
    }
    u0 = std::max(u0, std::min(a0 / d, a1 / d));
    u1 = std::min(u1, std::max(a0 / d, a1 / d));
  };
  // Bounds: [pb.lo + dir u, pb.hi + dir u] overlaps [lo, hi] on each axis.
  within(a.dir.x, lo.x - pb.hi.x, hi.x - pb.lo.x);
  within(a.dir.y, lo.y - pb.hi.y, hi.y - pb.lo.y);
  const PathPiece pc = surf.piece(pb.id, surf.cubic(a.templatePath));
  if (!pc.cubic) {
    // Across a straight piece: the copy's line (normal n) within the box's
    // projection onto n, so that a long oblique piece does not bring in
    // every copy its bounds cover.
    const Vec2d t = normalize(pc.p[1] - pc.p[0]), n{-t.y, t.x};
    const Vec2d c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
    const double r = std::abs(n.x) * e.x + std::abs(n.y) * e.y, m = dot(c - pc.p[0], n);
    within(dot(a.dir, n), m - r, m + r);
  }
  if (!(u0 <= u1)) return false;  // empty (or NaN)
  // k = (u - phase) / pitch, clamped to [-1, count] before the conversion.
  const double top = double(a.count);
  k0 = std::max(0L, long(std::ceil(std::clamp((u0 - a.phase) / a.pitch, -1.0, top))));
  k1 = std::min(long(a.count) - 1, long(std::floor(std::clamp((u1 - a.phase) / a.pitch, -1.0, top))));
  return k0 <= k1;
}

}  // namespace furrow
