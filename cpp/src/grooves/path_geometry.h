// Local straight approximation of a path (paper 4.2): the point P nearest
// to the footprint centre F, the unit tangent T there, the interpolated
// scale f(t) and the curvature used to decide footprint oversampling.
#pragma once
#include <algorithm>
#include <cmath>

#include "grooves/groove_data.h"

namespace furrow {

struct PathPoint {
  Vec2d P;                 // nearest point on the piece
  Vec2d T;                 // unit tangent (direction of travel)
  double distance2 = 0;    // |F - P|^2
  double scale = 1;        // cross-section scale at P
  double scaleRate = 0;    // |d scale / d arclength|
  double curvature = 0;    // 1 / radius at P
  double t = 0;            // piece parameter in [0, 1]
};

namespace detail {

inline Vec2d bezier(const PathPiece& c, double t) {
  const double s = 1 - t;
  return c.p[0] * (s * s * s) + c.p[1] * (3 * s * s * t) + c.p[2] * (3 * s * t * t) +
         c.p[3] * (t * t * t);
}
inline Vec2d bezierD1(const PathPiece& c, double t) {
  const double s = 1 - t;
  return (c.p[1] - c.p[0]) * (3 * s * s) + (c.p[2] - c.p[1]) * (6 * s * t) +
         (c.p[3] - c.p[2]) * (3 * t * t);
}
inline Vec2d bezierD2(const PathPiece& c, double t) {
  return (c.p[2] - c.p[1] * 2.0 + c.p[0]) * (6 * (1 - t)) + (c.p[3] - c.p[2] * 2.0 + c.p[1]) * (6 * t);
}
inline double bernstein(const double* s, double t) {
  const double u = 1 - t;
  return s[0] * u * u * u + s[1] * 3 * u * u * t + s[2] * 3 * u * t * t + s[3] * t * t * t;
}
inline double bernsteinD1(const double* s, double t) {
  const double u = 1 - t;
  return 3 * ((s[1] - s[0]) * u * u + 2 * (s[2] - s[1]) * u * t + (s[3] - s[2]) * t * t);
}

}  // namespace detail

// F is taken relative to the piece's first point internally so that large
// UV offsets (1e4 and more) do not cost precision (docs/numerics.md).
inline PathPoint nearestPoint(const PathPiece& c, const Vec2d& F) {
  PathPoint r;
  if (!c.cubic) {
    const Vec2d d = c.p[1] - c.p[0], f = F - c.p[0];
    const double len2 = dot(d, d);
    // A zero-length segment (duplicate vertices) has no direction; its
    // neighbours carry the path, so give it an arbitrary tangent.
    r.t = len2 > 0 ? std::clamp(dot(f, d) / len2, 0.0, 1.0) : 0.0;
    r.P = c.p[0] + d * r.t;
    r.T = len2 > 0 ? d * (1.0 / std::sqrt(len2)) : Vec2d{1, 0};
    r.scale = c.s[0] + (c.s[1] - c.s[0]) * r.t;
    r.scaleRate = len2 > 0 ? std::abs(c.s[1] - c.s[0]) / std::sqrt(len2) : 0.0;
  } else {
    // Coarse sampling brackets the global minimum, Newton refines it on
    // g(t) = (B(t) - F) . B'(t).
    double best = 0, bestD = INFINITY;
    constexpr int kSamples = 16;
    for (int k = 0; k <= kSamples; ++k) {
      const double t = double(k) / kSamples;
      const Vec2d q = detail::bezier(c, t) - F;
      const double dd = dot(q, q);
      if (dd < bestD) { bestD = dd; best = t; }
    }
    double t = best;
    for (int it = 0; it < 8; ++it) {
      const Vec2d q = detail::bezier(c, t) - F, d1 = detail::bezierD1(c, t),
                  d2 = detail::bezierD2(c, t);
      const double g = dot(q, d1), dg = dot(d1, d1) + dot(q, d2);
      if (!(std::abs(dg) > 1e-300)) break;
      const double tn = std::clamp(t - g / dg, 0.0, 1.0);
      if (std::abs(tn - t) < 1e-14) { t = tn; break; }
      t = tn;
    }
    r.t = t;
    r.P = detail::bezier(c, t);
    const Vec2d d1 = detail::bezierD1(c, t), d2 = detail::bezierD2(c, t);
    const double speed = length(d1);
    r.T = speed > 0 ? d1 * (1.0 / speed) : normalize(c.p[3] - c.p[0]);
    if (!(length(r.T) > 0)) r.T = {1, 0};
    r.curvature = speed > 0 ? std::abs(cross(d1, d2)) / (speed * speed * speed) : 0.0;
    r.scale = detail::bernstein(c.s, t);
    r.scaleRate = speed > 0 ? std::abs(detail::bernsteinD1(c.s, t)) / speed : 0.0;
  }
  const Vec2d q = F - r.P;
  r.distance2 = dot(q, q);
  return r;
}

}  // namespace furrow
