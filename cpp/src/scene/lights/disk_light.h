// UsdLuxDiskLight: a disc of `radius` in the light's XY plane emitting along
// -Z (one-sided), sampled uniformly by area (concentric mapping).
#pragma once
#include "scene/lights/light_sample.h"

namespace furrow {

struct DiskLight : LightBase {
  double radius = 0.5;

  bool sampleLi(const LightQuery& r, double u1, double u2, LiSample& s) const {
    // Shirley-Chiu concentric square-to-disc mapping.
    const double a = 2 * u1 - 1, b = 2 * u2 - 1;
    double rr = 0, phi = 0;
    if (a != 0 || b != 0) {
      if (std::abs(a) > std::abs(b)) { rr = a; phi = kPi / 4 * (b / a); }
      else { rr = b; phi = kPi / 2 - kPi / 4 * (a / b); }
    }
    const Vec3d q = toWorld.point({radius * rr * std::cos(phi), radius * rr * std::sin(phi), 0});
    const Vec3d n = cross(toWorld.vector({1, 0, 0}), toWorld.vector({0, 1, 0}));
    const double area = kPi * radius * radius * length(n);
    return areaSample(*this, r, q, -normalize(n), area, false, s);
  }

  LiHit hitLi(const LightQuery& r, const Vec3d& wi) const {
    const Vec3d ex = toWorld.vector({1, 0, 0}), ey = toWorld.vector({0, 1, 0});
    const Vec3d c = toWorld.point({0, 0, 0}), n = cross(ex, ey);
    const double t = planeHit(r.p, wi, c, n);
    if (!(t > 0)) return {};
    const Vec3d d = r.p + wi * t - c;
    const double x = dot(d, ex) / dot(ex, ex), y = dot(d, ey) / dot(ey, ey);
    if (x * x + y * y > radius * radius) return {};
    return areaHit(*this, r, wi, t, -normalize(n), kPi * radius * radius * length(n));
  }
};

}  // namespace furrow
