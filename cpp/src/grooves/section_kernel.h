// The per-footprint 2-D kernel of paper sections 4.2-4.3 on a unified
// cross-section: merge placed profiles by the heightfield rule, project with
// the view and light slopes, mask, shadow, clip to the footprint segment and
// return each facet's ratio r_i (section 4.4). Pure functions: no globals, no
// allocation beyond the caller's reusable scratch, thread-safe.
#pragma once
#include "core/pixel_filter.h"
#include "grooves/cross_section.h"

namespace furrow {

// Merge placed profiles into one cross-section by the heightfield rule
// (docs/grooves.md): where any groove penetrates (h < 0), H = the minimum of
// those heights; elsewhere H = the maximum of the h >= 0; H = 0 (ground)
// outside all grooves. The result spans [bMin, bMax] (ground is added on
// both sides so that the footprint and every projection lie inside),
// extended to the profiles' own range if they reach beyond it. Profiles may
// come in any order and may overlap in b; non-overlapping profiles are
// concatenated with ground facets between them (the common case, no
// envelope work). out.sources[i] = (groove, facet of the ORIGINAL profile,
// i.e. count - 2 - k for placed facet k of a mirrored one), (-1, -1) for
// ground; a vertical facet where H jumps takes the source of the profile wall
// there, else of the higher side. Repeated points are dropped. Allocation:
// only growth of out's vectors (out.points, out.sources, out.scratch);
// reuse `out` across calls. Algorithm: unify_section.cpp.
void unifySection(const PlacedProfile* profiles, int count, double bMin, double bMax,
                  UnifiedSection& out);

// Slope of a direction d (unit, texture space) on the cross-section plane
// with binormal B: t = (B . d_uv) / d_w. A point (b, w) of the section is
// seen at x = b - w * t on the base line (the paper's projC with
// tan(theta'_r) = -t). |t| is clamped to kMaxSlope so grazing directions
// stay finite (docs/numerics.md): d_w = 0 gives +-kMaxSlope (0 when d_b = 0
// too), NaN components give 0. Every kernel function clamps t the same way.
constexpr double kMaxSlope = 1e12;
double projectionSlope(const Vec2d& B, const Vec3d& d);

// Visible part of each facet from direction slope t (masking, equation 4),
// as an interval of the facet parameter u in [0, 1] (u = 0 at points[i]);
// an empty interval (u0 >= u1) when completely masked or self-masked. A
// partially masked facet has its masked end strictly inside (0, 1) (u0 > 0
// for t < 0, u1 < 1 for t > 0) even where the ratio rounds to 0 or 1. With t
// = 0 every interval is [0, 1]; a facet parallel to the direction that is
// not occluded counts as visible. Conventions: occlusion.cpp.
struct FacetInterval {
  double u0 = 0, u1 = 0;
};
void visibleIntervals(const UnifiedSection& s, double t, FacetInterval* out);

// Ratios r_i (section 4.4): the length, on the base line projected with the
// view slope tView, of the part of facet i that is visible, lit (when lit !=
// nullptr: the light's visible intervals from visibleIntervals with the light
// slope) and inside the footprint segment S = [s0, s1] (equation 3), divided
// by s1 - s0. Sum over facets <= 1; == 1 to ~facets * eps without a light
// when S lies inside the section. s1 > s0 required (else all 0). `visible`
// is visibleIntervals(s, tView) (or all [0, 1] to disable masking).
// Precision: footprint_clipping.cpp.
// The pixel footprint's box filter projected on B. A parallelogram whose
// half-axes project to a and b spreads along B as U(-a, a) + U(-b, b), a
// trapezoid on [-(a + b), a + b]: its CDF weighs each facet's clipped interval
// exactly (an alternative to the paper's uniform segment, 4.2). With a
// pixel filter other than the box (`filter`, its support spanned by the
// half-axes) the same support is weighed by the filter projected on B
// (grooves/filtered_measure.h).
struct FootprintWeight {
  double a = 0, b = 0;  // |A1 . B|, |A2 . B|
  const PixelFilter* filter = nullptr;  // null: the box
  double halfWidth() const { return a + b; }
  double cdf(double x) const;  // in [0, 1], x measured from the footprint centre
};

void facetRatios(const UnifiedSection& s, double tView, const FacetInterval* visible,
                 const FacetInterval* lit, double s0, double s1, double* ratios,
                 const FootprintWeight* weight = nullptr);

// The x-interval on the base line of each facet's part that is visible and
// lit, as facetRatios weighs it before the footprint clip: spans[i] =
// {x0, x1} (stored in u0, u1), x0 >= x1 when there is none.
void facetSpans(const UnifiedSection& s, double tView, const FacetInterval* visible,
                const FacetInterval* lit, FacetInterval* spans);

// The middle of facet i's visible part inside S (the part the footprint
// sees; `visible` its visibleIntervals entry): {x, w}, its height w, where
// a light at a finite distance lights it, and x on the base line (from the
// footprint centre along B) where the view ray through that point crosses
// the surface's plane, where it is seen from (grooved_shading.cpp). A facet
// seen only outside S takes its visible part's, one seen edge-on its
// middle. O(1): only the facets that contribute ask.
Vec2d facetSeenPoint(const UnifiedSection& s, int i, double tView, const FacetInterval& visible,
                     double s0, double s1);

// Sum over i = 0 .. count - 1 of the footprint weight (as facetRatios's) of
// the interval span + i P, P > 0: one facet of every period of a periodic
// run (docs/grooves.md, cost per footprint). Exact: closed form over the
// shifts whose interval lies between two breakpoints of the weight's
// density, one by one for the few that straddle one; O(breakpoints +
// straddlers), whatever count is. Only for the box filter's weights (S
// uniform, or the trapezoid): it relies on their density being linear
// between breakpoints; a pixel filter of another shape needs its own sum.
double periodicMeasure(const FacetInterval& span, double P, long count, double s0, double s1,
                       const FootprintWeight* weight = nullptr);

// Whether any facet of the section can be occluded from slope t: false iff
// the projected points x = b - w t are monotone non-decreasing (then
// visibleIntervals is exactly the identity and occlusion work can be
// skipped, paper 4.3 / effect selection). One pass, no allocation.
bool canOcclude(const UnifiedSection& s, double t);

}  // namespace furrow
