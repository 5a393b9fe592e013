// The pixel filter as the measure of a footprint on a unified cross-section
// (4.2 with a pixel filter other than the box; docs/grooves.md). The
// footprint is F + x A1 + y A2 with (x, y) in [-1, 1]^2 weighed by
// g(x) g(y) (core/pixel_filter.h, the half-axes spanning the filter's
// support). On a section of binormal B a point lies at s = a x + b y
// (a = A1.B, b = A2.B), so the along-groove integral of the 2-D filter is
// the distribution of a X + b Y for X, Y independent with density g, and a
// facet's clipped interval [lo, hi] weighs cdf(hi) - cdf(lo).
#pragma once
#include "core/pixel_filter.h"

namespace furrow {

// P(a X + b Y <= s) = integral over x of g(x) G((s - a x) / |b|) (the
// smaller half-axis is the one integrated), G the profile's exact cdf.
// Between the kinks of the integrand (x = +-1, (s +- b) / a, and the tent's
// 0 and s / a) the pieces are polynomials of degree <= 3 for box and tent,
// integrated exactly by 2-point Gauss-Legendre; for the Gaussian and
// Blackman-Harris they are analytic and take 12 and 16 points (error below
// 2e-12 against brute force, tests/kernel/test_filtered_measure.py). Pieces
// where G is 0 or 1 are the profile's exact mass.
double projectedFilterCdf(const PixelFilter& f, double a, double b, double s);

}  // namespace furrow
