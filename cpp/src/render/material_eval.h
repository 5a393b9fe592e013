// A material's UsdPreviewSurface parameters at one hit: the constants with
// every connected input (UsdUVTexture, UsdPrimvarReader) looked up at the
// hit's texture coordinates, filtered over its ray-differential footprint.
#pragma once
#include "render/interaction.h"
#include "scene/scene.h"

namespace furrow {

// A normal map, when connected, bends si.ns (tangent space: dP/du, dP/dv, ns).
PreviewSurface evaluateMaterial(const Scene& scene, int material, SurfaceInteraction& si);

}  // namespace furrow
