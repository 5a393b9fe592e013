// Masking and shadowing on a unified cross-section (paper 4.3, equation 4).
//
// Conventions (texture space U, V, W; W = surface normal):
// - The cross-section plane has unit binormal B = (B_u, B_v) in UV and up
//   axis W. A direction d = (d_u, d_v, d_w) is unit and points AWAY from the
//   surface (towards the viewer or the light). On the plane it has
//   d_b = B . (d_u, d_v) and d_w, and slope t = d_b / d_w.
// - A section point (b, w) is seen along d on the base line w = 0 at
//   x = b - w t (the paper's projC = C'_b + C'_w tan(theta'_r) with
//   tan(theta'_r) = -t).
// - Rays from the viewer (or light) descend along -d. For t < 0 the viewer is
//   on the -b side: facets nearer the viewer are on the left, so the sweep
//   runs left to right keeping M = running max of the projected x. Facet i
//   with projected ends x_i, x_{i+1} is
//     completely masked (incl. self-masked)  if x_{i+1} <= M,
//     partially visible on [M, x_{i+1}]       if x_i < M < x_{i+1},
//     fully visible                            otherwise.
//   For t > 0 it is the mirror image (right to left, running min). For t = 0
//   nothing is masked (vertical facets then have zero projected length).
//   A facet parallel to the direction (x_i = x_{i+1}) that is not occluded
//   (x_i = M) counts as visible: t = 0 is then the limit of the sweep, and a
//   facet grazed by a light is lit (its irradiance, proportional to its
//   projected length, is zero anyway).
// - For a heightfield polyline (b non-decreasing, vertical facets allowed)
//   that starts and ends on the ground w = 0 (the infinite base plane beyond),
//   this sweep is exact: a point is hidden iff an earlier point of the
//   polyline (in sweep order) projects beyond it, which by continuity puts a
//   polyline point on the segment between it and the viewer.
#include <cmath>
#include <limits>

#include "grooves/section_kernel.h"

namespace furrow {

double projectionSlope(const Vec2d& B, const Vec3d& d) {
  const double db = B.x * d.x + B.y * d.y;
  const double dw = d.z;
  if (!(db == db) || !(dw == dw)) return 0.0;  // NaN input: treat as no parallax
  if (db == 0.0) return 0.0;                   // in the groove direction or along W
  // |db / dw| > kMaxSlope, written without dividing (dw may be 0 or tiny).
  if (std::fabs(db) >= kMaxSlope * std::fabs(dw))
    return std::copysign(kMaxSlope, dw < 0 ? -db : db);
  return db / dw;
}

namespace {

// Sanitised slope: finite, |t| <= kMaxSlope (NaN -> 0).
inline double clampSlope(double t) {
  if (!(t == t)) return 0.0;
  if (t > kMaxSlope) return kMaxSlope;
  if (t < -kMaxSlope) return -kMaxSlope;
  return t;
}

inline double proj(const Vec2d& p, double t) { return p.x - p.y * t; }

// Bounds of the masked end of a partial interval: strictly inside (0, 1).
constexpr double kTinyU = std::numeric_limits<double>::denorm_min();
constexpr double kBelowOne = 1.0 - std::numeric_limits<double>::epsilon() / 2;

}  // namespace

void visibleIntervals(const UnifiedSection& s, double t, FacetInterval* out) {
  const int n = s.facetCount();
  if (n <= 0) return;
  t = clampSlope(t);
  const Vec2d* p = s.points.data();
  if (t == 0.0) {
    for (int i = 0; i < n; ++i) out[i] = {0.0, 1.0};
    return;
  }
  if (t < 0.0) {
    // Viewer on the -b side: sweep left to right with a running max.
    double m = proj(p[0], t);
    double xi = m;
    for (int i = 0; i < n; ++i) {
      const double xj = proj(p[i + 1], t);
      if (xj < m || (xj == m && xi < m)) {
        out[i] = {0.0, 0.0};  // completely masked or self-masked
      } else if (xi < m) {
        // Partially visible: [m, xj]; xi < m < xj so xj - xi > 0 and, rounding
        // being monotone, 0 <= u0 <= 1. Kept strictly inside (0, 1) so that
        // facetRatios recognises the partial case (and uses m itself).
        const double u0 = (m - xi) / (xj - xi);
        out[i] = {std::fmin(std::fmax(u0, kTinyU), kBelowOne), 1.0};
        m = xj;
      } else {
        out[i] = {0.0, 1.0};
        m = xj;
      }
      xi = xj;
    }
  } else {
    // Viewer on the +b side: sweep right to left with a running min.
    double m = proj(p[n], t);
    double xj = m;
    for (int i = n - 1; i >= 0; --i) {
      const double xi = proj(p[i], t);
      if (xi > m || (xi == m && xj > m)) {
        out[i] = {0.0, 0.0};
      } else if (xj > m) {
        // Partially visible: [xi, m] (mirror image of the case above).
        const double u1 = (m - xi) / (xj - xi);
        out[i] = {0.0, std::fmin(std::fmax(u1, kTinyU), kBelowOne)};
        m = xi;
      } else {
        out[i] = {0.0, 1.0};
        m = xi;
      }
      xj = xi;
    }
  }
}

bool canOcclude(const UnifiedSection& s, double t) {
  const int n = s.facetCount();
  if (n <= 0) return false;
  t = clampSlope(t);
  const Vec2d* p = s.points.data();
  double prev = proj(p[0], t);
  for (int i = 1; i <= n; ++i) {
    const double x = proj(p[i], t);
    if (x < prev) return true;
    prev = x;
  }
  return false;
}

}  // namespace furrow
