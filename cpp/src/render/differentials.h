// Footprints from ray differentials, as pbrt-v4's
// SurfaceInteraction::ComputeDifferentials: intersect the offset rays with
// the hit's tangent plane, then express the offsets in UV by least squares.
#pragma once
#include <cmath>

#include "render/interaction.h"
#include "scene/camera.h"

namespace furrow {

// The texture-coordinate offset of a point dp away in si's tangent plane:
// [dpdu dpdv] (du, dv)^T = dp in the least-squares sense; false without a
// usable UV frame.
inline bool uvOffset(const SurfaceInteraction& si, const Vec3d& dp, Vec2d& duv) {
  const double a00 = dot(si.dpdu, si.dpdu), a01 = dot(si.dpdu, si.dpdv),
               a11 = dot(si.dpdv, si.dpdv);
  const double det = a00 * a11 - a01 * a01;
  if (!si.hasUV || !(std::abs(det) > 1e-300)) return false;
  const double inv = 1.0 / det;
  const double b0 = dot(si.dpdu, dp), b1 = dot(si.dpdv, dp);
  duv = Vec2d{(a11 * b0 - a01 * b1) * inv, (a00 * b1 - a01 * b0) * inv};
  return true;
}

// rx, ry: rays offset by one footprint half-axis in screen x and y.
inline void computeDifferentials(SurfaceInteraction& si, const Ray& rx, const Ray& ry) {
  const double d = dot(si.ng, si.p);
  auto onPlane = [&](const Ray& r) {
    const double den = dot(si.ng, r.dir);
    // A differential ray parallel to the plane has no finite footprint:
    // fall back to the hit point (zero-size footprint) rather than infinity.
    if (std::abs(den) < 1e-12) return si.p;
    const double t = (d - dot(si.ng, r.org)) / den;
    return r.org + r.dir * t;
  };
  si.dpdx = onPlane(rx) - si.p;
  si.dpdy = onPlane(ry) - si.p;
  Vec2d dx, dy;
  if (!uvOffset(si, si.dpdx, dx) || !uvOffset(si, si.dpdy, dy)) return;
  si.duvdx = dx;
  si.duvdy = dy;
}

}  // namespace furrow
