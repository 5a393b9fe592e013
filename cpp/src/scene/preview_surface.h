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

inline float schlickFresnel(float EdotH) { return std::pow(std::max(0.0f, 1.0f - EdotH), 5.0f); }

inline float ggxDistribution(float roughness, float NdotH) {
  const float alpha = roughness * roughness;
  const float a2 = alpha * alpha;
  float d = NdotH * NdotH * (a2 - 1.0f) + 1.0f;
  return a2 / (float(kPi) * d * d);
}

inline float schlickSmithG(float roughness, float NdotL, float NdotE) {
  const float k = roughness * roughness * 0.5f;
  return (NdotE / (NdotE * (1.0f - k) + k)) * (NdotL / (NdotL * (1.0f - k) + k));
}

// N, E (towards the eye), L (towards the light): unit vectors in any common
// frame. Returns zero for light or eye below the facet.
inline BrdfTerms evalPreviewSurface(const PreviewSurface& m, const Vec3f& N, const Vec3f& E,
                                    const Vec3f& L) {
  const float NdotL = dot(N, L), NdotE = dot(N, E);
  if (NdotL <= 0.0f || NdotE <= 0.0f) return {};
  const Vec3f H = normalize(E + L);
  const float NdotH = std::max(0.0f, dot(N, H));
  const float EdotH = std::max(0.0f, dot(E, H));
  const float roughness = std::max(0.001f, m.roughness);
  const float fresnel = schlickFresnel(EdotH);

  Rgb d = m.diffuseColor * float(1.0 / kPi);
  Rgb F0 = m.specularColor, F90{1, 1, 1};
  if (!m.useSpecularWorkflow) {
    const float R = (1.0f - m.ior) / (1.0f + m.ior);
    const Rgb specColor = lerp(m.metallic, Rgb{1, 1, 1}, m.diffuseColor);
    F0 = lerp(m.metallic, specColor * (R * R), specColor);
    F90 = specColor;
    d *= 1.0f - m.metallic;
  }
  const Rgb F = lerp(fresnel, F0, F90);
  const float DG = ggxDistribution(roughness, NdotH) * schlickSmithG(roughness, NdotL, NdotE);
  const Rgb s = F * (DG / (4.0f * NdotE * NdotL));
  d = d * (Rgb{1, 1, 1} - F);
  return {d * NdotL, s * NdotL};
}

}  // namespace furrow
