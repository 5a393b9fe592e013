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

struct Sampling {
  RTCScene rtc;
  const SurfaceInteraction& si;
  LightQuery query;
  Vec3d org;
  Rng& rng;
  LightSample* out;
  int n;
  uint64_t& shadowRays;

  template <class Light>
  void all(const std::vector<Light>& lights) {
    for (const Light& l : lights) {
      const double u1 = rng.uniform(), u2 = rng.uniform();
      LiSample s;
      if (!l.sampleLi(query, u1, u2, s)) continue;
      if (dot(s.wi, si.ng) <= 0) continue;  // below the surface: no work
      ++shadowRays;
      const double tfar = std::isfinite(s.distance) ? s.distance * (1.0 - 1e-6)
                                                    : std::numeric_limits<float>::infinity();
      if (occluded(rtc, org, s.wi, tfar)) continue;
      out[n++] = {s.wi, s.irradiance, l.diffuse, l.specular};
    }
  }
};

}  // namespace

int sampleLights(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si, Rng& rng,
                 LightSample* out, uint64_t& shadowRays) {
  Sampling s{rtc, si, {si.p, si.ns}, offsetOrigin(si), rng, out, 0, shadowRays};
  s.all(scene.distantLights);
  s.all(scene.pointLights);
  s.all(scene.sphereLights);
  s.all(scene.rectLights);
  s.all(scene.diskLights);
  s.all(scene.cylinderLights);
  s.all(scene.domeLights);
  return s.n;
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

Rgb background(const Scene& scene, const Vec3d& dir) {
  Rgb L;
  for (const DomeLight& d : scene.domeLights)
    if (d.visible) L += d.radianceFrom(dir);
  return L;
}

}  // namespace furrow
