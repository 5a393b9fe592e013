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

// The part [a, b] of the facet with projected ends xi < xj that is visible
// and lit; false when there is none. ext is the view sweep's running
// extremum before this facet (max of the x on its left for tView <= 0, min
// of the x on its right for tView > 0).
inline bool facetSpan(double xi, double xj, const FacetInterval& vis, const FacetInterval* lit,
                      bool fromLeft, double ext, double& a, double& b) {
  if (!(vis.u0 < vis.u1)) return false;
  if (fromLeft) {
    a = vis.u0 <= 0.0 ? xi : (xi < ext && ext < xj ? ext : atU(vis.u0, xi, xj));
    b = atU(vis.u1, xi, xj);
  } else {
    a = atU(vis.u0, xi, xj);
    b = vis.u1 >= 1.0 ? xj : (xi < ext && ext < xj ? ext : atU(vis.u1, xi, xj));
  }
  if (lit) {
    if (!(lit->u0 < lit->u1)) return false;
    const double la = atU(lit->u0, xi, xj), lb = atU(lit->u1, xi, xj);
    if (la > a) a = la;
    if (lb < b) b = lb;
  }
  return true;
}

// The footprint's weight of [a, b]: clipped to S = [s0, s1] (equation 3),
// its length over len = s1 - s0, or its measure under the projected box
// filter.
inline double clippedMeasure(double a, double b, double s0, double s1, double len,
                             const FootprintWeight* weight) {
  const double lo = a > s0 ? a : s0;
  const double hi = b < s1 ? b : s1;
  if (!(hi > lo)) return 0.0;
  // max(0, .): the piecewise cdf is monotone only up to rounding (a few ulps
  // where its pieces meet), and a ratio is a measure (docs/numerics.md).
  return weight ? std::max(0.0, weight->cdf(hi) - weight->cdf(lo))
                : (hi - lo) / len;  // <= 1: inside S
}

// r of one facet with projected ends xi < xj (facetSpan, then the weight).
inline double facetRatio(double xi, double xj, const FacetInterval& vis, const FacetInterval* lit,
                         bool fromLeft, double ext, double s0, double s1, double len,
                         const FootprintWeight* weight) {
  double a, b;
  if (!facetSpan(xi, xj, vis, lit, fromLeft, ext, a, b)) return 0.0;
  return clippedMeasure(a, b, s0, s1, len, weight);
}

// One sweep over the facets in the view sweep's order (left to right with
// the running max for tView <= 0, mirrored for tView > 0), calling
// visit(i, xi, xj, fromLeft, ext) for each facet facing the viewer.
template <class Visit>
void sweepFacets(const UnifiedSection& s, double tView, Visit&& visit) {
  const int n = s.facetCount();
  const Vec2d* p = s.points.data();
  if (tView <= 0.0) {
    double xi = p[0].x - p[0].y * tView;
    double m = xi;
    for (int i = 0; i < n; ++i) {
      const double xj = p[i + 1].x - p[i + 1].y * tView;
      visit(i, xi, xj, true, m);
      if (xj > m) m = xj;
      xi = xj;
    }
  } else {
    double xj = p[n].x - p[n].y * tView;
    double m = xj;
    for (int i = n - 1; i >= 0; --i) {
      const double xi = p[i].x - p[i].y * tView;
      visit(i, xi, xj, false, m);
      if (xi < m) m = xi;
      xj = xi;
    }
  }
}

double clampedSlope(double t) {
  if (!(t == t)) return 0.0;
  return std::clamp(t, -kMaxSlope, kMaxSlope);
}

// The density of the footprint's weight at x: 1 / len on S, or the
// projected box filter's trapezoid (the derivative of FootprintWeight::cdf).
double density(double x, double s0, double s1, double len, const FootprintWeight* weight) {
  if (!weight) return x > s0 && x < s1 ? 1.0 / len : 0.0;
  double hi = std::abs(weight->a), lo = std::abs(weight->b);
  if (lo > hi) std::swap(hi, lo);
  const double y = std::abs(x);
  if (y >= hi + lo) return 0.0;
  if (lo <= 0.0 || y <= hi - lo) return 1.0 / (2.0 * hi);
  return (hi + lo - y) / (4.0 * hi * lo);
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
  sweepFacets(s, clampedSlope(tView), [&](int i, double xi, double xj, bool fromLeft, double m) {
    ratios[i] = xj > xi ? facetRatio(xi, xj, visible[i], lit ? lit + i : nullptr, fromLeft, m, s0,
                                     s1, len, weight)
                        : 0.0;
  });
}

