// A straight piece's groove as lines and planes (strip.h).
#include "geometry/strip.h"

#include <algorithm>
#include <cmath>

namespace furrow::geometry {
namespace {

Line unitLine(double a, double b, double c) {
  const double n = std::hypot(a, b);
  return {a / n, b / n, c / n};
}

// Part of a convex polygon where the line's value is <= 0.
void clip(const std::vector<Vec2d>& poly, const Line& l, std::vector<Vec2d>& out) {
  out.clear();
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2d p = poly[i], q = poly[(i + 1) % n];
    const double fp = l.at(p.x, p.y), fq = l.at(q.x, q.y);
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && 0 < fq) || (fq < 0 && 0 < fp)) {
      const double t = fp / (fp - fq);
      out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
    }
  }
}

Strip makeStrip(Vec2d origin, Vec2d T, double L, double s0, double ds, const Vec2d* profile,
                int count, int firstFacet, const std::vector<Line>& ends) {
  Strip s;
  const double px = origin.x, py = origin.y, tx = T.x, ty = T.y, bx = -ty, by = tx;
  s.p0 = origin;
  s.T = T;
  s.B = {bx, by};
  s.L = L;
  s.s0 = s0;
  s.ds = ds;
  s.profile = profile;
  s.profileCount = count;
  s.firstFacet = firstFacet;
  const double kRate = ds / L;
  // g_k(X) = b - s b_k = (B - b_k ds/L T).(X - p0) - b_k s0
  for (int k = 0; k < count; ++k) {
    const double bk = profile[k].x;
    const double a = bx - bk * kRate * tx, b = by - bk * kRate * ty;
    s.breaklines.push_back(unitLine(a, b, -(a * px + b * py) - bk * s0));
  }
  const Line g0 = s.breaklines.front(), gl = s.breaklines.back();
  s.boundary = {{-g0.a, -g0.b, -g0.c}, gl};
  for (const Line& e : ends) s.boundary.push_back(unitLine(e.a, e.b, e.c));
  for (int k = 0; k + 1 < count; ++k) {
    const double db = profile[k + 1].x - profile[k].x;
    if (db <= 0.0) {
      s.planes.push_back({});
      s.isVertical.push_back(1);
      s.vertical.push_back(k);
      continue;
    }
    const double m = (profile[k + 1].y - profile[k].y) / db;
    const double ck = profile[k].y - m * profile[k].x;
    const double gu = ck * kRate * tx + m * bx, gv = ck * kRate * ty + m * by;
    s.planes.push_back({gu, gv, s0 * ck - gu * px - gv * py});
    s.isVertical.push_back(0);
  }
  // The outline: a generous frame rectangle clipped by the boundary.
  double bmax = 0;
  for (int k = 0; k < count; ++k) bmax = std::max(bmax, std::abs(profile[k].x));
  const double reach = 4.0 * bmax * (std::abs(s0) + std::abs(ds)) + 1e-12;
  const double lo = -reach - L, hi = 2.0 * L + reach;
  std::vector<Vec2d> poly, next;
  for (const auto& [l, b] : {std::pair{lo, -reach}, {hi, -reach}, {hi, reach}, {lo, reach}})
    poly.push_back({px + l * tx + b * bx, py + l * ty + b * by});
  for (const Line& line : s.boundary) {
    clip(poly, line, next);
    std::swap(poly, next);
    if (poly.empty()) break;
  }
  s.polygon = poly;
  if (!poly.empty()) {
    s.tLo = s.bLo = INFINITY;
    s.tHi = s.bHi = -INFINITY;
  }
  for (const Vec2d& p : poly) {
    const double t = tx * (p.x - px) + ty * (p.y - py), b = bx * (p.x - px) + by * (p.y - py);
    s.tLo = std::min(s.tLo, t);
    s.tHi = std::max(s.tHi, t);
    s.bLo = std::min(s.bLo, b);
    s.bHi = std::max(s.bHi, b);
  }
  const double tol = 1e-9 * (1.0 + reach + L);
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2d p = poly[i], q = poly[(i + 1) % poly.size()];
    for (size_t e = 2; e < s.boundary.size(); ++e) {
      const Line& l = s.boundary[e];
      if (std::abs(l.at(p.x, p.y)) <= tol && std::abs(l.at(q.x, q.y)) <= tol) {
        s.endSegments.push_back({p, q});
        break;
      }
    }
  }
  return s;
}

}  // namespace

bool Strip::inside(double u, double v, double eps) const {
  for (const Line& l : boundary)
    if (!(l.at(u, v) <= eps)) return false;
  return true;
}

double Strip::scaleAt(double u, double v) const {
  const double l = T.x * (u - p0.x) + T.y * (v - p0.y);
  return s0 + ds * l / L;
}

void pieceStrips(Vec2d p0, Vec2d p1, double s0, double s1, const Vec2d* profile,
                 int profileCount, int firstFacet, Vec2d m0, Vec2d m1, std::vector<Strip>& out) {
  const double px = p0.x, py = p0.y, qx = p1.x, qy = p1.y;
  const double L = std::hypot(qx - px, qy - py);
  const Vec2d T{(qx - px) / L, (qy - py) / L};
  const double tx = T.x, ty = T.y;
  const double tp = tx * px + ty * py, tq = tx * qx + ty * qy;
  const bool mitre0 = std::abs(m0.x * ty - m0.y * tx) > 1e-12;
  const bool mitre1 = std::abs(m1.x * ty - m1.y * tx) > 1e-12;
  const Line after0{-m0.x, -m0.y, m0.x * px + m0.y * py};
  const Line before1{m1.x, m1.y, -(m1.x * qx + m1.y * qy)};
  auto keep = [&](Strip&& s) {
    if (!s.empty()) out.push_back(std::move(s));
  };
  if (s1 == s0) {
    // Constant scale: the strip simply ends on the bisectors (both sides of a
    // bisector have the same cross-section there).
    keep(makeStrip(p0, T, L, s0, 0.0, profile, profileCount, firstFacet,
                   {mitre0 ? after0 : Line{-tx, -ty, tp}, mitre1 ? before1 : Line{tx, ty, -tq}}));
    return;
  }
  std::vector<Line> ends{{-tx, -ty, tp}, {tx, ty, -tq}};  // 0 <= l <= L
  if (mitre0) ends.push_back(after0);
  if (mitre1) ends.push_back(before1);
  keep(makeStrip(p0, T, L, s0, s1 - s0, profile, profileCount, firstFacet, ends));
  if (mitre0)  // l <= 0, after the mitre
    keep(makeStrip(p0, T, L, s0, 0.0, profile, profileCount, firstFacet, {{tx, ty, -tp}, after0}));
  if (mitre1)
    keep(makeStrip(p1, T, L, s1, 0.0, profile, profileCount, firstFacet, {{-tx, -ty, tq}, before1}));
}

}  // namespace furrow::geometry
