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
// Exactness: u = 0 and u = 1 map to the projected end points themselves, so
// without a light the visible x-ranges tile the projected section exactly
// except at partially masked facets, whose start x_i + u0 (x_{i+1} - x_i)
// reproduces the masking point M to within a few ulps of |M|. Hence
// |sum r_i - 1| <= ~4 eps max|x| / (s1 - s0) when S lies inside the section
// (eps = 2^-53): keep coordinates relative to the footprint centre (as
// PlacedProfile prescribes) so that max|x| is of the order of the footprint
// and the projected section depth, not of the absolute texture position.
#include <cmath>

#include "grooves/section_kernel.h"

namespace furrow {

void facetRatios(const UnifiedSection& s, double tView, const FacetInterval* visible,
                 const FacetInterval* lit, double s0, double s1, double* ratios) {
  const int n = s.facetCount();
  if (n <= 0) return;
  if (!(s1 > s0) || !(s1 - s0 < HUGE_VAL)) {
    for (int i = 0; i < n; ++i) ratios[i] = 0.0;
    return;
  }
  if (!(tView == tView)) tView = 0.0;
  if (tView > kMaxSlope) tView = kMaxSlope;
  if (tView < -kMaxSlope) tView = -kMaxSlope;
  const double len = s1 - s0;
  const Vec2d* p = s.points.data();
  double xi = p[0].x - p[0].y * tView;
  for (int i = 0; i < n; ++i) {
    const double xj = p[i + 1].x - p[i + 1].y * tView;
    double u0 = visible[i].u0, u1 = visible[i].u1;
    if (lit) {
      if (lit[i].u0 > u0) u0 = lit[i].u0;
      if (lit[i].u1 < u1) u1 = lit[i].u1;
    }
    double r = 0.0;
    if (u0 < u1 && xj > xi) {
      const double dx = xj - xi;
      const double a = u0 <= 0.0 ? xi : (u0 >= 1.0 ? xj : xi + u0 * dx);
      const double b = u1 >= 1.0 ? xj : (u1 <= 0.0 ? xi : xi + u1 * dx);
      const double lo = a > s0 ? a : s0;
      const double hi = b < s1 ? b : s1;
      if (hi > lo) r = (hi - lo) / len;  // <= 1: [lo, hi] is inside S
    }
    ratios[i] = r;
    xi = xj;
  }
}

}  // namespace furrow
