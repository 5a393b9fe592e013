// UsdLuxRectLight: a width x height rectangle in the light's XY plane,
// emitting along -Z (one-sided), sampled uniformly by area.
#pragma once
#include "scene/lights/light_sample.h"

namespace furrow {

struct RectLight : LightBase {
  double width = 1, height = 1;

  bool sampleLi(const LightQuery& r, double u1, double u2, LiSample& s) const {
    const Vec3d ex = toWorld.vector({width, 0, 0}), ey = toWorld.vector({0, height, 0});
    const Vec3d q = toWorld.point({(u1 - 0.5) * width, (u2 - 0.5) * height, 0});
    const Vec3d n = cross(ex, ey);
    const double area = length(n);
    // Emission along -Z: the normal of the emitting side is -(ex x ey).
    return areaSample(*this, r, q, -(n / area), area, false, s);
  }

  LiHit hitLi(const LightQuery& r, const Vec3d& wi) const {
    const Vec3d ex = toWorld.vector({width, 0, 0}), ey = toWorld.vector({0, height, 0});
    const Vec3d c = toWorld.point({0, 0, 0}), n = cross(ex, ey);
    const double area = length(n);
    const double t = planeHit(r.p, wi, c, n);
    if (!(t > 0)) return {};
    const Vec3d d = r.p + wi * t - c;
    if (std::abs(dot(d, ex) / dot(ex, ex)) > 0.5 || std::abs(dot(d, ey) / dot(ey, ey)) > 0.5)
      return {};
    return areaHit(*this, r, wi, t, -(n / area), area);
  }
};

}  // namespace furrow
