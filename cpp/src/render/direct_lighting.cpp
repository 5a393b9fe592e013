#include "render/direct_lighting.h"

#include <algorithm>
#include <limits>

#include "scene/bsdf_sampling.h"
#include "render/embree_ray.h"

namespace furrow {
namespace {

// Self-intersection offset proportional to the coordinates' magnitude
// (float BVH precision), along the geometric normal.
Vec3d offsetOrigin(const Vec3d& p, const Vec3d& ng) {
  const double mag = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0});
  return p + ng * (mag * 1e-5);
}

double shadowRayLength(double distance) {
  return std::isfinite(distance) ? distance * (1.0 - 1e-6)
                                 : std::numeric_limits<float>::infinity();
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

// Distance to the nearest surface along (org, dir), infinite when none.
double nearestHit(RTCScene rtc, const Vec3d& org, const Vec3d& dir) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = toEmbree(Ray{org, dir, 0.0, std::numeric_limits<double>::infinity()});
  rtcIntersect1(rtc, &ctx, &rh);
  return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? INFINITY : double(rh.ray.tfar);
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
  // Multiple importance sampling: the BSDF strategy, its direction (valid
  // when bsdfPdf > 0) and how far it travels unoccluded, traced the first
  // time the direction finds a light (never, when it finds none).
  const PreviewSurfaceSampler* bsdf = nullptr;
  Vec3d bsdfWi;
  double bsdfPdf = 0, bsdfFree = -1;
  // The hard-shadow signature (sampleLights' deltaMask), or null; maskOnly:
  // trace the delta lights' shadow rays only, record nothing else.
  uint32_t* deltaMask = nullptr;
  bool maskOnly = false;
  bool keepOccluded = false;
  int lightIndex = 0;

  double unoccluded() {
    if (bsdfFree < 0) {
      ++shadowRays;
      bsdfFree = nearestHit(rtc, org, bsdfWi);
    }
    return bsdfFree;
  }

  template <class Light>
  void all(const std::vector<Light>& lights) {
    for (const Light& l : lights) {
      const int j = lightIndex++;
      const double u1 = rng.uniform(), u2 = rng.uniform();
      LiSample s;
      if (l.sampleLi(query, u1, u2, s) && dot(s.wi, si.ng) > 0 &&  // below: no work
          !(maskOnly && std::isfinite(s.pdf))) {
        ++shadowRays;
        const bool blocked = occluded(rtc, org, s.wi, shadowRayLength(s.distance));
        if (!blocked && deltaMask && std::isinf(s.pdf) && j < 32) *deltaMask |= uint32_t(1) << j;
        if (!maskOnly && (!blocked || keepOccluded)) {
          const double w = bsdf ? powerHeuristic(s.pdf, bsdf->pdf(s.wi)) : 1.0;
          if (w > 0)
            out[n++] = {s.wi, s.irradiance * float(w), l.diffuse, l.specular, s.distance,
                        blocked};
        }
      }
      if (!(bsdfPdf > 0)) continue;
      const LiHit h = l.hitLi(query, bsdfWi);
      if (!(h.pdf > 0)) continue;
      const double free = unoccluded();
      if (!(std::isinf(free) || h.distance * (1.0 - 1e-6) < free)) continue;
      const double w = powerHeuristic(bsdfPdf, h.pdf) / bsdfPdf;
      if (w > 0) out[n++] = {bsdfWi, h.radiance * float(w), l.diffuse, l.specular};
    }
  }

  void lights(const Scene& scene) {
    all(scene.distantLights);
    all(scene.pointLights);
    all(scene.sphereLights);
    all(scene.rectLights);
    all(scene.diskLights);
    all(scene.cylinderLights);
    all(scene.domeLights);
  }
};

}  // namespace

int sampleLights(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si, Rng& rng,
                 LightSample* out, uint64_t& shadowRays, uint32_t* deltaMask,
                 bool keepOccluded) {
  Sampling s{rtc, si, {si.p, si.ns}, offsetOrigin(si.p, si.ng), rng, out, 0, shadowRays};
  s.deltaMask = deltaMask;
  s.keepOccluded = keepOccluded;
  s.lights(scene);
  return s.n;
}

bool shadowRayBlocked(RTCScene rtc, const Vec3d& p, const Vec3d& ng, const Vec3d& dir,
                      double tfar, uint64_t& shadowRays) {
  ++shadowRays;
  return occluded(rtc, offsetOrigin(p, ng), dir, shadowRayLength(tfar));
}

uint32_t deltaLightMask(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si,
                        uint64_t& shadowRays) {
  uint32_t mask = 0;
  Rng rng(0, 0);  // delta lights draw nothing from it
  Sampling s{rtc, si, {si.p, si.ns}, offsetOrigin(si.p, si.ng), rng, nullptr, 0, shadowRays};
  s.deltaMask = &mask;
  s.maskOnly = true;
  s.lights(scene);
  return mask;
}

int sampleLightsMis(const Scene& scene, RTCScene rtc, const SurfaceInteraction& si,
                    const PreviewSurface& m, Rng& rng, LightSample* out, uint64_t& shadowRays,
                    uint32_t* deltaMask) {
  const PreviewSurfaceSampler bsdf(m, si.ns, si.wo);
  Sampling s{rtc, si, {si.p, si.ns}, offsetOrigin(si.p, si.ng), rng, out, 0, shadowRays, &bsdf};
  s.deltaMask = deltaMask;
  const double uLobe = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
  if (bsdf.sample(uLobe, u1, u2, s.bsdfWi) && dot(s.bsdfWi, si.ng) > 0)
    s.bsdfPdf = bsdf.pdf(s.bsdfWi);
  s.lights(scene);
  return s.n;
}

Rgb shadePlain(const PreviewSurface& m, const SurfaceInteraction& si, const LightSample* lights,
               int n) {
  Rgb L = m.emissiveColor;
  for (int i = 0; i < n; ++i) {
    if (lights[i].occluded) continue;
    const BrdfTerms b = evalPreviewSurface(m, si.ns, si.wo, lights[i].wi);
    L += (b.diffuse * lights[i].diffuse + b.specular * lights[i].specular) * lights[i].irradiance;
  }
  return L;
}

namespace {

template <class Light>
void seen(const std::vector<Light>& lights, const LightQuery& q, const Vec3d& dir, double tHit,
          Rgb& L) {
  for (const Light& l : lights) {
    const LiHit h = l.hitLi(q, dir);
    if (h.distance < tHit || (std::isinf(h.distance) && std::isinf(tHit)))
      L += h.radiance * l.specular;
  }
}

}  // namespace

Rgb lightsSeenAlong(const Scene& scene, const Vec3d& org, const Vec3d& dir, double tHit) {
  const LightQuery q{org, dir};
  Rgb L;
  seen(scene.distantLights, q, dir, tHit, L);
  seen(scene.sphereLights, q, dir, tHit, L);
  seen(scene.rectLights, q, dir, tHit, L);
  seen(scene.diskLights, q, dir, tHit, L);
  seen(scene.domeLights, q, dir, tHit, L);
  return L;
}

Rgb background(const Scene& scene, const Vec3d& dir) {
  Rgb L;
  for (const DomeLight& d : scene.domeLights)
    if (d.visible) L += d.radianceFrom(dir);
  return L;
}

}  // namespace furrow
