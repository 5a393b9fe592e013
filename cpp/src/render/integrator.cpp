#include "render/integrator.h"

#include <algorithm>
#include <cmath>

#include "grooves/effect_plan.h"
#include "grooves/glossy_lobe.h"
#include "render/differentials.h"
#include "render/direct_lighting.h"
#include "render/embree_ray.h"
#include "render/grooved_shading.h"
#include "render/hit.h"
#include "render/material_eval.h"

namespace furrow {
namespace {

Vec3d reflect(const Vec3d& d, const Vec3d& n) { return d - n * (2.0 * dot(d, n)); }

// Escapes of a grooved footprint below the camera level traced exactly: 4,
// and 16 with transmission on, where a footprint seen from within a slab
// splits into tens of escapes of similar weight (fig20 at 64x48: with 4 the
// one escape sampled for the rest left 2.5% noise, with 16 0.12%, for 19%
// more scene rays). Without glass images stay as they were.
constexpr int kEscapesTraced = 4;
constexpr int kEscapesTracedThroughGlass = 16;

// Section 6.3's glossy materials: rough and opaque (a rough glass keeps its
// smooth refraction, and its reflection is lit directly).
bool isGlossy(const PreviewSurface& m) { return !isMirror(m) && !(m.opacity < 1); }

// A material's specular optics (what the kernel's FacetOptics holds):
// mirror at roughness 0, refraction gain 1 - opacity and glass index ior as
// hdPrman translates UsdPreviewSurface (docs/conventions.md). Cut-out
// materials arrive with opacity 1 (evaluateMaterial).
FacetOptics opticsOf(const PreviewSurface& m) {
  const SpecularColors c = specularColors(m);
  FacetOptics o{isMirror(m), c.f0, c.f90};
  o.transmit = std::clamp(1.0 - double(m.opacity), 0.0, 1.0);
  o.ior = m.ior;
  o.glossy = isGlossy(m);
  o.lobe = m;
  return o;
}

// Self-intersection offset for a secondary ray leaving si towards dir:
// proportional to the coordinates' magnitude (float BVH precision), to the
// side of the geometric normal that dir goes.
Vec3d offsetTowards(const SurfaceInteraction& si, const Vec3d& dir) {
  const double mag = std::max({std::abs(si.p.x), std::abs(si.p.y), std::abs(si.p.z), 1.0});
  return si.p + si.ng * (dot(dir, si.ng) >= 0 ? mag * 1e-5 : -mag * 1e-5);
}

// 6.2: the hit and its ray as a grooved escape leaves them: from the
// centre of the strip of the base plane its rays cross, with the footprint
// narrowed across the grooves to that strip (the pixel's extent along
// them). A strip narrower than the footprint is a narrower part of the
// screen: the screen offsets c that map to `across` (J c = across, J =
// [duvdx duvdy]) shrink the ray's direction differentials as they shrink
// its origins, since a pinhole's rays through the strip diverge only by the
// strip's angle (through glass, after a bounce off the far face, the
// divergence over the path would otherwise dominate the footprint). The
// kernel's footprint half-width along `across` is |duvdx . across| +
// |duvdy . across| (the support of the projected box); the strip's is
// e.halfWidth. Unknown strips keep the hit's footprint.
struct EscapeStart {
  SurfaceInteraction si;
  RayDifferential ray;
};
EscapeStart escapeStart(const SurfaceInteraction& si, const RayDifferential& ray,
                        const BeamEscape& e) {
  EscapeStart out{si, ray};
  if (!(e.halfWidth >= 0)) return out;
  const Vec2d off = e.at - si.uv;
  out.si.p = si.p + si.dpdu * off.x + si.dpdv * off.y;
  const double bx = dot(si.duvdx, e.across), by = dot(si.duvdy, e.across);
  const double full = std::abs(bx) + std::abs(by);
  const double det = si.duvdx.x * si.duvdy.y - si.duvdy.x * si.duvdx.y;
  if (!(full > e.halfWidth) || !(std::abs(det) > 1e-300)) return out;
  const double keep = 1.0 - e.halfWidth / full;
  const Vec2d c{(e.across.x * si.duvdy.y - si.duvdy.x * e.across.y) / det,
                (si.duvdx.x * e.across.y - e.across.x * si.duvdx.y) / det};
  const Vec3d alongP = si.dpdx * c.x + si.dpdy * c.y;  // = dP along `across`
  const Vec3d ddx = ray.rx.dir - ray.ray.dir, ddy = ray.ry.dir - ray.ray.dir;
  const Vec3d alongD = ddx * c.x + ddy * c.y;
  out.si.dpdx = si.dpdx - alongP * (bx * keep);
  out.si.dpdy = si.dpdy - alongP * (by * keep);
  out.ray.rx.dir = ray.rx.dir - alongD * (bx * keep);
  out.ray.ry.dir = ray.ry.dir - alongD * (by * keep);
  return out;
}

}  // namespace

IntegratorScratch::IntegratorScratch(size_t lightCount, int maxDepth)
    : lights(size_t(std::max(0, maxDepth)) + 1, std::vector<LightSample>(2 * lightCount + 1)),
      grooves(size_t(std::max(0, maxDepth)) + 1),
      materials(size_t(std::max(0, maxDepth)) + 1),
      escapeOrder(size_t(std::max(0, maxDepth)) + 1) {}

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
  // the offset directions reflected like the ray, shifted onto `dir`. A
  // refracted ray (dir on the far side) keeps the offsets unreflected.
  const Vec3d org = offsetTowards(si, dir);
  const bool through = dot(dir, si.ng) * dot(in.ray.dir, si.ng) > 0;
  const auto turn = [&](const Vec3d& d) { return through ? d : reflect(d, n); };
  const Vec3d base = turn(in.ray.dir);
  const auto aux = [&](const Vec3d& dp, const Ray& r) {
    return Ray{org + dp, normalize(dir + (turn(r.dir) - base)), 0.0, INFINITY};
  };
  return {Ray{org, dir, 0.0, INFINITY}, aux(si.dpdx, in.rx), aux(si.dpdy, in.ry), in.filter};
}

