#include "render/notch_hit.h"

#include <algorithm>
#include <cmath>

#include "render/differentials.h"
#include "render/embree_ray.h"

namespace furrow {

bool notchHit(const Accel& accel, RTCScene rtc, const Ray& ray, const RTCRayHit& skirt,
              RTCRayHit& surfaceHit, Vec3d& crossing) {
  const SkirtEdge& e = accel.skirtEdge(skirt.hit.primID);
  const double depth = length(e.down);
  if (!(depth > 0)) return false;
  const Vec3d up = e.down * (-1.0 / depth);
  const double descent = dot(ray.dir, up);
  if (!(descent < 0)) return false;  // the skirt was met from below the plane
  const double t = dot(e.a - ray.org, up) / descent;
  if (!(t >= ray.tnear && t <= double(skirt.ray.tfar))) return false;
  crossing = ray.org + ray.dir * t;
  // The edge's point nearest the crossing, nudged inside the surface.
  const Vec3d ab = e.b - e.a;
  const double len2 = dot(ab, ab);
  if (!(len2 > 0)) return false;
  const double s = std::clamp(dot(crossing - e.a, ab) / len2, 0.0, 1.0);
  const Vec3d inside = e.a + ab * s + e.inward * (1e-6 * std::sqrt(len2));
  Ray probe;
  probe.org = inside + up * depth;
  probe.dir = -up;
  probe.tnear = 0;
  probe.tfar = 2 * depth;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = toEmbree(probe);
  rtcIntersect1(rtc, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  int mesh, instance;
  accel.resolve(rh.hit.geomID, rh.hit.instID[0], mesh, instance);
  if (mesh != e.mesh || instance >= 0) return false;
  surfaceHit = rh;
  return true;
}

void moveInPlane(SurfaceInteraction& si, const Vec3d& crossing) {
  Vec2d duv;
  if (uvOffset(si, crossing - si.p, duv)) si.uv = si.uv + duv;
  si.p = crossing;
}

}  // namespace furrow
