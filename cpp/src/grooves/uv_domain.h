// The grooved surface's UV domain D: where the base mesh has UVs, bounded
// by its border edges (edges of one face). The geometry method's facets
// exist only over D (its triangles stop at the border); the grooves method
// keeps to the same rule on footprints that reach the border by clipping
// every face of the polygon path (section 5) to D (docs/grooves.md, "The
// surface's UV border"). D is kept only when it is convex (planes and
// rectangles, every stage here): as half-planes, so that a face clipped to
// it stays one convex polygon. A concave border (or several loops, or
// holes) leaves D unbounded, the surface as before.
#pragma once
#include <vector>

#include "core/vec.h"
#include "grooves/convex_polygon.h"

namespace furrow {

struct UvDomain {
  std::vector<HalfPlane> planes;  // inside: every eval <= 0; empty: unbounded
  bool bounded() const { return !planes.empty(); }
  // Does the box [lo, hi] (UV) lie wholly in D? (True when unbounded.)
  bool holds(const Vec2d& lo, const Vec2d& hi) const;
  // The planes moved to coordinates relative to `origin` (a footprint's
  // centre), in `out` (reused storage).
  void relativeTo(const Vec2d& origin, std::vector<HalfPlane>& out) const;
};

// D from the border edges (a[i], b[i]) in UV, each with the surface on its
// left (counter-clockwise around D). One half-plane per distinct line;
// unbounded when the edges are fewer than 3, degenerate, not one convex
// loop (some edge end lies outside another edge's line by more than
// `tolerance`), or more than kMaxDomainPlanes lines.
constexpr int kMaxDomainPlanes = 64;
UvDomain convexDomain(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b, double tolerance);

// The part of the planar polygon in[0, n) (3-D texture space) whose (u, v)
// satisfies h.eval <= 0: a vertical half-space, z following the edges, so
// walls are cut too (Sutherland-Hodgman). Writes out[0, m) and returns m,
// at most ConvexPolygon::kMaxVertices (extra vertices are dropped).
int cutVertical(const Vec3d* in, int n, Vec3d* out, const HalfPlane& h);

}  // namespace furrow