Rgb Integrator::specular(const SurfaceInteraction& si, const RayDifferential& ray,
                         const PreviewSurface& m, int depth, Rng& rng,
                         IntegratorScratch& ts) const {
  FacetOptics o = opticsOf(m);
  if (!plan_.enabled(Effect::Transmission)) o.transmit = 0;
  if (!o.specular() || !bounces(depth)) return {};
  const double c = dot(si.wo, si.ns);
  if (!(c > 0)) return {};
  // Leaving a closed object (its back face) the indices swap.
  const Split sp = splitAt(o, c, !si.frontFacing);
  Rgb L;
  if (sp.reflect.x > 0 || sp.reflect.y > 0 || sp.reflect.z > 0)
    L += Rgb(sp.reflect) *
         trace(reflected(si, ray, si.ns, reflect(-si.wo, si.ns)), depth + 1, rng, ts, true);
  if (sp.cosOut > 0 && (sp.refract.x > 0 || sp.refract.y > 0 || sp.refract.z > 0)) {
    // Snell's law with n on the incident side (pbrt-v4's Refract).
    const Vec3d t = -si.wo * sp.eta + si.ns * (sp.eta * c - sp.cosOut);
    L += Rgb(sp.refract) * trace(reflected(si, ray, si.ns, normalize(t)), depth + 1, rng, ts, true);
  }
  return L;
}

Rgb Integrator::glossy(const SurfaceInteraction& si, const RayDifferential& ray,
                       const PreviewSurface& m, int depth, Rng& rng, IntegratorScratch& ts) const {
  if (!plan_.enabled(Effect::GlossyIndirect) || !isGlossy(m) || depth >= grooves_.maxDepth)
    return {};
  const int n = depth == 0 ? grooves_.glossyDirections : 1;
  const double side = dot(si.wo, si.ng);
  Rgb L;
  for (int k = 0; k < n; ++k) {
    ++ts.grooveCounters.glossyDirections;
    Vec3d wi, f;
    if (!sampleLobe(m, si.ns, si.wo, rng, wi, f)) continue;
    if (!(dot(wi, si.ng) * side > 0)) continue;  // below the geometric surface
    // The differentials reflect about the half vector, as a mirror's would.
    L += Rgb(f * (1.0 / n)) *
         trace(reflected(si, ray, normalize(wi + si.wo), wi), depth + 1, rng, ts, false);
  }
  return L;
}

Rgb Integrator::trace(const RayDifferential& r, int depth, Rng& rng, IntegratorScratch& ts,
                      bool seesLights, bool background) const {
  ++ts.counters.sceneRays;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = toEmbree(r.ray);
  rtcIntersect1(rtc_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    if (background) return furrow::background(scene_, r.ray.dir);
    return seesLights ? lightsSeenAlong(scene_, r.ray.org, r.ray.dir, INFINITY) : Rgb{};
  }
  const Rgb lights =
      seesLights ? lightsSeenAlong(scene_, r.ray.org, r.ray.dir, double(rh.ray.tfar)) : Rgb{};
  SurfaceInteraction si = makeInteraction(scene_, accel_, rh, r.ray.dir);
  computeDifferentials(si, r.rx, r.ry);
  return lights + shade(si, r, depth, rng, ts);
}

