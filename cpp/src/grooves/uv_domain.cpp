// The surface's UV domain D as half-planes (uv_domain.h).
#include "grooves/uv_domain.h"

#include <algorithm>
#include <cmath>

namespace furrow {

bool UvDomain::holds(const Vec2d& lo, const Vec2d& hi) const {
  for (const HalfPlane& h : planes) {
    // The box's corner farthest out along the plane's normal.
    const Vec2d c{h.a > 0 ? hi.x : lo.x, h.b > 0 ? hi.y : lo.y};
    if (!(h.eval(c) <= 0)) return false;
  }
  return true;
}

void UvDomain::relativeTo(const Vec2d& origin, std::vector<HalfPlane>& out) const {
  out.resize(planes.size());
  for (size_t i = 0; i < planes.size(); ++i) {
    const HalfPlane& h = planes[i];
    out[i] = {h.a, h.b, h.eval(origin)};
  }
}

UvDomain convexDomain(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b, double tolerance) {
  UvDomain d;
  if (a.size() != b.size() || a.size() < 3) return d;
  for (size_t i = 0; i < a.size(); ++i) {
    const Vec2d e = b[i] - a[i];
    const double len = length(e);
    if (!(len > tolerance) || !std::isfinite(len)) return UvDomain{};
    // Inside on the edge's left: the outward normal is (e.y, -e.x).
    const HalfPlane h{e.y / len, -e.x / len, -(e.y * a[i].x - e.x * a[i].y) / len};
    const bool seen = std::any_of(d.planes.begin(), d.planes.end(), [&](const HalfPlane& g) {
      return std::abs(g.a - h.a) <= 1e-9 && std::abs(g.b - h.b) <= 1e-9 &&
             std::abs(g.c - h.c) <= tolerance;
    });
    if (seen) continue;
    if (d.planes.size() == size_t(kMaxDomainPlanes)) return UvDomain{};
    d.planes.push_back(h);
  }
  // Convex and one loop: every edge end on the inside of every line (a
  // concave corner or a hole's edges put some end outside another line).
  for (const HalfPlane& h : d.planes)
    for (size_t i = 0; i < a.size(); ++i)
      if (h.eval(a[i]) > tolerance || h.eval(b[i]) > tolerance) return UvDomain{};
  if (d.planes.size() < 3) return UvDomain{};
  return d;
}

int cutVertical(const Vec3d* in, int n, Vec3d* out, const HalfPlane& h) {
  int m = 0;
  const Vec3d* prev = &in[n - 1];
  double dPrev = h.eval({prev->x, prev->y});
  for (int i = 0; i < n; ++i) {
    const Vec3d& cur = in[i];
    const double d = h.eval({cur.x, cur.y});
    if ((dPrev <= 0) != (d <= 0) && m < ConvexPolygon::kMaxVertices)
      out[m++] = *prev + (cur - *prev) * (dPrev / (dPrev - d));
    if (d <= 0 && m < ConvexPolygon::kMaxVertices) out[m++] = cur;
    prev = &cur;
    dPrev = d;
  }
  return m;
}

}  // namespace furrow
