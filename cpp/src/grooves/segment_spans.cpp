// Spans of a footprint axis (paper 5.6's segments): clipping against a
// convex polygon and 1-D subtraction, the segment counterparts of
// ConvexPolygon's clip and FragmentSet's subtract.
#include "grooves/segment_spans.h"

#include <algorithm>
#include <cmath>

namespace furrow {

namespace {
constexpr double kMinSpan = 1e-12;  // of the parameter range [-1, 1]
}

SegmentSpan clipSegment(const ConvexPolygon& p, const Vec2d& o, const Vec2d& d, double lo,
                        double hi, const EdgeWeight& weight) {
  SegmentSpan s;
  s.lo = lo;
  s.hi = hi;
  if (p.empty()) {
    s.hi = s.lo;
    return s;
  }
  const double dLen = length(d);
  for (int i = 0; i < p.n; ++i) {
    const Vec2d a = p.v[i], e = p.v[(i + 1) % p.n] - a;
    // Inside (left of the counter-clockwise edge): f(t) = f0 + t fd >= -tol.
    const double f0 = cross(e, o - a), fd = cross(e, d);
    const double tol = 1e-12 * length(e) * dLen;
    if (fd > 0) {
      const double t = -(f0 + tol) / fd;
      if (t > s.lo) {
        s.lo = t;
        s.wLo = weight(e);
      }
    } else if (fd < 0) {
      const double t = -(f0 + tol) / fd;
      if (t < s.hi) {
        s.hi = t;
        s.wHi = weight(e);
      }
    } else if (f0 < -tol) {  // parallel to the edge, outside it
      s.hi = s.lo;
      return s;
    }
    if (!(s.hi - s.lo > kMinSpan)) {
      s.hi = s.lo;
      return s;
    }
  }
  return s;
}

void subtractSpan(std::vector<SegmentSpan>& set, const SegmentSpan& c, bool shadow,
                  std::vector<SegmentSpan>& tmp) {
  if (c.empty()) return;
  tmp.clear();
  for (const SegmentSpan& s : set) {
    if (c.hi <= s.lo || c.lo >= s.hi) {
      tmp.push_back(s);
      continue;
    }
    // The parts of s before and after c, each ended by c's edge there.
    SegmentSpan before = s, after = s;
    before.hi = c.lo;
    before.wHi = c.wLo;
    before.shadowHi = shadow;
    after.lo = c.hi;
    after.wLo = c.wHi;
    after.shadowLo = shadow;
    if (before.hi - before.lo > kMinSpan) tmp.push_back(before);
    if (after.hi - after.lo > kMinSpan) tmp.push_back(after);
  }
  set.swap(tmp);
}

double spansLength(const std::vector<SegmentSpan>& set) {
  double l = 0;
  for (const SegmentSpan& s : set) l += s.hi - s.lo;
  return l;
}

}  // namespace furrow