Rgb Integrator::behind(const SurfaceInteraction& si, const RayDifferential& ray, const Vec2d& at,
                       int depth, Rng& rng, IntegratorScratch& ts) const {
  ++ts.grooveCounters.offSurfaceRays;
  // The hit beyond is shaded one scratch level down (this footprint's is in
  // use); with no level left the part ends black, or the background for a
  // camera ray.
  if (depth >= grooves_.maxDepth)
    return depth == 0 ? background(scene_, -si.wo) : Rgb{};
  // The ray goes on from where the part's rays cross the surface's plane
  // (`at`, UV from the footprint centre): past the edge of a solid's face
  // it meets the next face from outside, as those rays do.
  SurfaceInteraction from = si;
  from.p = si.p + si.dpdu * at.x + si.dpdv * at.y;
  return trace(reflected(from, ray, si.ns, -si.wo), depth + 1, rng, ts, depth > 0, depth == 0);
}

Rgb Integrator::shade(SurfaceInteraction& si, const RayDifferential& ray, int depth, Rng& rng,
                      IntegratorScratch& ts) const {
  RenderCounters& c = ts.counters;
  LightSample* lights = ts.lights[size_t(depth)].data();
  const Mesh& mesh = scene_.meshes[size_t(si.mesh)];
  if (depth == 0) ts.deltaMask = 0;
  if (mesh.grooveSurface >= 0 && si.hasUV) {
    // The footprint integrates the grooves' own shadows; a hard shadow cast
    // by other geometry is one ray per pixel: its edges are refined too.
    uint32_t* deltaMask = depth == 0 ? &ts.deltaMask : nullptr;
    ts.grooveCounters.insideViews += !si.frontFacing;  // through glass, from below
    const int n = sampleLights(scene_, rtc_, si, rng, lights, c.shadowRays, deltaMask, true);
    const GrooveSurface& surface = scene_.grooveSurfaces[size_t(mesh.grooveSurface)];
    GrooveScratch& gs = ts.grooves[size_t(depth)];
    const GroovedRadiance g = shadeGrooved(scene_, surface, grooves_, plan_, si, ray.filter,
                                           ray.rx.dir - ray.ray.dir, ray.ry.dir - ray.ray.dir,
                                           lights, n, depth, rng, rtc_, gs,
                                           ts.materials[size_t(depth)], ts.grooveCounters,
                                           c.shadowRays);
    if (g.plain) {  // no groove here: the base material as on a plain surface
      const PreviewSurface base = evaluateMaterial(scene_, surface.surfaceMaterial, si);
      return shadePlain(base, si, lights, n) + specular(si, ray, base, depth, rng, ts) +
             glossy(si, ray, base, depth, rng, ts);
    }
    Rgb L = g.radiance;
    if (gs.offSurface > 0)
      L += behind(si, ray, gs.offSurfaceAt, depth, rng, ts) * float(gs.offSurface);
    // 6.2: what the beams that leave the surface see, each after its own
    // bounces inside the grooves.
    const auto traceEscape = [&](const BeamEscape& e, double scale) {
      // The differentials reflect about the mirror that sends wo to dir.
      const Vec3d h = normalize(e.dir + si.wo);
      const EscapeStart from = escapeStart(si, ray, e);
      return Rgb(e.weight * scale) * trace(reflected(from.si, from.ray,
                                                     length(h) > 0 ? h : si.ns, e.dir),
                                           depth + e.depth, rng, ts, e.seesLights);
    };
    std::vector<int32_t>& order = ts.escapeOrder[size_t(depth)];
    order.clear();
    for (size_t i = 0; i < gs.beams.escapes.size(); ++i) {
      const BeamEscape& e = gs.beams.escapes[i];
      if (!(e.weight.x > 0 || e.weight.y > 0 || e.weight.z > 0)) continue;
      if (depth + e.depth > grooves_.maxDepth) continue;  // the kernel keeps the budget
      order.push_back(int32_t(i));
    }
    const auto weightOf = [&](int32_t i) {
      const Vec3d& w = gs.beams.escapes[size_t(i)].weight;
      return std::max({w.x, w.y, w.z});
    };
    // A footprint seen by a camera ray traces every escape (exact). Deeper,
    // a grooved footprint seen through glass may split into hundreds of
    // escapes at every level: the `traced` heaviest are traced, and
    // one of the rest chosen in proportion to its weight stands for all of
    // them (weighted by their sum over its own: unbiased, noise only there).
    const int traced =
        plan_.enabled(Effect::Transmission) ? kEscapesTracedThroughGlass : kEscapesTraced;
    if (depth == 0 || order.size() <= size_t(traced) + 1) {
      for (int32_t i : order) L += traceEscape(gs.beams.escapes[size_t(i)], 1.0);
      return L;
    }
    std::partial_sort(order.begin(), order.begin() + traced, order.end(),
                      [&](int32_t a, int32_t b) { return weightOf(a) > weightOf(b) ||
                                                         (weightOf(a) == weightOf(b) && a < b); });
    for (int k = 0; k < traced; ++k) L += traceEscape(gs.beams.escapes[size_t(order[size_t(k)])], 1.0);
    double rest = 0;
    for (size_t k = size_t(traced); k < order.size(); ++k) rest += weightOf(order[k]);
    if (rest > 0) {
      double u = rng.uniform() * rest;
      size_t pick = order.size() - 1;
      for (size_t k = size_t(traced); k < order.size(); ++k)
        if ((u -= weightOf(order[k])) < 0) {
          pick = k;
          break;
        }
      ++c.escapesSampled;
      L += traceEscape(gs.beams.escapes[size_t(order[pick])], rest / weightOf(order[pick]));
    }
    return L;
  }
  // Textures first: a normal map bends the shading normal the lights see.
  const PreviewSurface m = evaluateMaterial(scene_, mesh.materialOf(size_t(si.triangle)), si);
  const int n = sampleLightsMis(scene_, rtc_, si, m, rng, lights, c.shadowRays);
  return shadePlain(m, si, lights, n) + specular(si, ray, m, depth, rng, ts) +
         glossy(si, ray, m, depth, rng, ts);
}

