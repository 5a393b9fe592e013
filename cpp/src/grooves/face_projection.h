// Paper 5.4: the faces of a section-5 footprint projected along the view or
// a light onto the UV plane, where the footprint lies, and the depth order
// of two faces there. Shared by the two ways of measuring the footprint:
// polygons (polygon_occlusion.cpp, the default) and the two segments of
// 5.6's alternative (segment_occlusion.cpp).
#pragma once
#include <algorithm>
#include <cmath>

#include "grooves/intersections.h"

namespace furrow {

// Parallel projection along d (towards the viewer or a light, d.z > 0) onto
// the plane z = 0: X -> X_uv - X_z * k, k = d_uv / d_z.
struct Projector {
  Vec2d k;
  explicit Projector(const Vec3d& d) {
    const double z = std::max(d.z, 1e-12);  // grazing: finite, see numerics.md
    k = {d.x / z, d.y / z};
  }
  Vec2d operator()(const Vec3d& X) const { return {X.x - X.z * k.x, X.y - X.z * k.y}; }
  // Height at which the ray through ground point p meets the face's plane.
  double height(const Face& f, const Vec2d& p) const {
    const double den = f.normal.x * k.x + f.normal.y * k.y + f.normal.z;
    return (f.c - f.normal.x * p.x - f.normal.y * p.y) / den;
  }
};

// The face's projection, counter-clockwise; empty when seen edge-on.
inline ConvexPolygon project(const Face& f, const Projector& P) {
  ConvexPolygon out;
  for (int i = 0; i < f.n; ++i) out.push(P(f.v[i]));
  double a = 0;
  for (int i = 1; i + 1 < out.n; ++i) a += cross(out.v[i] - out.v[0], out.v[i + 1] - out.v[0]);
  if (a < 0) std::reverse(out.v, out.v + out.n);
  if (!(std::abs(a) > 0)) out.n = 0;  // seen edge-on
  return out;
}

using Box = IntersectionScratch::Box;

inline Box boxOf(const ConvexPolygon& p) {
  Box b;
  p.bounds(b.lo, b.hi);
  return b;
}

inline bool boxesMeet(const Box& a, const Box& b) {
  return !(a.hi.x <= b.lo.x || a.lo.x >= b.hi.x || a.hi.y <= b.lo.y || a.lo.y >= b.hi.y);
}

// Where face g lies against the plane of face f, which faces the viewer (or
// the light): +1 wholly on the viewer's side (g hides f wherever their
// projections overlap), -1 wholly beyond it or in it (g cannot hide f), 0
// across it (the order depends on where: decided over the overlap).
inline int sideOf(const Face& g, const Face& f, double tol) {
  bool front = false, back = false;
  for (int i = 0; i < g.n; ++i) {
    const double e = dot(f.normal, g.v[i]) - f.c;
    front = front || e > tol;
    back = back || e < -tol;
  }
  return front == back ? (front ? 0 : -1) : (front ? 1 : -1);
}

// The height a face is seen at, for lights at a finite distance
// (FacetContribution::height): its mean vertex height, 0 on the ground or
// when the footprint does not ask (GrooveQuery::facetHeights).
inline double seenHeight(const Face& f, bool wanted) {
  if (f.ground || !wanted || f.n == 0) return 0.0;
  double h = 0;
  for (int i = 0; i < f.n; ++i) h += f.v[i].z;
  return h / f.n;
}

}  // namespace furrow
