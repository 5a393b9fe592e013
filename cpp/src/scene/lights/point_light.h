// UsdLuxSphereLight with treatAsPoint (or radius 0): a point of radiant
// intensity I, irradiance I cos / d^2.
#pragma once
#include "scene/lights/light_sample.h"

namespace furrow {

struct PointLight {
  Vec3d position;
  Rgb intensity;
  float diffuse = 1, specular = 1;
  Shaping shaping;

  bool sampleLi(const LightQuery& r, double, double, LiSample& s) const {
    const Vec3d d = position - r.p;
    const double d2 = dot(d, d);
    if (!(d2 > 0)) return false;
    s.distance = std::sqrt(d2);
    s.wi = d / s.distance;
    double w = 1.0 / d2;
    if (shaping.active()) w *= shaping.weight(-s.wi);
    if (!(w > 0)) return false;
    s.irradiance = intensity * float(w);
    return true;
  }

  LiHit hitLi(const LightQuery&, const Vec3d&) const { return {}; }  // a point: never found
};

}  // namespace furrow
