#include "grooves/array_copies.h"

#include <algorithm>

namespace furrow {

namespace {

// The offsets u along the array direction for which d u lies in [a0, a1]
// (d = the direction's component on some axis), intersected into [u0, u1].
struct OffsetRange {
  double u0 = -INFINITY, u1 = INFINITY;
  void within(double d, double a0, double a1) {
    if (d == 0) {  // the copies do not move along this axis
      if (a0 > 0 || a1 < 0) u0 = INFINITY, u1 = -INFINITY;
      return;
    }
    u0 = std::max(u0, std::min(a0 / d, a1 / d));
    u1 = std::min(u1, std::max(a0 / d, a1 / d));
  }
  // Bounds [plo + dir u, phi + dir u] overlapping [lo, hi] on each axis.
  void overlapping(const Vec2d& dir, const Vec2d& plo, const Vec2d& phi, const Vec2d& lo,
                   const Vec2d& hi) {
    within(dir.x, lo.x - phi.x, hi.x - plo.x);
    within(dir.y, lo.y - phi.y, hi.y - plo.y);
  }
  // The copies k = (u - phase) / pitch in [k0, k1], clamped to [-1, count]
  // before the conversion; false when there is none (or NaN).
  bool copies(const GrooveArray& a, long& k0, long& k1) const {
    if (!(u0 <= u1)) return false;
    const double top = double(a.count);
    k0 = std::max(0L, long(std::ceil(std::clamp((u0 - a.phase) / a.pitch, -1.0, top))));
    k1 = std::min(long(a.count) - 1,
                  long(std::floor(std::clamp((u1 - a.phase) / a.pitch, -1.0, top))));
    return k0 <= k1;
  }
};

}  // namespace

bool copyRange(const GrooveSurface& surf, const GrooveArray& a, const PieceBounds& pb,
               const Vec2d& lo, const Vec2d& hi, long& k0, long& k1) {
  OffsetRange r;
  r.overlapping(a.dir, pb.lo, pb.hi, lo, hi);
  const PathPiece pc = surf.piece(pb.id, surf.cubic(a.templatePath));
  if (!pc.cubic) {
    // Across a straight piece: the copy's line (normal n) within the box's
    // projection onto n, so that a long oblique piece does not bring in
    // every copy its bounds cover.
    const Vec2d t = normalize(pc.p[1] - pc.p[0]), n{-t.y, t.x};
    const Vec2d c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
    const double extent = std::abs(n.x) * e.x + std::abs(n.y) * e.y, m = dot(c - pc.p[0], n);
    r.within(dot(a.dir, n), m - extent, m + extent);
  }
  return r.copies(a, k0, k1);
}

bool arrayEndsNear(const GrooveSurface& surf, const Vec2d& lo, const Vec2d& hi) {
  const Vec2d w{surf.w, surf.w};
  for (const GrooveArray& a : surf.arrays) {
    const PathPiece pc = surf.piece(surf.arrayPieces[a.firstPiece].id, false);
    for (int e = 0; e < 2; ++e) {
      if (e == 0 ? surf.openStart(a.templatePath) : surf.openEnd(a.templatePath)) continue;
      const Vec2d p = pc.p[e];
      OffsetRange r;
      r.overlapping(a.dir, p - w, p + w, lo, hi);
      long k0, k1;
      if (r.copies(a, k0, k1)) return true;
    }
  }
  return false;
}

}  // namespace furrow
