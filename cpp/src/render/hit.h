// Turn an Embree hit into a SurfaceInteraction (position, normals, UV frame)
// in world space, for triangle meshes and subdivision limit surfaces, placed
// directly or through an instance.
#pragma once
#include <embree3/rtcore.h>

#include "render/interaction.h"
#include "scene/scene.h"

namespace furrow {

SurfaceInteraction makeInteraction(const Scene& scene, const Accel& accel, const RTCRayHit& rh,
                                   const Vec3d& rayDir);

}  // namespace furrow
