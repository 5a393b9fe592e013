// Importance sampling of UsdPreviewSurface (render/direct_lighting.cpp's
// BSDF strategy for multiple importance sampling): the diffuse lobe by the
// cosine, the specular lobe by GGX's D(h) cos(h) (alpha = roughness^2, as
// evalPreviewSurface), chosen in proportion to a rough estimate of their
// albedos. Section 6.3 samples glossy inter-reflection with it too (the
// integrator's plain glossy hits, grooves/glossy_lobe.cpp inside grooves).
#pragma once
#include <algorithm>
#include <cmath>

#include "scene/lights/light_sample.h"
#include "scene/preview_surface.h"

namespace furrow {

class PreviewSurfaceSampler {
 public:
  PreviewSurfaceSampler(const PreviewSurface& m, const Vec3d& n, const Vec3d& wo)
      : n_(n), wo_(wo), roughness_(std::max(0.001, double(m.roughness))) {
    frameAround(n, t_, b_);
    const Vec3d diffuse(m.diffuseColor), spec(m.specularColor);
    const auto lum = [](const Vec3d& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; };
    const double d = m.useSpecularWorkflow ? lum(diffuse) : lum(diffuse) * (1 - m.metallic);
    const double s = m.useSpecularWorkflow ? std::max(lum(spec), 0.04)
                                           : 0.04 + (lum(diffuse) - 0.04) * m.metallic;
    pDiffuse_ = std::clamp(d / std::max(1e-9, d + s), 0.05, 0.95);
  }

  // A direction towards the light side, or false.
  bool sample(double uLobe, double u1, double u2, Vec3d& wi) const {
    const double phi = 2 * kPi * u2;
    if (uLobe < pDiffuse_) {
      const double r = std::sqrt(u1), z = std::sqrt(std::max(0.0, 1 - u1));
      wi = normalize(t_ * (r * std::cos(phi)) + b_ * (r * std::sin(phi)) + n_ * z);
    } else {
      const double a = roughness_ * roughness_;
      const double tan2 = a * a * u1 / std::max(1e-12, 1 - u1);
      const double c = 1 / std::sqrt(1 + tan2), s = std::sqrt(std::max(0.0, 1 - c * c));
      const Vec3d h = t_ * (s * std::cos(phi)) + b_ * (s * std::sin(phi)) + n_ * c;
      wi = h * (2 * dot(wo_, h)) - wo_;
    }
    return dot(wi, n_) > 0;
  }

  // The density of sample() choosing wi (solid angle).
  double pdf(const Vec3d& wi) const {
    const double cosI = dot(wi, n_);
    if (!(cosI > 0)) return 0;
    const Vec3d h = normalize(wi + wo_);
    const double cosH = std::max(0.0, dot(n_, h)), woH = std::abs(dot(wo_, h));
    const Vec3d nxh = cross(n_, h);
    const double spec = woH > 0 ? ggxDistribution(roughness_, cosH * cosH, dot(nxh, nxh)) * cosH /
                                      (4 * woH)
                                : 0;
    return pDiffuse_ * cosI / kPi + (1 - pDiffuse_) * spec;
  }

 private:
  Vec3d n_, wo_, t_, b_;
  double roughness_, pDiffuse_;
};

// Veach's power heuristic (beta = 2) for the strategy of density a against b.
inline double powerHeuristic(double a, double b) {
  if (std::isinf(a)) return 1;
  const double a2 = a * a, b2 = b * b;
  return a2 + b2 > 0 ? a2 / (a2 + b2) : 0;
}

}  // namespace furrow
