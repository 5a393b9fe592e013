// Conversion of a camera Ray into Embree's ray-hit record.
#pragma once
#include <embree3/rtcore.h>

#include "scene/camera.h"

namespace furrow {

inline RTCRayHit toEmbree(const Ray& r) {
  RTCRayHit rh;
  rh.ray.org_x = float(r.org.x); rh.ray.org_y = float(r.org.y); rh.ray.org_z = float(r.org.z);
  rh.ray.dir_x = float(r.dir.x); rh.ray.dir_y = float(r.dir.y); rh.ray.dir_z = float(r.dir.z);
  rh.ray.tnear = float(r.tnear);
  rh.ray.tfar = float(r.tfar);
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.time = 0.0f;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace furrow
