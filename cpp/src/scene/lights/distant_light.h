// UsdLuxDistantLight: a directional light, soft when angle > 0 (a disc of
// angular diameter `angle`), emitting along its -Z axis.
#pragma once
#include "scene/lights/light_sample.h"

namespace furrow {

struct DistantLight {
  Vec3d toLight;   // unit vector from the surface towards the light (disc centre)
  Rgb irradiance;  // on a surface facing the light
  float diffuse = 1, specular = 1;
  double cosHalfAngle = 1;  // 1: sharp

  // Directions uniform in the disc's cone (solid angle), each carrying the
  // light's irradiance (docs/conventions.md), so the shadow is soft and the
  // irradiance on a facing surface is unchanged.
  bool sampleLi(const LightQuery&, double u1, double u2, LiSample& s) const {
    s.wi = toLight;
    if (cosHalfAngle < 1) {
      const double c = 1 - u1 * (1 - cosHalfAngle), sn = std::sqrt(std::max(0.0, 1 - c * c));
      const double phi = 2 * kPi * u2;
      Vec3d t, b;
      frameAround(toLight, t, b);
      s.wi = normalize(t * (sn * std::cos(phi)) + b * (sn * std::sin(phi)) + toLight * c);
    }
    s.irradiance = irradiance;
    s.distance = INFINITY;
    s.pdf = cosHalfAngle < 1 ? 1 / (2 * kPi * (1 - cosHalfAngle)) : INFINITY;
    return true;
  }

  // The disc of directions, found by a BSDF sample: the radiance that makes
  // its irradiance (irradiance / solid angle).
  LiHit hitLi(const LightQuery&, const Vec3d& wi) const {
    LiHit h;
    if (!(cosHalfAngle < 1) || dot(wi, toLight) < cosHalfAngle) return h;
    h.pdf = 1 / (2 * kPi * (1 - cosHalfAngle));
    h.radiance = irradiance * float(h.pdf);
    return h;
  }
};

}  // namespace furrow
