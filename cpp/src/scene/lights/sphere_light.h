// UsdLuxSphereLight with radius > 0: a sphere of uniform radiance, sampled
// uniformly in the cone it subtends (pbrt-v4's Sphere::Sample by solid
// angle), so every sample carries L * 2 pi (1 - cos theta_max).
#pragma once
#include "scene/lights/light_sample.h"

namespace furrow {

struct SphereLight : LightBase {
  Vec3d centre;
  double radius = 0;  // world

  bool sampleLi(const LightQuery& r, double u1, double u2, LiSample& s) const {
    const Vec3d d = centre - r.p;
    const double dc2 = dot(d, d), r2 = radius * radius;
    if (!(dc2 > r2)) return false;  // inside the light
    const double dc = std::sqrt(dc2);
    const Vec3d axis = d / dc;
    const double sin2Max = r2 / dc2, cosMax = std::sqrt(std::max(0.0, 1 - sin2Max));
    const double c = 1 - u1 * (1 - cosMax), sn = std::sqrt(std::max(0.0, 1 - c * c));
    const double phi = 2 * kPi * u2;
    Vec3d t, b;
    frameAround(axis, t, b);
    s.wi = normalize(t * (sn * std::cos(phi)) + b * (sn * std::sin(phi)) + axis * c);
    // Distance to the near side of the sphere along wi.
    const double proj = dc * c, disc = r2 - (dc2 - proj * proj);
    s.distance = proj - std::sqrt(std::max(0.0, disc));
    double w = 2 * kPi * (1 - cosMax);
    if (shaping.active()) w *= shaping.weight(-s.wi);
    if (!(w > 0)) return false;
    s.irradiance = radiance * float(w);
    s.pdf = 1 / (2 * kPi * (1 - cosMax));
    return true;
  }

  LiHit hitLi(const LightQuery& r, const Vec3d& wi) const {
    LiHit h;
    const Vec3d d = centre - r.p;
    const double dc2 = dot(d, d), r2 = radius * radius, proj = dot(d, wi);
    const double disc = r2 - (dc2 - proj * proj);
    if (!(dc2 > r2) || !(proj > 0) || !(disc >= 0)) return h;
    double w = 1;
    if (shaping.active()) w = shaping.weight(-wi);
    if (!(w > 0)) return h;
    const double cosMax = std::sqrt(std::max(0.0, 1 - r2 / dc2));
    h.radiance = radiance * float(w);
    h.distance = proj - std::sqrt(disc);
    h.pdf = 1 / (2 * kPi * (1 - cosMax));
    return h;
  }
};

}  // namespace furrow
