// A material's UsdPreviewSurface parameters at one hit: the constants with
// every connected input (UsdUVTexture, UsdPrimvarReader) looked up at the
// hit's texture coordinates, filtered over its ray-differential footprint.
#pragma once
#include "render/interaction.h"
#include "scene/scene.h"

namespace furrow {

// The parameters, and the tangent-space normal a connected normal map reads
// (bends = false without one, or without texture coordinates).
struct MaterialSample {
  PreviewSurface surface;
  Vec3d tangentNormal;
  bool bends = false;
};

// The material at the footprint of si (si.uv, si.duvdx / duvdy, its
// displayColor); si is not changed.
MaterialSample sampleMaterial(const Scene& scene, int material, const SurfaceInteraction& si);

// The shading normal n bent by a normal map's tangent-space normal in the
// frame (dP/du, dP/dv, n) of a surface; n itself where the bent normal
// would face away from the geometric normal ng.
Vec3d bentNormal(const Vec3d& tangentNormal, const Vec3d& n, const Vec3d& ng, const Vec3d& dpdu,
                 const Vec3d& dpdv);

// sampleMaterial, with a normal map's bend applied to si.ns.
PreviewSurface evaluateMaterial(const Scene& scene, int material, SurfaceInteraction& si);

}  // namespace furrow
