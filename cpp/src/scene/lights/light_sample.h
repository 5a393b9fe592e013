// What every light type returns when sampled from a shading point (pbrt-v4's
// LightLiSample, reduced): the direction, an unbiased estimate of the
// irradiance it delivers from that direction (radiance over the sample's
// solid-angle pdf, before the receiver's cosine) and how far a shadow ray
// must go. Shared by the plain surface and the groove kernel, which only
// differ in how they turn samples into radiance.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace furrow {

struct LightSample {
  Vec3d wi;         // unit, towards the light, world space
  Rgb irradiance;   // at normal incidence, before the cosine
  float diffuse = 1, specular = 1;  // LightAPI inputs:diffuse / inputs:specular
  // To the sampled point of the light; infinite for lights at infinity
  // (distant, dome) and for BSDF-sampled directions, whose estimate does
  // not scale with the receiver's distance. The groove kernel moves a
  // finite light's sample to each facet's depth (grooved_shading.cpp).
  double distance = INFINITY;
  // Its shadow ray from the shading point meets the scene. Only grooved
  // surfaces are given such samples (sampleLights' keepOccluded): a facet
  // seen below the surface sends its own shadow ray (grooved_shading.cpp).
  bool occluded = false;
};

struct LiSample {
  Vec3d wi;
  Rgb irradiance;
  double distance = INFINITY;  // to the emitting point (shadow ray length)
  // Solid-angle density of wi; infinite for delta lights (a point, a sharp
  // distant light), which BSDF sampling cannot find.
  double pdf = INFINITY;
};

// What a direction chosen by BSDF sampling finds on a light: the radiance
// arriving along it, how far the light is, and the density with which the
// light's own sampling would have chosen it (for multiple importance
// sampling).
struct LiHit {
  Rgb radiance;
  double distance = INFINITY;
  double pdf = 0;  // 0: the direction misses the light
};

// The receiver as the lights see it.
struct LightQuery {
  Vec3d p;   // world position
  Vec3d n;   // shading normal, facing the viewer (cosine-weighted dome samples)
};

// An orthonormal frame (t, b, n) around n.
inline void frameAround(const Vec3d& n, Vec3d& t, Vec3d& b) {
  const Vec3d a = std::abs(n.x) > 0.9 ? Vec3d{0, 1, 0} : Vec3d{1, 0, 0};
  t = normalize(cross(a, n));
  b = cross(n, t);
}

// UsdLuxShapingAPI's cone, as Storm's simple lights and Karma shape it: the
// emission at angle theta off the light's -Z axis is scaled by
// smoothstep(cos(angle), cos(angle * (1 - softness)), cos theta) and by
// cos(theta)^focus. angle >= 180 degrees means no cone.
struct Shaping {
  Vec3d axis{0, 0, -1};  // world emission axis
  double cosOuter = -1, cosInner = -1, focus = 0;
  bool active() const { return cosOuter > -1 || focus > 0; }
  double weight(const Vec3d& fromLight) const {
    const double c = dot(axis, fromLight);
    double w = 1;
    if (cosOuter > -1) {
      if (c <= cosOuter) return 0;
      if (c < cosInner) {
        const double t = (c - cosOuter) / (cosInner - cosOuter);
        w = t * t * (3 - 2 * t);
      }
    }
    if (focus > 0) w *= std::pow(std::max(0.0, c), focus);
    return w;
  }
};

// Common to the area lights: world placement, radiance and LightAPI's lobes.
struct LightBase {
  Xform toWorld;
  Rgb radiance;  // intensity * 2^exposure * color (* 1 / area with normalize)
  float diffuse = 1, specular = 1;
  Shaping shaping;
};

// An emitting point q with unit normal nl (emitting side), area pdf 1/area,
// seen from the receiver: the solid-angle estimate L cos(nl) area / d^2.
inline bool areaSample(const LightBase& l, const LightQuery& r, const Vec3d& q, const Vec3d& nl,
                       double area, bool twoSided, LiSample& s) {
  const Vec3d d = q - r.p;
  const double d2 = dot(d, d);
  if (!(d2 > 0)) return false;
  const double dist = std::sqrt(d2);
  s.wi = d / dist;
  double cosL = -dot(s.wi, nl);
  if (twoSided) cosL = std::abs(cosL);
  if (!(cosL > 0)) return false;
  double w = cosL * area / d2;
  if (l.shaping.active()) w *= l.shaping.weight(-s.wi);
  if (!(w > 0)) return false;
  s.irradiance = l.radiance * float(w);
  s.distance = dist;
  s.pdf = d2 / (cosL * area);
  return true;
}

// The other way round: a direction wi from the receiver meeting the light's
// surface at distance t with unit normal nl (emitting side).
inline LiHit areaHit(const LightBase& l, const LightQuery& r, const Vec3d& wi, double t,
                     const Vec3d& nl, double area) {
  LiHit h;
  const double cosL = -dot(wi, nl);
  if (!(t > 0) || !(cosL > 0)) return h;
  double w = 1;
  if (l.shaping.active()) w = l.shaping.weight(-wi);
  if (!(w > 0)) return h;
  h.radiance = l.radiance * float(w);
  h.distance = t;
  h.pdf = t * t / (cosL * area);
  return h;
}

// Where the ray (p, wi) meets the plane through c with normal n (t, or -1).
inline double planeHit(const Vec3d& p, const Vec3d& wi, const Vec3d& c, const Vec3d& n) {
  const double den = dot(wi, n);
  if (!(std::abs(den) > 1e-12)) return -1;
  return dot(c - p, n) / den;
}

}  // namespace furrow
