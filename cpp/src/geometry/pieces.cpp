// Paths -> straight pieces, Bezier tessellation and repeat copies (pieces.h).
#include "geometry/pieces.h"

#include <cmath>
#include <stdexcept>

#include "grooves/path_geometry.h"

namespace furrow::geometry {
namespace {

constexpr int kMaxBezierDepth = 16;  // 65536 chords per piece at most
// |T_prev + T| = 2 cos(turn / 2): joints turning by more than 60 degrees keep
// perpendicular ends.
const double kMitreMinNorm = 2.0 * std::cos(30.0 * M_PI / 180.0);

double distanceToLine(Vec2d p, Vec2d a, Vec2d b) {
  const Vec2d d = b - a;
  const double n = std::hypot(d.x, d.y);
  if (n == 0.0) return std::hypot(p.x - a.x, p.y - a.y);
  return std::abs(d.x * (p.y - a.y) - d.y * (p.x - a.x)) / n;
}

struct Span {
  Vec2d c[4];
  double t1;
  int depth;
};

// One path as a polyline (closed if periodic): vertices and scales.
void pathPolyline(const Vec2d* pts, const double* scl, int n, bool cubic, bool periodic,
                  double tol, std::vector<Vec2d>& verts, std::vector<double>& vs) {
  verts.clear();
  vs.clear();
  if (n == 0) return;
  if (!cubic) {
    verts.assign(pts, pts + n);
    vs.assign(scl, scl + n);
    if (periodic && n >= 2) {
      verts.push_back(pts[0]);
      vs.push_back(scl[0]);
    }
    return;
  }
  const int count = periodic ? n / 3 : (n - 1) / 3;
  verts.push_back(pts[0]);
  vs.push_back(scl[0]);
  for (int k = 0; k < count; ++k) {
    Vec2d c[4];
    double s[4];
    for (int i = 0; i < 4; ++i) {
      c[i] = pts[(3 * k + i) % n];
      s[i] = scl[(3 * k + i) % n];
    }
    bezierPolyline(c, s, tol, false, verts, vs);
  }
}

}  // namespace

void bezierPolyline(const Vec2d control[4], const double scales[4], double tolerance,
                    bool withFirst, std::vector<Vec2d>& points, std::vector<double>& outScales) {
  // Depth first, left half first: the parameters come out sorted.
  std::vector<double> params;
  if (withFirst) params.push_back(0.0);
  std::vector<Span> stack;
  stack.push_back({{control[0], control[1], control[2], control[3]}, 1.0, 0});
  while (!stack.empty()) {
    const Span sp = stack.back();
    stack.pop_back();
    const Vec2d* c = sp.c;
    const bool flat = 0.75 * std::max(distanceToLine(c[1], c[0], c[3]),
                                      distanceToLine(c[2], c[0], c[3])) <= tolerance;
    if (sp.depth >= kMaxBezierDepth || flat) {
      params.push_back(sp.t1);
      continue;
    }
    const Vec2d p01 = (c[0] + c[1]) * 0.5, p12 = (c[1] + c[2]) * 0.5, p23 = (c[2] + c[3]) * 0.5;
    const Vec2d p012 = (p01 + p12) * 0.5, p123 = (p12 + p23) * 0.5, mid = (p012 + p123) * 0.5;
    const double tm = sp.t1 - std::ldexp(1.0, -sp.depth - 1);  // the span is [t1 - 2^-d, t1]
    stack.push_back({{mid, p123, p23, c[3]}, sp.t1, sp.depth + 1});
    stack.push_back({{c[0], p01, p012, mid}, tm, sp.depth + 1});
  }
  const double xs[4] = {control[0].x, control[1].x, control[2].x, control[3].x};
  const double ys[4] = {control[0].y, control[1].y, control[2].y, control[3].y};
  for (double t : params) {
    points.push_back({detail::bernstein(xs, t), detail::bernstein(ys, t)});
    outScales.push_back(detail::bernstein(scales, t));
  }
}

void StraightPieces::append(const StraightPieces& o, size_t k, Vec2d shift) {
  p0.push_back(o.p0[k] + shift);
  p1.push_back(o.p1[k] + shift);
  s0.push_back(o.s0[k]);
  s1.push_back(o.s1[k]);
  profile.push_back(o.profile[k]);
  path.push_back(o.path[k]);
  m0.push_back(o.m0[k]);
  m1.push_back(o.m1[k]);
}

StraightPieces straightPieces(const GrooveSurfaceInput& in, double tolerance) {
  const size_t npath = in.pathCounts.size();
  if (in.pathProfiles.size() != npath || in.pathCubic.size() != npath ||
      in.pathPeriodic.size() != npath)
    throw std::invalid_argument("paths: one profile, curve type and periodic flag per path");
  if (in.pathScales.size() != in.pathPoints.size())
    throw std::invalid_argument("path_scales: one scale per path vertex");
  StraightPieces out;
  std::vector<Vec2d> verts, T;
  std::vector<double> vs;
  size_t first = 0;
  for (size_t i = 0; i < npath; ++i) {
    const int n = in.pathCounts[i];
    if (n < 0 || first + size_t(n) > in.pathPoints.size())
      throw std::invalid_argument("path_counts: more vertices than path_points");
    if (in.pathProfiles[i] < 0 || size_t(in.pathProfiles[i]) >= in.profileCounts.size())
      throw std::invalid_argument("path_profiles: profile index out of range");
    const bool cubic = in.pathCubic[i], periodic = in.pathPeriodic[i];
    pathPolyline(in.pathPoints.data() + first, in.pathScales.data() + first, n, cubic, periodic,
                 tolerance, verts, vs);
    first += size_t(n);
    const size_t start = out.size();
    for (size_t k = 0; k + 1 < verts.size(); ++k) {
      if (verts[k].x == verts[k + 1].x && verts[k].y == verts[k + 1].y) continue;
      out.p0.push_back(verts[k]);
      out.p1.push_back(verts[k + 1]);
      out.s0.push_back(vs[k]);
      out.s1.push_back(vs[k + 1]);
      out.profile.push_back(in.pathProfiles[i]);
      out.path.push_back(int32_t(i));
    }
    // End normals of the path's kept segments: tangents, or joint bisectors.
    const size_t m = out.size() - start;
    T.resize(m);
    for (size_t k = 0; k < m; ++k) {
      const Vec2d d = out.p1[start + k] - out.p0[start + k];
      const double n = std::sqrt(dot(d, d));
      T[k] = {d.x / n, d.y / n};
      out.m0.push_back(T[k]);
      out.m1.push_back(T[k]);
    }
    if (cubic && m > 1) {
      auto bisector = [&](size_t k) {  // the joint before segment k
        const Vec2d b = T[(k + m - 1) % m] + T[k];
        const double norm = std::sqrt(dot(b, b));
        return norm >= kMitreMinNorm ? Vec2d{b.x / norm, b.y / norm} : T[k];
      };
      for (size_t k = periodic ? 0 : 1; k < m; ++k) out.m0[start + k] = bisector(k);
      for (size_t k = 0; k + 1 < m; ++k) out.m1[start + k] = bisector(k + 1);
      if (periodic) out.m1[start + m - 1] = bisector(0);
    }
  }
  return out;
}

StraightPieces repeatCopies(const StraightPieces& pieces, const std::vector<double>& reach,
                            Vec2d lo, Vec2d hi) {
  StraightPieces out;
  for (size_t k = 0; k < pieces.size(); ++k) {
    const Vec2d a = pieces.p0[k], b = pieces.p1[k];
    const Vec2d plo{std::min(a.x, b.x) - reach[k], std::min(a.y, b.y) - reach[k]};
    const Vec2d phi{std::max(a.x, b.x) + reach[k], std::max(a.y, b.y) + reach[k]};
    const int64_t i0u = int64_t(std::floor(lo.x - phi.x)), i1u = int64_t(std::ceil(hi.x - plo.x));
    const int64_t i0v = int64_t(std::floor(lo.y - phi.y)), i1v = int64_t(std::ceil(hi.y - plo.y));
    for (int64_t du = i0u; du <= i1u; ++du)
      for (int64_t dv = i0v; dv <= i1v; ++dv)
        if (plo.x + double(du) <= hi.x && phi.x + double(du) >= lo.x &&
            plo.y + double(dv) <= hi.y && phi.y + double(dv) >= lo.y)
          out.append(pieces, k, {double(du), double(dv)});
  }
  return out;
}

}  // namespace furrow::geometry
