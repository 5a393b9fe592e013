// UsdLux lights after the Python light adapter has resolved intensity,
// exposure, color and normalize into physical quantities (docs/conventions.md).
#pragma once
#include "core/vec.h"

namespace furrow {

struct DistantLight {
  Vec3d toLight;   // unit vector from the surface towards the light
  Rgb irradiance;  // on a surface facing the light
  float diffuse = 1, specular = 1;  // LightAPI inputs:diffuse / inputs:specular
};

struct PointLight {
  Vec3d position;
  Rgb intensity;   // radiant intensity: irradiance = intensity * cos / d^2
  float diffuse = 1, specular = 1;
};

// One light as seen from one shading point, shared by the plain surface and
// the groove kernel (which re-evaluates the BRDF per facet).
struct LightSample {
  Vec3d wi;         // unit, towards the light, world space
  Rgb irradiance;   // at normal incidence, before the cosine
  float diffuse = 1, specular = 1;
};

}  // namespace furrow