void facetSpans(const UnifiedSection& s, double tView, const FacetInterval* visible,
                const FacetInterval* lit, FacetInterval* spans) {
  sweepFacets(s, clampedSlope(tView), [&](int i, double xi, double xj, bool fromLeft, double m) {
    double a = 0, b = 0;
    if (!(xj > xi) || !facetSpan(xi, xj, visible[i], lit ? lit + i : nullptr, fromLeft, m, a, b))
      a = b = 0;
    spans[i] = {a, b};
  });
}

Vec2d facetSeenPoint(const UnifiedSection& s, int i, double tView, const FacetInterval& visible,
                     double s0, double s1) {
  const Vec2d p = s.points[size_t(i)], q = s.points[size_t(i) + 1];
  const double t = clampedSlope(tView);
  // x = b - w t along the facet, linear in its parameter u (p at 0, q at 1).
  const double xi = p.x - p.y * t, xj = q.x - q.y * t;
  double u0 = std::max(visible.u0, 0.0), u1 = std::min(visible.u1, 1.0);
  if (!(xj > xi) || !(u1 > u0)) return {0.5 * (xi + xj), 0.5 * (p.y + q.y)};
  const double c0 = std::max(u0, (s0 - xi) / (xj - xi)), c1 = std::min(u1, (s1 - xi) / (xj - xi));
  if (c1 > c0) u0 = c0, u1 = c1;
  const double u = 0.5 * (u0 + u1);
  return {xi + (xj - xi) * u, p.y + (q.y - p.y) * u};
}

// Sum over i < count of the weight of span + i P (paper 4.2 on a periodic
// run). The weight's density is linear between its breakpoints (the ends
// of S and the trapezoid's knees), so the weight of an interval lying
// between two of them is its length times the density at its midpoint, and
// that is linear in i: a stretch of such shifts sums exactly to (count)
// (length) (density at the mean midpoint). Only the shifts whose interval
// straddles a breakpoint are weighed one by one, as facetRatios does.
double periodicMeasure(const FacetInterval& span, double P, long count, double s0, double s1,
                       const FootprintWeight* weight) {
  const double a = span.u0, b = span.u1, len = s1 - s0;
  if (!(b > a) || count <= 0 || !(s1 > s0) || !(len < HUGE_VAL) || !(P > 0)) return 0.0;
  double knots[6] = {s0, s1, 0, 0, 0, 0};
  int nk = 2;
  if (weight) {
    double hi = std::abs(weight->a), lo = std::abs(weight->b);
    if (lo > hi) std::swap(hi, lo);
    for (double k : {hi + lo, hi - lo}) knots[nk++] = k, knots[nk++] = -k;
  }
  std::sort(knots, knots + nk);
  const auto at = [&](long i) { return double(i) * P; };
  const auto stretch = [&](long i0, long i1) {  // every interval inside one piece
    const double mid = 0.5 * (a + b) + 0.5 * (at(i0) + at(i1));
    return double(i1 - i0 + 1) * (b - a) * density(mid, s0, s1, len, weight);
  };
  double sum = 0;
  long i = 0;
  for (int k = 0; k < nk && i < count; ++k) {
    const double knot = knots[k];
    // The shifts whose interval ends at or before this knot.
    long last = long(std::clamp(std::floor((knot - b) / P), double(i) - 1, double(count - 1)));
    while (last >= i && b + at(last) > knot) --last;
    while (last + 1 < count && b + at(last + 1) <= knot) ++last;
    if (last >= i) sum += stretch(i, last), i = last + 1;
    for (; i < count && a + at(i) < knot; ++i)  // straddling it
      sum += clippedMeasure(a + at(i), b + at(i), s0, s1, len, weight);
  }
  return sum;  // the shifts left are past the last knot: outside S
}

}  // namespace furrow
