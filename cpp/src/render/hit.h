// Turn an Embree hit into a SurfaceInteraction (position, normals, UV frame).
#pragma once
#include <embree3/rtcore.h>

#include "render/interaction.h"
#include "scene/scene.h"

namespace furrow {

SurfaceInteraction makeInteraction(const Scene& scene, const RTCRayHit& rh, const Vec3d& rayDir);

}  // namespace furrow
