#include "render/direct_lighting.h"

#include <algorithm>
#include <limits>

namespace furrow {
namespace {

// Self-intersection offset proportional to the coordinates' magnitude
// (float BVH precision), along the geometric normal.
Vec3d offsetOrigin(const SurfaceInteraction& si) {
  const double mag = std::max({std::abs(si.p.x), std::abs(si.p.y), std::abs(si.p.z), 1.0});
  return si.p + si.ng * (mag * 1e-5);
}

bool occluded(RTCScene rtc, const Vec3d& org, const Vec3d& dir, double tfar) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  r.org_x = float(org.x); r.org_y = float(org.y); r.org_z = float(org.z);
  r.dir_x = float(dir.x); r.dir_y = float(dir.y); r.dir_z = float(dir.z);
  r.tnear = 0.0f;
  r.tfar = float(tfar);
  r.mask = 0xFFFFFFFFu;
  r.time = 0.0f;
  r.id = 0;
  r.flags = 0;
  rtcOccluded1(rtc, &ctx, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

}  // namespace

int sampleLights(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si,
                 LightSample* out, uint64_t& shadowRays) {
  int n = 0;
  const Vec3d org = offsetOrigin(si);
  for (const DistantLight& l : scene.distantLights) {
    if (dot(l.toLight, si.ng) <= 0) continue;  // below the surface: no work
    ++shadowRays;
    if (occluded(rtc, org, l.toLight, std::numeric_limits<float>::infinity())) continue;
    out[n++] = {l.toLight, l.irradiance, l.diffuse, l.specular};
  }
  for (const PointLight& l : scene.pointLights) {
    const Vec3d d = l.position - si.p;
    const double d2 = dot(d, d);
    if (!(d2 > 0)) continue;
    const Vec3d wi = d / std::sqrt(d2);
    if (dot(wi, si.ng) <= 0) continue;
    ++shadowRays;
    if (occluded(rtc, org, wi, std::sqrt(d2) * (1.0 - 1e-6))) continue;
    out[n++] = {wi, l.intensity * float(1.0 / d2), l.diffuse, l.specular};
  }
  return n;
}

Rgb shadePlain(const PreviewSurface& m, const SurfaceInteraction& si, const LightSample* lights,
               int n) {
  Rgb L = m.emissiveColor;
  for (int i = 0; i < n; ++i) {
    const BrdfTerms b = evalPreviewSurface(m, si.ns, si.wo, lights[i].wi);
    L += (b.diffuse * lights[i].diffuse + b.specular * lights[i].specular) * lights[i].irradiance;
  }
  return L;
}

}  // namespace furrow
