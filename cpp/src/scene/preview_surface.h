// UsdPreviewSurface direct lighting, evaluated the way Storm's reference
// previewSurface.glslfx (OpenUSD) evaluates it, so renders agree with usdview:
// Lambert diffuse diffuseColor/pi, scaled by (1 - metallic) in the metallic
// workflow and by (1 - F) for energy left to the specular lobe; GGX specular
// with alpha = roughness^2, Schlick-Smith geometry with k = alpha/2, and
// Schlick Fresnel between F0 and F90 as the spec's two workflows define them.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace furrow {

struct PreviewSurface {
  Rgb diffuseColor{0.18f, 0.18f, 0.18f};
  Rgb specularColor{0, 0, 0};
  Rgb emissiveColor{0, 0, 0};
  float roughness = 0.5f;
  float metallic = 0;
  float ior = 1.5f;
  float opacity = 1;
  bool useSpecularWorkflow = false;
};

struct BrdfTerms {  // reflected radiance per unit irradiance, times cos(N, L)
  Rgb diffuse;
  Rgb specular;
};

inline double schlickFresnel(double EdotH) {
  const double m = std::max(0.0, 1.0 - EdotH), m2 = m * m;
  return m2 * m2 * m;
}

// GGX with alpha = roughness^2. The denominator NdotH^2 (a2 - 1) + 1 is
// written as sin^2 + cos^2 a2 (sin from a cross product) so that it cannot
// cancel to zero for mirror-like roughness (docs/numerics.md).
inline double ggxDistribution(double roughness, double cos2, double sin2) {
  const double alpha = roughness * roughness;
  const double a2 = alpha * alpha;
  const double d = sin2 + cos2 * a2;
  return a2 / (kPi * d * d);
}

inline double schlickSmithG(double roughness, double NdotL, double NdotE) {
  const double k = roughness * roughness * 0.5;
  return (NdotE / (NdotE * (1.0 - k) + k)) * (NdotL / (NdotL * (1.0 - k) + k));
}

// The specular colours at normal (F0) and grazing (F90) incidence, by the
// spec's two workflows: specularColor and white in the specular workflow;
// in the metallic workflow a dielectric's ((1 - ior) / (1 + ior))^2 blended
// towards diffuseColor by metallic (Storm's previewSurface.glslfx).
struct SpecularColors {
  Vec3d f0, f90;
};
inline SpecularColors specularColors(const PreviewSurface& m) {
  if (m.useSpecularWorkflow) return {Vec3d(m.specularColor), Vec3d{1, 1, 1}};
  const double R = (1.0 - m.ior) / (1.0 + m.ior);
  const Vec3d specColor = lerp(double(m.metallic), Vec3d{1, 1, 1}, Vec3d(m.diffuseColor));
  return {lerp(double(m.metallic), specColor * (R * R), specColor), specColor};
}

// roughness 0 is an ideal mirror (paper section 6.1, docs/conventions.md):
// its specular lobe is a delta that no light sample can find, so lights
// reach it only along the reflected rays the integrator traces.
inline bool isMirror(const PreviewSurface& m) { return !(m.roughness > 0.0f); }

// N, E (towards the eye), L (towards the light): unit vectors in any common
// frame. Returns zero for light or eye below the facet. Evaluated in double:
// near-mirror roughness makes D huge, and float would turn 0 * inf into NaN.
// A mirror (isMirror) keeps its diffuse term; its specular term is the
// reflected ray's. opacity < 1 (without a cut-out threshold: callers pass 1
// there) scales the diffuse term, as hdPrman scales diffuseGain; the rest
// is refracted (section 6).
inline BrdfTerms evalPreviewSurface(const PreviewSurface& m, const Vec3d& N, const Vec3d& E,
                                    const Vec3d& L) {
  const double NdotL = dot(N, L), NdotE = dot(N, E);
  if (!(NdotL > 0.0) || !(NdotE > 0.0)) return {};
  const Vec3d H = normalize(E + L);
  const double NdotH = std::max(0.0, dot(N, H));
  const double EdotH = std::max(0.0, dot(E, H));
  const Vec3d NxH = cross(N, H);
  const double roughness = std::max(0.001, double(m.roughness));
  const double fresnel = schlickFresnel(EdotH);

  Vec3d d = Vec3d(m.diffuseColor) * (1.0 / kPi);
  if (!m.useSpecularWorkflow) d *= 1.0 - m.metallic;
  d *= double(m.opacity);  // hdPrman's diffuseGain x opacity: the rest is transmitted
  const SpecularColors c = specularColors(m);
  const Vec3d F = lerp(fresnel, c.f0, c.f90);
  d = d * (Vec3d{1, 1, 1} - F);
  if (isMirror(m)) return {Rgb(d * NdotL), Rgb()};
  const double DG = ggxDistribution(roughness, NdotH * NdotH, dot(NxH, NxH)) *
                    schlickSmithG(roughness, NdotL, NdotE);
  const Vec3d s = F * (DG / (4.0 * NdotE * NdotL));
  return {Rgb(d * NdotL), Rgb(s * NdotL)};
}

}  // namespace furrow
