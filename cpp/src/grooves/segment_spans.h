// Paper 5.6, the two-segment alternative to the footprint polygon: a
// footprint axis is the segment P(t) = o + t d, t in [-1, 1], and what is
// left of it on a face after clipping, masking and shadowing is a set of
// disjoint t-intervals (spans). Each span end that an edge made (a face's
// outline, an occluder's, a shadow's) carries the Jones-Perry weight of
// that edge, sin^2 of its angle to the axis, for combining the two axes.
#pragma once
#include <cstdint>
#include <vector>

#include "grooves/convex_polygon.h"

namespace furrow {

// sin^2 of the angle between an edge and a footprint axis, measured in the
// pixel's frame (screen space, where Jones and Perry's two segments are
// perpendicular): a UV direction e is m e there (m maps the plane the edge
// was found in to the pixel's (x, y), the axis being x or y).
struct EdgeWeight {
  double m00 = 1, m01 = 0, m10 = 0, m11 = 1;
  int axis = 0;  // 0: the x axis (A1), 1: y (A2)
  double operator()(const Vec2d& e) const {
    const double x = m00 * e.x + m01 * e.y, y = m10 * e.x + m11 * e.y;
    const double n = x * x + y * y;
    if (!(n > 0)) return 0;
    return (axis == 0 ? y * y : x * x) / n;
  }
};

// A span [lo, hi] of a segment; wLo / wHi the weight of the edge that ends
// it there (0 at the segment's own ends), shadowLo / shadowHi whether that
// edge is a shadow's boundary.
struct SegmentSpan {
  double lo = 0, hi = 0;
  double wLo = 0, wHi = 0;
  bool shadowLo = false, shadowHi = false;
  bool empty() const { return !(hi > lo); }
};

// The part of o + t d, t in [lo, hi], inside the convex polygon p
// (counter-clockwise, as withoutNearDuplicates leaves it). A point within
// rounding of an edge's line (1e-12 of the edge's and the axis's length)
// counts as inside, so that a segment running along an edge two faces share
// belongs to both (the sum over faces is renormalised) rather than to
// neither. Empty when shorter than 1e-12 of the parameter range.
SegmentSpan clipSegment(const ConvexPolygon& p, const Vec2d& o, const Vec2d& d, double lo,
                        double hi, const EdgeWeight& weight);

// set minus c (set: sorted disjoint spans): the ends c makes take its
// weights, flagged as shadow boundaries when `shadow`. tmp: working storage.
void subtractSpan(std::vector<SegmentSpan>& set, const SegmentSpan& c, bool shadow,
                  std::vector<SegmentSpan>& tmp);

double spansLength(const std::vector<SegmentSpan>& set);

// Per-thread storage of segmentRatios (reused between footprints).
struct SegmentScratch {
  std::vector<int32_t> targets;        // faces whose view projection meets the axis
  std::vector<SegmentSpan> clips;      // per face: the axis inside its view projection
  std::vector<SegmentSpan> visible, lit, tmp;
  // The start of each visible span on an axis and the face it shows, to
  // find where the face seen changes along it.
  struct Start {
    double t = 0, w = 0;
    int32_t face = 0;
    bool operator<(const Start& o) const { return t < o.t; }
  };
  std::vector<Start> starts;
  // One axis's result per face seen on it, before the two are combined.
  struct Entry {
    int32_t face = 0;
    double rView = 0;
    size_t litOffset = 0;  // into lits, one value per light
    Vec2d seen;            // the visible spans' mean point, from the centre
  };
  std::vector<Entry> entries;
  std::vector<double> lits;
};

}  // namespace furrow
