// Camera rays that pass below a grooved mesh's edge (scene/border_skirts.h):
// the paper's section 8 leaves silhouettes to the geometry, and at a grazing
// view from outside a UV border the grooves' open notches are seen there.
#pragma once
#include <embree3/rtcore.h>

#include "render/interaction.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace furrow {

// `skirt`: where `ray` met a border skirt, before anything of the scene.
// The ray crossed the surface's plane outside its border at `crossing` and
// went on below the edge: what it can see there lies in the notches, seen
// through the footprint at `crossing`. surfaceHit becomes the surface as it
// is at the edge's nearest point, just inside (a probe ray down onto it);
// false when the ray did not come down through the plane or the probe finds
// another surface (nothing is seen then but what the ray meets anyway).
bool notchHit(const Accel& accel, RTCScene rtc, const Ray& ray, const RTCRayHit& skirt,
              RTCRayHit& surfaceHit, Vec3d& crossing);

// si (the probe's interaction) carried in its tangent plane to `crossing`:
// position and texture coordinates extended linearly, frames kept.
void moveInPlane(SurfaceInteraction& si, const Vec3d& crossing);

}  // namespace furrow
