// What a primary hit knows about the surface (pbrt-v4's SurfaceInteraction,
// reduced): position, frames, and the pixel footprint on the surface and in
// UV space from ray differentials. The groove kernel consumes exactly this.
#pragma once
#include "core/vec.h"

namespace furrow {

struct SurfaceInteraction {
  Vec3d p;            // world position
  Vec3d ng;           // geometric normal, facing the viewer
  Vec3d ns;           // shading normal W, facing the viewer
  Vec3d wo;           // unit, towards the viewer
  Vec2d uv;           // texture coordinates
  Vec3d dpdu, dpdv;   // world tangents of UV space
  Vec3d dpdx, dpdy;   // footprint half-axes on the surface (world)
  Vec2d duvdx, duvdy; // footprint half-axes in UV (the paper's A1, A2)
  Rgb displayColor;    // the mesh's displayColor primvar here, when it has one
  int mesh = -1;
  int triangle = -1;  // the primitive: a triangle, or a face of a subdivision surface
  int instance = -1;  // the Instance placing the mesh, -1 = the world
  bool frontFacing = true;  // the ray met the outward side (authored normals, else the winding)
  bool hasUV = false;
  bool hasDisplayColor = false;

  // Local UV-to-world scale s = sqrt(|dP/du x dP/dv|): a UV length l is the
  // world length l * s (docs/conventions.md).
  double uvToWorldScale() const { return std::sqrt(length(cross(dpdu, dpdv))); }
};

}  // namespace furrow
