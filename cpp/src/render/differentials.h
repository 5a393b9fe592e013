// Footprints from ray differentials, as pbrt-v4's
// SurfaceInteraction::ComputeDifferentials: intersect the offset rays with
// the hit's tangent plane, then express the offsets in UV by least squares.
#pragma once
#include "render/interaction.h"
#include "scene/camera.h"

namespace furrow {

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
  if (!si.hasUV) return;
  // Solve [dpdu dpdv] (du, dv)^T = dp in the least-squares sense.
  const double a00 = dot(si.dpdu, si.dpdu), a01 = dot(si.dpdu, si.dpdv),
               a11 = dot(si.dpdv, si.dpdv);
  const double det = a00 * a11 - a01 * a01;
  if (!(std::abs(det) > 1e-300)) return;
  const double inv = 1.0 / det;
  auto solve = [&](const Vec3d& dp) {
    const double b0 = dot(si.dpdu, dp), b1 = dot(si.dpdv, dp);
    return Vec2d{(a11 * b0 - a01 * b1) * inv, (a00 * b1 - a01 * b0) * inv};
  };
  si.duvdx = solve(si.dpdx);
  si.duvdy = solve(si.dpdy);
}

}  // namespace furrow
