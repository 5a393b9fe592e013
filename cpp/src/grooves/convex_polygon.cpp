#include "grooves/convex_polygon.h"

namespace furrow {

double ConvexPolygon::area() const {
  if (n < 3) return 0.0;
  // Relative to the first vertex: footprints far from the UV origin are
  // already centred by the kernel, this keeps slivers exact too.
  double a = 0;
  for (int i = 1; i + 1 < n; ++i) a += cross(v[i] - v[0], v[i + 1] - v[0]);
  return std::max(0.5 * a, 0.0);
}

Vec2d ConvexPolygon::centroid() const {
  if (n == 0) return {};
  double a = 0;
  Vec2d c{0, 0};
  for (int i = 1; i + 1 < n; ++i) {
    const double t = cross(v[i] - v[0], v[i + 1] - v[0]);
    a += t;
    c += (v[i] - v[0] + v[i + 1] - v[0]) * (t / 3.0);
  }
  if (!(a > 0)) {  // degenerate: the vertex mean
    Vec2d m{0, 0};
    for (int i = 0; i < n; ++i) m += v[i];
    return m * (1.0 / n);
  }
  return v[0] + c * (1.0 / a);
}

void ConvexPolygon::bounds(Vec2d& lo, Vec2d& hi) const {
  lo = {INFINITY, INFINITY};
  hi = {-INFINITY, -INFINITY};
  for (int i = 0; i < n; ++i) {
    lo = {std::min(lo.x, v[i].x), std::min(lo.y, v[i].y)};
    hi = {std::max(hi.x, v[i].x), std::max(hi.y, v[i].y)};
  }
}

ConvexPolygon clip(const ConvexPolygon& in, const HalfPlane& h) {
  ConvexPolygon out;
  if (in.n == 0) return out;
  double dPrev = h.eval(in.v[in.n - 1]);
  Vec2d prev = in.v[in.n - 1];
  for (int i = 0; i < in.n; ++i) {
    const Vec2d cur = in.v[i];
    const double d = h.eval(cur);
    if ((dPrev <= 0) != (d <= 0)) {
      // The crossing, interpolated from the side with the smaller |d| so
      // that nearly parallel edges keep their endpoints in place.
      const double t = dPrev / (dPrev - d);
      out.push(prev + (cur - prev) * t);
    }
    if (d <= 0) out.push(cur);
    prev = cur;
    dPrev = d;
  }
  return out;
}

HalfPlane edgeHalfPlane(const ConvexPolygon& p, int i) {
  const Vec2d a = p.v[i], b = p.v[(i + 1) % p.n];
  const Vec2d e = b - a;
  // Inside (left of a counter-clockwise edge) is cross(e, x - a) >= 0.
  return {e.y, -e.x, -(e.y * a.x - e.x * a.y)};
}

ConvexPolygon intersect(const ConvexPolygon& in, const ConvexPolygon& other) {
  ConvexPolygon r = in;
  for (int i = 0; i < other.n && !r.empty(); ++i) r = clip(r, edgeHalfPlane(other, i));
  return r;
}

int FragmentSet::subtract(const ConvexPolygon& q) {
  if (q.empty() || items.empty()) return 0;
  Vec2d qlo, qhi;
  q.bounds(qlo, qhi);
  // A sliver (rounding where faces meet) removes nothing, and its
  // near-zero edges give no usable half-planes: skip it.
  const double extent = std::max(qhi.x - qlo.x, qhi.y - qlo.y);
  if (!(q.area() > 1e-24 * extent * extent) || !(extent > 0)) return 0;
  next.clear();
  int cut = 0;
  for (const ConvexPolygon& f : items) {
    Vec2d lo, hi;
    f.bounds(lo, hi);
    if (hi.x <= qlo.x || lo.x >= qhi.x || hi.y <= qlo.y || lo.y >= qhi.y ||
        items.size() + next.size() > kMaxFragments) {
      next.push_back(f);
      continue;
    }
    ++cut;
    ConvexPolygon rest = f;
    for (int i = 0; i < q.n && !rest.empty(); ++i) {
      const HalfPlane in = edgeHalfPlane(q, i);
      // A repeated vertex is no edge: its half-plane would be everything
      // on both sides and the fragment would be kept twice.
      if (!(std::abs(in.a) + std::abs(in.b) > 1e-15 * extent)) continue;
      const HalfPlane out{-in.a, -in.b, -in.c};
      ConvexPolygon outside = clip(rest, out);
      if (!outside.empty() && outside.area() > 0) next.push_back(outside);
      rest = clip(rest, in);
    }
  }
  items.swap(next);
  return cut;
}

double FragmentSet::area() const {
  double a = 0;
  for (const ConvexPolygon& f : items) a += f.area();
  return a;
}

}  // namespace furrow
