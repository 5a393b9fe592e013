// The integrator (pbrt-v4's shape): the radiance a ray carries back from
// the surface it meets. Direct lighting at every hit; the groove kernel on
// grooved surfaces (sections 4-5, and 6.1 inside the grooves); specular
// chains through the scene for mirrors (roughness 0): the reflected ray of
// a plain mirror, and the scene rays of section 6.2 for the parts of a
// grooved footprint whose beams leave the surface. The geometry method's
// triangles take the plain path, so both methods trace the same bounces.
#pragma once
#include <embree3/rtcore.h>

#include <vector>

#include "core/rng.h"
#include "grooves/effects.h"
#include "grooves/footprint_kernel.h"
#include "render/footprint_materials.h"
#include "render/interaction.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace furrow {

// A ray and its two differential rays (one footprint half-axis in screen x
// and y), as pbrt-v4's RayDifferential: reflected with the ray, they give
// the footprint at the next hit.
struct RayDifferential {
  Ray ray, rx, ry;
  // The pixel filter weighing the footprint the differentials span (its
  // whole support, sampler.h); null: uniform. Reflected with the ray.
  const PixelFilter* filter = nullptr;
};

// Per-thread working memory, one level per bounce (a level's scratch is
// still in use while the rays it spawned are traced).
struct IntegratorScratch {
  std::vector<std::vector<LightSample>> lights;  // [depth]: a light and a BSDF sample per light
  std::vector<GrooveScratch> grooves;            // [depth]
  std::vector<FootprintMaterials> materials;     // [depth]: a grooved footprint's materials
  std::vector<std::vector<int32_t>> escapeOrder; // [depth]: the escapes a footprint traces
  RenderCounters counters;
  GrooveCounters grooveCounters;
  // The hard-shadow signature of the last camera hit shaded (sampleLights'
  // deltaMask): the coverage-edge pass compares it between neighbours.
  uint32_t deltaMask = 0;
  IntegratorScratch(size_t lightCount, int maxDepth);
};

class Integrator {
 public:
  Integrator(const Scene& scene, const Accel& accel, const EffectPlan& plan,
             const GrooveSettings& grooves);
  // The radiance leaving the hit si towards si.wo; `depth` specular bounces
  // led here (0: a camera ray). rng draws light and lens samples.
  Rgb shade(SurfaceInteraction& si, const RayDifferential& ray, int depth, Rng& rng,
            IntegratorScratch& ts) const;
  const GrooveSettings& grooveSettings() const { return grooves_; }
  RTCScene rtc() const { return rtc_; }

 private:
  // What a secondary ray sees: the lights before its hit (unless the ray
  // was sampled from a glossy lobe, whose light samples count them), then
  // the hit. `background`: where it misses, what a camera ray that misses
  // sees (a camera ray going on past a surface).
  Rgb trace(const RayDifferential& r, int depth, Rng& rng, IntegratorScratch& ts,
            bool seesLights, bool background = false) const;
  // The part of a grooved footprint that sees no facet (past the surface's
  // UV border, GrooveScratch::offSurface) sees the scene behind it: the ray
  // goes on past the surface as the one that met it would (a camera ray's
  // background where it misses, as the coverage-edge strata's misses).
  Rgb behind(const SurfaceInteraction& si, const RayDifferential& ray, const Vec2d& at,
             int depth, Rng& rng, IntegratorScratch& ts) const;
  // The mirror reflection of the footprint's ray about world normal n
  // (origin at si, differentials reflected with it), towards dir.
  RayDifferential reflected(const SurfaceInteraction& si, const RayDifferential& in,
                            const Vec3d& n, const Vec3d& dir) const;
  bool bounces(int depth) const;
  // What a plain specular surface of material m reflects and refracts
  // (mirror at roughness 0, glass at opacity < 1).
  Rgb specular(const SurfaceInteraction& si, const RayDifferential& ray, const PreviewSurface& m,
               int depth, Rng& rng, IntegratorScratch& ts) const;
  // Section 6.3 on a plain surface of glossy material m: the scene rays of
  // directions sampled from its lobe (groove:glossyDirections at a camera
  // hit, one deeper), each weighed f cos / pdf / n.
  Rgb glossy(const SurfaceInteraction& si, const RayDifferential& ray, const PreviewSurface& m,
             int depth, Rng& rng, IntegratorScratch& ts) const;

  const Scene& scene_;
  const Accel& accel_;
  RTCScene rtc_;
  const EffectPlan& plan_;
  const GrooveSettings& grooves_;
};

// Each core material's optics for section 6 (FacetOptics), and the counts
// that decide the indirect effects: grooved facets and plain meshes whose
// material is a mirror or glossy. restrictOptics drops from the optics what
// the plan turns off (transmission, glossy sampling).
std::vector<FacetOptics> materialOptics(const Scene& scene);
void planIndirect(EffectPlan& plan, const Scene& scene, const GrooveSettings& settings);
void restrictOptics(std::vector<FacetOptics>& optics, const EffectPlan& plan);

}  // namespace furrow
