#include "render/integrator.h"

#include <algorithm>
#include <cmath>

#include "grooves/effect_plan.h"
#include "render/differentials.h"
#include "render/direct_lighting.h"
#include "render/embree_ray.h"
#include "render/grooved_shading.h"
#include "render/hit.h"
#include "render/material_eval.h"

namespace furrow {
namespace {

Vec3d reflect(const Vec3d& d, const Vec3d& n) { return d - n * (2.0 * dot(d, n)); }

// Self-intersection offset for a secondary ray leaving si towards dir:
// proportional to the coordinates' magnitude (float BVH precision), to the
// side of the geometric normal that dir goes.
Vec3d offsetTowards(const SurfaceInteraction& si, const Vec3d& dir) {
  const double mag = std::max({std::abs(si.p.x), std::abs(si.p.y), std::abs(si.p.z), 1.0});
  return si.p + si.ng * (dot(dir, si.ng) >= 0 ? mag * 1e-5 : -mag * 1e-5);
}

}  // namespace

IntegratorScratch::IntegratorScratch(size_t lightCount, int maxDepth)
    : lights(size_t(std::max(0, maxDepth)) + 1, std::vector<LightSample>(2 * lightCount + 1)),
      grooves(size_t(std::max(0, maxDepth)) + 1) {}

Integrator::Integrator(const Scene& scene, const Accel& accel, const EffectPlan& plan,
                       const GrooveSettings& grooves)
    : scene_(scene), accel_(accel), rtc_(accel.handle()), plan_(plan), grooves_(grooves) {}

bool Integrator::bounces(int depth) const {
  return plan_.enabled(Effect::Indirect) && depth < grooves_.maxDepth;
}

RayDifferential Integrator::reflected(const SurfaceInteraction& si, const RayDifferential& in,
                                      const Vec3d& n, const Vec3d& dir) const {
  // Flat-mirror differentials (pbrt-v4's SurfaceInteraction::SpawnRay for
  // specular reflection, dn/dx = 0): origins at the footprint's corners,
  // the offset directions reflected like the ray, shifted onto `dir`.
  const Vec3d org = offsetTowards(si, dir);
  const Vec3d base = reflect(in.ray.dir, n);
  const auto aux = [&](const Vec3d& dp, const Ray& r) {
    return Ray{org + dp, normalize(dir + (reflect(r.dir, n) - base)), 0.0, INFINITY};
  };
  return {Ray{org, dir, 0.0, INFINITY}, aux(si.dpdx, in.rx), aux(si.dpdy, in.ry)};
}

Rgb Integrator::trace(const RayDifferential& r, int depth, Rng& rng, IntegratorScratch& ts) const {
  ++ts.counters.sceneRays;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = toEmbree(r.ray);
  rtcIntersect1(rtc_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
    return lightsSeenAlong(scene_, r.ray.org, r.ray.dir, INFINITY);
  const Rgb lights = lightsSeenAlong(scene_, r.ray.org, r.ray.dir, double(rh.ray.tfar));
  SurfaceInteraction si = makeInteraction(scene_, accel_, rh, r.ray.dir);
  computeDifferentials(si, r.rx, r.ry);
  return lights + shade(si, r, depth, rng, ts);
}

Rgb Integrator::shade(SurfaceInteraction& si, const RayDifferential& ray, int depth, Rng& rng,
                      IntegratorScratch& ts) const {
  RenderCounters& c = ts.counters;
  LightSample* lights = ts.lights[size_t(depth)].data();
  const Mesh& mesh = scene_.meshes[size_t(si.mesh)];
  if (mesh.grooveSurface >= 0 && si.hasUV) {
    const int n = sampleLights(scene_, rtc_, si, rng, lights, c.shadowRays);
    const GrooveSurface& surface = scene_.grooveSurfaces[size_t(mesh.grooveSurface)];
    GrooveScratch& gs = ts.grooves[size_t(depth)];
    const GroovedRadiance g =
        shadeGrooved(scene_, surface, grooves_, plan_, si, lights, n, depth, gs, ts.grooveCounters);
    const PreviewSurface& base = scene_.material(surface.surfaceMaterial);
    if (g.plain) {
      Rgb L = shadePlain(base, si, lights, n);
      if (isMirror(base) && bounces(depth)) {
        const Vec3d dir = reflect(-si.wo, si.ns);
        L += Rgb(mirrorReflectance(base, dot(si.wo, si.ns))) *
             trace(reflected(si, ray, si.ns, dir), depth + 1, rng, ts);
      }
      return L;
    }
    // 6.2: what the beams that leave the surface see, each after its own
    // bounces inside the grooves.
    Rgb L = g.radiance;
    for (const BeamEscape& e : gs.beams.escapes) {
      if (!(e.weight.x > 0 || e.weight.y > 0 || e.weight.z > 0)) continue;
      if (depth + e.depth > grooves_.maxDepth) continue;  // the kernel keeps the budget
      // The differentials reflect about the mirror that sends wo to dir.
      const Vec3d h = normalize(e.dir + si.wo);
      L += Rgb(e.weight) * trace(reflected(si, ray, length(h) > 0 ? h : si.ns, e.dir),
                                 depth + e.depth, rng, ts);
    }
    return L;
  }
  // Textures first: a normal map bends the shading normal the lights see.
  const PreviewSurface m = evaluateMaterial(scene_, mesh.materialOf(size_t(si.triangle)), si);
  const int n = sampleLightsMis(scene_, rtc_, si, m, rng, lights, c.shadowRays);
  Rgb L = shadePlain(m, si, lights, n);
  if (isMirror(m) && bounces(depth)) {
    const Vec3d dir = reflect(-si.wo, si.ns);
    L += Rgb(mirrorReflectance(m, dot(si.wo, si.ns))) *
         trace(reflected(si, ray, si.ns, dir), depth + 1, rng, ts);
  }
  return L;
}

std::vector<FacetOptics> materialOptics(const Scene& scene) {
  std::vector<FacetOptics> out(scene.materials.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const PreviewSurface& m = scene.materials[i];
    const SpecularColors c = specularColors(m);
    out[i] = {isMirror(m), c.f0, c.f90};
  }
  return out;
}

void planIndirect(EffectPlan& plan, const Scene& scene, const GrooveSettings& settings) {
  SpecularCounts counts;
  const auto mirror = [&](int material) {
    return material >= 0 && isMirror(scene.material(material));
  };
  for (const GrooveSurface& g : scene.grooveSurfaces) {
    bool any = mirror(g.surfaceMaterial);
    for (int32_t m : g.facetMaterials) any = any || mirror(m);
    counts.mirrorGrooveSurfaces += any;
  }
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.grooveSurface >= 0) continue;
    bool any = mirror(mesh.material) || (mesh.material < 0 && isMirror(scene.defaultMaterial));
    for (int32_t m : mesh.triangleMaterials) any = any || mirror(m);
    counts.mirrorMeshes += any;
  }
  for (size_t i = 0; i < scene.materials.size(); ++i)
    counts.transmissiveMaterials +=
        scene.materials[i].opacity < 1 &&
        !(i < scene.materialInputs.size() && scene.materialInputs[i].opacityThreshold > 0);
  planIndirect(plan, settings, counts);
}

}  // namespace furrow
