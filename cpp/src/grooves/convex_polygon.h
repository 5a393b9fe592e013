// Small convex polygons in a plane (paper 5.2-5.5): the footprint, facets
// projected along the view or a light, their intersections and the convex
// fragments left after subtracting occluders. Fixed capacity, no heap: a
// value type the per-footprint kernel copies freely.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/vec.h"

namespace furrow {

// Counter-clockwise, at most kMaxVertices vertices. Clipping a convex
// polygon by a half-plane adds at most one vertex; the kernel's polygons are
// a footprint quad clipped by a handful of facet bounds, far below the cap.
// Should a clip ever exceed it, the extra vertices are dropped (a sliver is
// lost), never written out of bounds.
struct ConvexPolygon {
  static constexpr int kMaxVertices = 24;
  // Only v[0, n) is ever read: the storage is left uninitialised and copies
  // take the n vertices (the kernel makes and copies many of these small
  // polygons per footprint; zeroing and copying all 24 cost more than the
  // clipping itself).
  union {
    Vec2d v[kMaxVertices];
  };
  int n = 0;

  ConvexPolygon() {}
  ConvexPolygon(const ConvexPolygon& o) : n(o.n) { std::copy(o.v, o.v + o.n, v); }
  ConvexPolygon& operator=(const ConvexPolygon& o) {
    n = o.n;
    std::copy(o.v, o.v + o.n, v);
    return *this;
  }

  bool empty() const { return n < 3; }
  void push(const Vec2d& p) {
    if (n < kMaxVertices) v[n++] = p;
  }
  double area() const;  // >= 0
  Vec2d centroid() const;
  void bounds(Vec2d& lo, Vec2d& hi) const;
};

// The half-plane a.x + b.y + c <= 0 (a, b not both 0 unless constant).
struct HalfPlane {
  double a = 0, b = 0, c = 0;
  double eval(const Vec2d& p) const { return a * p.x + b * p.y + c; }
};

// Sutherland-Hodgman against one half-plane: the part of `in` with
// h.eval <= 0. Exact for convex input up to rounding of the crossing points.
ConvexPolygon clip(const ConvexPolygon& in, const HalfPlane& h);

// p with vertices closer than ~1e-12 of its extent merged (their edge
// would give a half-plane of rounding noise).
ConvexPolygon withoutNearDuplicates(const ConvexPolygon& p);

// in ∩ other (both convex, counter-clockwise); intersectClean when `other`
// is already as withoutNearDuplicates leaves it (a polygon clipped against
// many others is cleaned once, not once per clip).
ConvexPolygon intersect(const ConvexPolygon& in, const ConvexPolygon& other);
ConvexPolygon intersectClean(const ConvexPolygon& in, const ConvexPolygon& other);

// The inside of edge i of a counter-clockwise convex polygon as a half-plane
// (h.eval <= 0 inside).
HalfPlane edgeHalfPlane(const ConvexPolygon& p, int i);

// A set of disjoint convex fragments (caller-owned storage, reused between
// footprints) from which convex polygons are subtracted: each fragment that
// meets the subtrahend Q is split along Q's edges into the parts outside Q
// (kept) and the part inside (dropped). Exact; fragments grow only where an
// occluder cuts through.
struct FragmentSet {
  std::vector<ConvexPolygon> items;
  std::vector<ConvexPolygon> next;  // working buffer
  // Returns the number of fragments Q cut (for the kernel's counters).
  int subtract(const ConvexPolygon& q);  // q: convex, counter-clockwise
  double area() const;
  // The area-weighted mean of the fragments' centroids ({0, 0} when empty).
  Vec2d centroid() const;
  // Bound on the fragments one footprint may hold; beyond it a subtraction
  // is skipped (counted by the caller), so pathological inputs cannot grow
  // memory or time without limit.
  static constexpr size_t kMaxFragments = 4096;
};

}  // namespace furrow