std::vector<FacetOptics> materialOptics(const Scene& scene) {
  std::vector<FacetOptics> out(scene.materials.size());
  for (size_t i = 0; i < out.size(); ++i) {
    PreviewSurface m = scene.materials[i];
    if (scene.hasCutOut(int(i))) m.opacity = 1;
    out[i] = opticsOf(m);
  }
  return out;
}

void planIndirect(EffectPlan& plan, const Scene& scene, const GrooveSettings& settings) {
  SpecularCounts counts;
  const auto mirror = [&](int material) {
    return material >= 0 && isMirror(scene.material(material));
  };
  // Cut-out materials are opaque where they are not cut (evaluateMaterial).
  const auto glossy = [&](int material) {
    PreviewSurface m = material >= 0 ? scene.material(material) : scene.defaultMaterial;
    if (material >= 0 && scene.hasCutOut(material)) m.opacity = 1;
    return isGlossy(m);
  };
  for (const GrooveSurface& g : scene.grooveSurfaces) {
    bool any = mirror(g.surfaceMaterial), rough = glossy(g.surfaceMaterial);
    for (int32_t m : g.facetMaterials) {
      any = any || mirror(m);
      rough = rough || glossy(m);
    }
    counts.mirrorGrooveSurfaces += any;
    counts.glossySurfaces += rough;
  }
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.grooveSurface >= 0) continue;
    bool any = mirror(mesh.material) || (mesh.material < 0 && isMirror(scene.defaultMaterial));
    bool rough = glossy(mesh.material);
    for (int32_t m : mesh.triangleMaterials) {
      any = any || mirror(m);
      rough = rough || glossy(m);
    }
    counts.mirrorMeshes += any;
    counts.glossySurfaces += rough;
  }
  for (size_t i = 0; i < scene.materials.size(); ++i)
    counts.transmissiveMaterials +=
        scene.materials[i].opacity < 1 &&
        !(i < scene.materialInputs.size() && scene.materialInputs[i].opacityThreshold > 0);
  planIndirect(plan, settings, counts);
}

void restrictOptics(std::vector<FacetOptics>& optics, const EffectPlan& plan) {
  for (FacetOptics& o : optics) {
    if (!plan.enabled(Effect::Transmission)) o.transmit = 0;
    if (!plan.enabled(Effect::GlossyIndirect)) o.glossy = false;
  }
}

}  // namespace furrow
