#include "grooves/convex_polygon.h"

#include <utility>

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

namespace {

// clip into caller-owned `out` (not `in`).
void clipInto(const ConvexPolygon& in, const HalfPlane& h, ConvexPolygon& out) {
  out.n = 0;
  if (in.n == 0) return;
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
}

}  // namespace

ConvexPolygon clip(const ConvexPolygon& in, const HalfPlane& h) {
  ConvexPolygon out;
  clipInto(in, h, out);
  return out;
}

namespace {

// clip(in, h) and clip(in, -h) in one pass, vertex for vertex the same: the
// part with h.eval <= 0 into `inside`, the part with h.eval >= 0 into
// `outside` (a vertex on the line is in both).
void split(const ConvexPolygon& in, const HalfPlane& h, ConvexPolygon& inside,
           ConvexPolygon& outside) {
  inside.n = outside.n = 0;
  if (in.n == 0) return;
  double dPrev = h.eval(in.v[in.n - 1]);
  Vec2d prev = in.v[in.n - 1];
  for (int i = 0; i < in.n; ++i) {
    const Vec2d cur = in.v[i];
    const double d = h.eval(cur);
    const bool crossIn = (dPrev <= 0) != (d <= 0), crossOut = (dPrev >= 0) != (d >= 0);
    if (crossIn || crossOut) {
      const Vec2d x = prev + (cur - prev) * (dPrev / (dPrev - d));
      if (crossIn) inside.push(x);
      if (crossOut) outside.push(x);
    }
    if (d <= 0) inside.push(cur);
    if (d >= 0) outside.push(cur);
    prev = cur;
    dPrev = d;
  }
}

}  // namespace

HalfPlane edgeHalfPlane(const ConvexPolygon& p, int i) {
  // The next vertex without an integer division (the kernel forms these
  // half-planes for every edge of every clip and subtraction).
  const Vec2d a = p.v[i], b = p.v[i + 1 < p.n ? i + 1 : 0];
  const Vec2d e = b - a;
  // Inside (left of a counter-clockwise edge) is cross(e, x - a) >= 0.
  return {e.y, -e.x, -(e.y * a.x - e.x * a.y)};
}

ConvexPolygon withoutNearDuplicates(const ConvexPolygon& p) {
  Vec2d lo, hi;
  p.bounds(lo, hi);
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  // Vertices a clip put within rounding of each other (a vertex on the
  // clipping line) are one: the edge between them has no direction, and a
  // half-plane from its rounding noise would cut anywhere.
  const double merge2 = 1e-24 * extent * extent;
  ConvexPolygon q;
  for (int i = 0; i < p.n; ++i) {
    const Vec2d d = q.n > 0 ? p.v[i] - q.v[q.n - 1] : Vec2d{1, 1};
    if (q.n == 0 || dot(d, d) > merge2) q.push(p.v[i]);
  }
  while (q.n > 1 && dot(q.v[q.n - 1] - q.v[0], q.v[q.n - 1] - q.v[0]) <= merge2) --q.n;
  return q;
}

ConvexPolygon intersect(const ConvexPolygon& in, const ConvexPolygon& other) {
  return intersectClean(in, withoutNearDuplicates(other));
}

ConvexPolygon intersectClean(const ConvexPolygon& in, const ConvexPolygon& other) {
  if (other.empty()) return ConvexPolygon{};
  // Clipped edge by edge between two buffers: no copy of the polygon per
  // edge (the kernel clips every face seen against the footprint).
  ConvexPolygon a, b;
  const ConvexPolygon* r = &in;
  ConvexPolygon* next = &a;
  for (int i = 0; i < other.n && !r->empty(); ++i) {
    clipInto(*r, edgeHalfPlane(other, i), *next);
    r = next;
    next = next == &a ? &b : &a;
  }
  return *r;
}

int FragmentSet::subtract(const ConvexPolygon& qIn) {
  if (qIn.empty() || items.empty()) return 0;
  const ConvexPolygon q = withoutNearDuplicates(qIn);
  Vec2d qlo, qhi;
  q.bounds(qlo, qhi);
  const double extent = std::max(qhi.x - qlo.x, qhi.y - qlo.y);
  // A sliver (rounding where faces meet) removes nothing: skip it.
  if (q.empty() || !(q.area() > 1e-24 * extent * extent)) return 0;
  int cut = 0;
  // An edge of either polygon with the other wholly outside it (up to
  // rounding: polygons that share an edge) separates them: the fragment is
  // kept whole, not split along q's edges into pieces and a sliver. Edges
  // shorter than 1e-9 of the extent (rounding's own, between vertices a
  // clip put nearly together) have no reliable direction and are not used.
  const double tol = 1e-12 * extent;
  auto separates = [tol](const ConvexPolygon& a, const ConvexPolygon& b) {
    for (int i = 0; i < a.n; ++i) {
      const HalfPlane h = edgeHalfPlane(a, i);
      const double len = std::max(std::abs(h.a), std::abs(h.b));
      if (!(len > 1e3 * tol)) continue;
      const double t = -tol * len;
      int k = 0;
      while (k < b.n && h.eval(b.v[k]) >= t) ++k;
      if (k == b.n) return true;
    }
    return false;
  };
  // Is fragment f kept whole, with `kept` fragments already in the result?
  auto whole = [&](const ConvexPolygon& f, size_t kept) {
    Vec2d lo, hi;
    f.bounds(lo, hi);
    return hi.x <= qlo.x || lo.x >= qhi.x || hi.y <= qlo.y || lo.y >= qhi.y ||
           items.size() + kept > kMaxFragments || separates(q, f) || separates(f, q);
  };
  // Most subtrahends cut nothing (a neighbouring face sharing an edge): the
  // fragments stay as they are, none copied. From the first one cut on, the
  // result is built in `next`.
  size_t first = 0;
  while (first < items.size() && whole(items[first], first)) ++first;
  if (first == items.size()) return 0;
  next.assign(items.begin(), items.begin() + long(first));
  for (size_t j = first; j < items.size(); ++j) {
    const ConvexPolygon& f = items[j];
    if (j > first && whole(f, next.size())) {
      next.push_back(f);
      continue;
    }
    ++cut;
    ConvexPolygon bufA = f, bufB, outside;
    ConvexPolygon *rest = &bufA, *inside = &bufB;
    for (int i = 0; i < q.n && !rest->empty(); ++i) {
      split(*rest, edgeHalfPlane(q, i), *inside, outside);
      if (!outside.empty() && outside.area() > 0) next.push_back(outside);
      std::swap(rest, inside);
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

Vec2d FragmentSet::centroid() const {
  double a = 0;
  Vec2d c{0, 0};
  for (const ConvexPolygon& f : items) {
    const double fa = f.area();
    a += fa;
    c += f.centroid() * fa;
  }
  return a > 0 ? c * (1.0 / a) : Vec2d{0, 0};
}

}  // namespace furrow
