// The render core's last line of defence for cameras and lights: values
// that reach it unchecked (a NaN focal length, a singular transform, a
// window of zero width) would make Embree assert on non-finite rays. The
// Python delegate refuses them first with the file, prim and attribute
// (furrow:CameraValues, furrow:LightValues); these checks make the
// bindings refuse anything that slips through, and the fuzz target
// (cpp/fuzz/fuzz_footprint.cpp) asserts that an accepted camera only ever
// generates finite rays.
#pragma once
#include <cmath>

#include "scene/camera.h"
#include "scene/lights.h"

namespace furrow {

inline bool finiteVec(const Vec3d& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// What Embree needs of a ray: finite origin, unit direction, 0 <= tnear <= tfar.
inline bool finiteRay(const Ray& r) {
  return finiteVec(r.org) && finiteVec(r.dir) && length(r.dir) > 0.5 && std::isfinite(r.tnear) &&
         std::isfinite(r.tfar) && r.tnear >= 0 && r.tnear <= r.tfar;
}

// nullptr when the camera generates finite rays with 0 <= tnear <= tfar
// everywhere on the screen, else what is wrong. The ray direction is
// affine in the screen position before normalisation, so its length is
// largest at a corner and smallest near the centre: checking the corners
// and the centre covers every pixel.
inline const char* cameraError(const Camera& c) {
  for (const auto& row : c.camToWorld.m)
    for (double v : row)
      if (!std::isfinite(v)) return "the camera transform has non-finite entries";
  const double w[] = {c.left, c.right, c.bottom, c.top, c.clipNear, c.clipFar};
  for (double v : w)
    if (!std::isfinite(v)) return "the camera window or clipping range is not finite";
  if (!(c.right - c.left > 0) || !(c.top - c.bottom > 0) || !std::isfinite(c.right - c.left) ||
      !std::isfinite(c.top - c.bottom))
    return "the camera window is empty or too large";
  if (!(c.clipNear >= 0 && c.clipNear < c.clipFar))
    return "the clipping range must satisfy 0 <= near < far";
  const double pts[5][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0.5, 0.5}};
  for (const auto& p : pts)
    if (!finiteRay(c.generate(p[0], p[1])))
      return "the camera transform is singular or out of range (non-finite rays)";
  return nullptr;
}

inline bool finiteRgbNonNegative(const Rgb& c) {
  return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && c.x >= 0 && c.y >= 0 &&
         c.z >= 0;
}

// nullptr when a light's values are finite and its emission non-negative.
inline const char* lightError(const Vec3d& where, const Rgb& emission, float diffuse,
                              float specular) {
  if (!finiteVec(where)) return "the light's position or direction is not finite";
  if (!finiteRgbNonNegative(emission)) return "the light's emission is negative or not finite";
  if (!(std::isfinite(diffuse) && std::isfinite(specular) && diffuse >= 0 && specular >= 0))
    return "the light's diffuse and specular factors must be finite and >= 0";
  return nullptr;
}

}  // namespace furrow
