// What section 6 needs to know about a facet's material and about the
// texture space's metric, as small values the kernel reads (it never sees
// the scene): whether the material is an ideal mirror, Storm's Fresnel
// colours, and the inner product that makes reflection in texture space the
// world's reflection.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.h"
#include "scene/preview_surface.h"

namespace furrow {

// One core material's specular optics (scene.materials, by index).
struct FacetOptics {
  bool mirror = false;  // roughness 0: an ideal mirror (paper 6.1)
  Vec3d f0, f90;        // Storm's specular colours (preview_surface.h)
  // Transmission (docs/conventions.md): the refraction gain (1 - opacity
  // without an opacityThreshold, 0 = opaque) and the glass index.
  double transmit = 0;
  double ior = 1.5;
  // Section 6.3: an opaque material with 0 < roughness whose lobe is
  // sampled (set only when glossy_indirect is on); `lobe` holds its
  // constant UsdPreviewSurface inputs (the kernel sees no textures).
  bool glossy = false;
  PreviewSurface lobe;
  bool specular() const { return mirror || transmit > 0; }
  // Whether beams leave this facet: reflected, refracted or sampled.
  bool scatters() const { return specular() || glossy; }
  // Storm's mix(F0, F90, (1 - cos)^5), cos = cosine of incidence.
  Vec3d reflectance(double cosTheta) const {
    const double m = std::max(0.0, 1.0 - cosTheta), m2 = m * m;
    return lerp(m2 * m2 * m, f0, f90);
  }
};

// How a specular facet splits a beam arriving at cosine `cosIn` (> 0) on
// the side `inside` (true: from within the solid, whose index is o.ior):
// the reflected and refracted weights and the refraction's cosine. The
// Fresnel term takes the cosine on the air side (Schlick's rule for light
// leaving the denser medium); total internal reflection sends the share
// that would refract back with the reflection. A mirror reflects F; a
// transmissive facet refracts (1 - F) x gain, and reflects F only when it
// is smooth (a rough one's reflection is its GGX lobe, lit directly).
struct Split {
  Vec3d reflect, refract;
  double cosOut = 0;  // cosine of the refracted direction (0: none)
  double eta = 1;     // n_incident / n_transmitted
};
inline Split splitAt(const FacetOptics& o, double cosIn, bool inside) {
  Split s;
  s.eta = inside ? o.ior : 1.0 / std::max(o.ior, 1e-6);
  const double sin2 = s.eta * s.eta * std::max(0.0, 1.0 - cosIn * cosIn);
  const bool tir = sin2 >= 1.0;
  s.cosOut = tir ? 0.0 : std::sqrt(1.0 - sin2);
  const Vec3d F = o.reflectance(inside && !tir ? s.cosOut : cosIn);
  const Vec3d one{1, 1, 1};
  if (o.mirror) s.reflect = F;
  if (o.transmit > 0) {
    const Vec3d t = (one - F) * o.transmit;
    if (tir)
      s.reflect = s.reflect + t;
    else
      s.refract = t;
  }
  return s;
}

// Texture space (U, V, W) maps to world by a matrix M (grooved_shading.cpp);
// lengths and angles there follow the metric G = M^T M. Directions are
// vectors (M D in world), normals covectors (M^-T N in world), so the world
// reflection of D about N, written in texture space, is
//   D - 2 (D . N) / (N^T G^-1 N) G^-1 N
// and the cosine of incidence is |D . N| / (|D|_G |N|_G^-1). The identity for
// an orthonormal M. Planar UV mapping is rarely orthonormal (a groove height
// w is the world height w s): reflecting with the Euclidean product there
// would bend every reflected beam.
struct TextureMetric {
  double g[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double gInv[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

  static Vec3d apply(const double m[3][3], const Vec3d& v) {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  // The mirror direction of D about the facet with normal N; cosTheta gets
  // the cosine of incidence (> 0 when D arrives on N's side).
  Vec3d reflect(const Vec3d& D, const Vec3d& N, double& cosTheta) const {
    const Vec3d gn = apply(gInv, N);
    const double nn = dot(N, gn), dn = dot(D, N), dd = dot(D, apply(g, D));
    if (!(nn > 0) || !(dd > 0)) {
      cosTheta = 0;
      return D;
    }
    cosTheta = -dn / std::sqrt(nn * dd);
    return D - gn * (2.0 * dn / nn);
  }
  // The refracted direction of D through the facet with normal N (either
  // side), in the world's metric: eta d + (eta cos_i - cos_t) n for unit
  // world d, n with n on the incident side (Snell's law, as pbrt-v4).
  Vec3d refract(const Vec3d& D, const Vec3d& N, double eta, double cosOut) const {
    const Vec3d gn = apply(gInv, N);
    const double nn = dot(N, gn), dd = dot(D, apply(g, D));
    if (!(nn > 0) || !(dd > 0)) return D;
    const double ln = std::sqrt(nn), ld = std::sqrt(dd);
    const double dn = dot(D, N) / (ld * ln);  // cosine with N (< 0: against it)
    const double side = dn < 0 ? 1.0 : -1.0;  // n on the incident side = side * N
    const double cosIn = -dn * side;
    return D * (eta / ld) + gn * (side * (eta * cosIn - cosOut) / ln);
  }
};

}  // namespace furrow
