// UsdLuxCylinderLight: a cylinder of `radius` and `length` along the light's
// X axis emitting outwards from its side (no caps), sampled uniformly by area.
#pragma once
#include "scene/lights/light_sample.h"

namespace furrow {

struct CylinderLight : LightBase {
  double radius = 0.5, length = 1;

  bool sampleLi(const LightQuery& r, double u1, double u2, LiSample& s) const {
    const double phi = 2 * kPi * u2, c = std::cos(phi), sn = std::sin(phi);
    const Vec3d q = toWorld.point({(u1 - 0.5) * length, radius * c, radius * sn});
    const Vec3d dx = toWorld.vector({length, 0, 0}), dphi = toWorld.vector({0, -sn, c});
    const Vec3d n = cross(dx, dphi);
    const double area = furrow::length(n) * 2 * kPi * radius;
    return areaSample(*this, r, q, -normalize(n), area, false, s);
  }
};

}  // namespace furrow
