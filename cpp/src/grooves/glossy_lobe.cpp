#include "grooves/glossy_lobe.h"

#include <cmath>

#include "scene/bsdf_sampling.h"

namespace furrow {
namespace {

double inner(const TextureMetric& m, const Vec3d& a, const Vec3d& b) {
  return dot(a, TextureMetric::apply(m.g, b));
}

// v made G-orthogonal to the G-unit vectors before[0..count) and G-unit;
// false when nothing of it is left.
bool orthonormalize(const TextureMetric& m, const Vec3d* before, int count, Vec3d& v) {
  for (int i = 0; i < count; ++i) v = v - before[i] * inner(m, v, before[i]);
  const double l2 = inner(m, v, v);
  if (!(l2 > 1e-18)) return false;
  v = v / std::sqrt(l2);
  return true;
}

// The coordinate axis with the largest part G-orthogonal to the G-unit
// vectors f[0..count), made G-orthogonal to them and G-unit.
Vec3d across(const TextureMetric& m, const Vec3d* f, int count) {
  const Vec3d axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3d best;
  double bestLength = -1;
  for (const Vec3d& a : axes) {
    Vec3d v = a;
    for (int i = 0; i < count; ++i) v = v - f[i] * inner(m, v, f[i]);
    const double l2 = inner(m, v, v);
    if (l2 > bestLength) {
      bestLength = l2;
      best = v;
    }
  }
  return best / std::sqrt(bestLength);
}

}  // namespace

bool sampleLobe(const PreviewSurface& m, const Vec3d& n, const Vec3d& wo, Rng& rng, Vec3d& wi,
                Vec3d& weight) {
  const double uLobe = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
  // A viewer in the surface's plane (or below it) sees no lobe: Storm's
  // specular term divides by the cosine there (found by the fuzz target:
  // an infinite weight at E.w = 0).
  if (!(dot(wo, n) > 0)) return false;
  const PreviewSurfaceSampler sampler(m, n, wo);
  if (!sampler.sample(uLobe, u1, u2, wi)) return false;
  const double pdf = sampler.pdf(wi);
  if (!(pdf > 0) || !std::isfinite(pdf)) return false;
  const BrdfTerms f = evalPreviewSurface(m, n, wo, wi);
  weight = (Vec3d(f.diffuse) + Vec3d(f.specular)) * (1.0 / pdf);
  if (!(std::isfinite(weight.x) && std::isfinite(weight.y) && std::isfinite(weight.z)))
    return false;
  return weight.x > 0 || weight.y > 0 || weight.z > 0;
}

bool sampleLobe(const PreviewSurface& m, const TextureMetric& metric, const Vec3d& N,
                const Vec3d& D, Rng& rng, Vec3d& dir, Vec3d& weight) {
  // f[0]: the unit normal vector G^-1 N / |N|; f[1]: the viewer's direction
  // across it (an axis at normal incidence); f[2] completes the frame.
  Vec3d f[3], wo = -D;
  f[0] = TextureMetric::apply(metric.gInv, N);
  if (!orthonormalize(metric, f, 0, f[0]) || !orthonormalize(metric, f, 0, wo)) {
    for (int k = 0; k < 3; ++k) rng.uniform();  // as sampleLobe draws
    return false;
  }
  f[1] = wo;
  if (!orthonormalize(metric, f, 1, f[1])) f[1] = across(metric, f, 1);
  f[2] = across(metric, f, 2);
  const Vec3d woLocal{inner(metric, wo, f[1]), inner(metric, wo, f[2]), inner(metric, wo, f[0])};
  Vec3d wi;
  if (!sampleLobe(m, Vec3d{0, 0, 1}, woLocal, rng, wi, weight)) return false;
  dir = f[1] * wi.x + f[2] * wi.y + f[0] * wi.z;
  return true;
}

}  // namespace furrow
