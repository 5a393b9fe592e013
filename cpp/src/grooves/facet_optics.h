// What section 6 needs to know about a facet's material and about the
// texture space's metric, as small values the kernel reads (it never sees
// the scene): whether the material is an ideal mirror, Storm's Fresnel
// colours, and the inner product that makes reflection in texture space the
// world's reflection.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace furrow {

// One core material's specular optics (scene.materials, by index).
struct FacetOptics {
  bool mirror = false;  // roughness 0: an ideal mirror (paper 6.1)
  Vec3d f0, f90;        // Storm's specular colours (preview_surface.h)
  // Storm's mix(F0, F90, (1 - cos)^5), cos = cosine of incidence.
  Vec3d reflectance(double cosTheta) const {
    const double m = std::max(0.0, 1.0 - cosTheta), m2 = m * m;
    return lerp(m2 * m2 * m, f0, f90);
  }
};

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
};

}  // namespace furrow
