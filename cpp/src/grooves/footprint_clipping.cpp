// Footprint clipping (paper 4.2, equation 3) and the facet ratios r_i of 4.4.
//
// For facet i of the unified section, with view slope tView (x = b - w tView,
// see occlusion.cpp for the conventions), the part that is
//   visible (visible[i], from visibleIntervals with tView)
//   AND lit (lit[i], from visibleIntervals with the light's slope; optional)
// is an interval [u0, u1] of the facet parameter. Mapped to the base line
// with the VIEW projection it is [x(u0), x(u1)], clipped to S = [s0, s1]
// (equation 3), and r_i = clipped length / (s1 - s0).
//
// Exactness: the view-visible x-range of facet i is taken from the projected
// points themselves, not rebuilt from u: u = 0 and u = 1 are x_i and x_{i+1},
// and the start of a facet that the view sweep found partially masked is the
// sweep's running max M itself (mirrored for tView > 0: the end is the
// running min). So without a light the visible ranges tile the projected
// section with shared end points, and |sum r_i - 1| <= ~(facets) eps when S
// lies inside the section, whatever the magnitude of x (offsets, grazing
// slopes). Light boundaries are x_i + u (x_{i+1} - x_i), within a few ulps of
// max|x|; r_i then carries an error of ~4 eps max|x| / (s1 - s0), and so
// does everything that depends on absolute positions: coordinates should be
// relative to the footprint centre (as PlacedProfile prescribes).
#include <algorithm>
#include <cmath>

#include "grooves/filtered_measure.h"
#include "grooves/section_kernel.h"

namespace furrow {

namespace {

// x on the base line of parameter u of the facet [xi, xj] (xj > xi).
inline double atU(double u, double xi, double xj) {
  return u <= 0.0 ? xi : (u >= 1.0 ? xj : xi + u * (xj - xi));
}

// r of one facet with projected ends xi < xj. ext is the view sweep's running
// extremum before this facet (max of the x on its left for tView <= 0, min
// of the x on its right for tView > 0).
inline double facetRatio(double xi, double xj, const FacetInterval& vis, const FacetInterval* lit,
                         bool fromLeft, double ext, double s0, double s1, double len,
                         const FootprintWeight* weight) {
  if (!(vis.u0 < vis.u1)) return 0.0;
  double a, b;
  if (fromLeft) {
    a = vis.u0 <= 0.0 ? xi : (xi < ext && ext < xj ? ext : atU(vis.u0, xi, xj));
    b = atU(vis.u1, xi, xj);
  } else {
    a = atU(vis.u0, xi, xj);
    b = vis.u1 >= 1.0 ? xj : (xi < ext && ext < xj ? ext : atU(vis.u1, xi, xj));
  }
  if (lit) {
    if (!(lit->u0 < lit->u1)) return 0.0;
    const double la = atU(lit->u0, xi, xj), lb = atU(lit->u1, xi, xj);
    if (la > a) a = la;
    if (lb < b) b = lb;
  }
  const double lo = a > s0 ? a : s0;
  const double hi = b < s1 ? b : s1;
  if (!(hi > lo)) return 0.0;
  // max(0, .): the piecewise cdf is monotone only up to rounding (a few ulps
  // where its pieces meet), and a ratio is a measure (docs/numerics.md).
  return weight ? std::max(0.0, weight->cdf(hi) - weight->cdf(lo))
                : (hi - lo) / len;  // <= 1: inside S
}

}  // namespace

double FootprintWeight::cdf(double x) const {
  if (filter) return projectedFilterCdf(*filter, a, b, x);
  double hi = std::abs(a), lo = std::abs(b);
  if (lo > hi) std::swap(hi, lo);
  const double y = std::abs(x);
  double g;  // integral of the density over [0, y]
  if (y >= hi + lo) {
    g = 0.5;
  } else if (lo <= 0.0 || y <= hi - lo) {
    g = y / (2.0 * hi);  // the flat top (all of it when lo = 0)
  } else {
    // Written from z = y - (hi - lo) so that a thin trapezoid (lo << hi)
    // does not cancel: g = y / (2 hi) - z^2 / (8 hi lo).
    const double z = y - (hi - lo);
    g = y / (2.0 * hi) - z * z / (8.0 * hi * lo);
  }
  return x < 0 ? 0.5 - g : 0.5 + g;
}

void facetRatios(const UnifiedSection& s, double tView, const FacetInterval* visible,
                 const FacetInterval* lit, double s0, double s1, double* ratios,
                 const FootprintWeight* weight) {
  const int n = s.facetCount();
  if (n <= 0) return;
  const double len = s1 - s0;
  if (!(s1 > s0) || !(len < HUGE_VAL)) {
    for (int i = 0; i < n; ++i) ratios[i] = 0.0;
    return;
  }
  if (!(tView == tView)) tView = 0.0;
  if (tView > kMaxSlope) tView = kMaxSlope;
  if (tView < -kMaxSlope) tView = -kMaxSlope;
  const Vec2d* p = s.points.data();
  if (tView <= 0.0) {
    // Same order and running max as the view sweep of visibleIntervals.
    double xi = p[0].x - p[0].y * tView;
    double m = xi;
    for (int i = 0; i < n; ++i) {
      const double xj = p[i + 1].x - p[i + 1].y * tView;
      ratios[i] = xj > xi ? facetRatio(xi, xj, visible[i], lit ? lit + i : nullptr, true, m, s0,
                                       s1, len, weight)
                          : 0.0;
      if (xj > m) m = xj;
      xi = xj;
    }
  } else {
    // Mirror image: right to left with the running min.
    double xj = p[n].x - p[n].y * tView;
    double m = xj;
    for (int i = n - 1; i >= 0; --i) {
      const double xi = p[i].x - p[i].y * tView;
      ratios[i] = xj > xi ? facetRatio(xi, xj, visible[i], lit ? lit + i : nullptr, false, m, s0,
                                       s1, len, weight)
                          : 0.0;
      if (xi < m) m = xi;
      xj = xi;
    }
  }
}

}  // namespace furrow
