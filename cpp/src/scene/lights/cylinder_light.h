// UsdLuxCylinderLight: a cylinder of `radius` and `length` along the light's
// X axis emitting outwards from its side (no caps), sampled uniformly by
// area over the half of the side facing the receiver (the other half
// cannot reach it), which halves the wasted samples.
#pragma once
#include "scene/lights/light_sample.h"

namespace furrow {

struct CylinderLight : LightBase {
  double radius = 0.5, length = 1;

  bool sampleLi(const LightQuery& r, double u1, double u2, LiSample& s) const {
    const Vec3d d = r.p - toWorld.point({0, 0, 0});
    const double facing = std::atan2(dot(d, toWorld.vector({0, 0, 1})),
                                     dot(d, toWorld.vector({0, 1, 0})));
    const double phi = facing + (u2 - 0.5) * kPi, c = std::cos(phi), sn = std::sin(phi);
    const Vec3d q = toWorld.point({(u1 - 0.5) * length, radius * c, radius * sn});
    const Vec3d dx = toWorld.vector({length, 0, 0}), dphi = toWorld.vector({0, -sn, c});
    const Vec3d n = cross(dx, dphi);  // inwards
    const double halfArea = furrow::length(n) * kPi * radius;
    if (!areaSample(*this, r, q, -normalize(n), halfArea, false, s)) return false;
    s.pdf = INFINITY;  // hitLi does not intersect cylinders: light sampling alone
    return true;
  }

  LiHit hitLi(const LightQuery&, const Vec3d&) const { return {}; }
};

}  // namespace furrow
