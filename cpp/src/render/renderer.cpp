#include "render/renderer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>

#include "core/rng.h"
#include "render/differentials.h"
#include "render/direct_lighting.h"
#include "render/embree_ray.h"
#include "grooves/effect_plan.h"
#include "render/grooved_shading.h"
#include "render/hit.h"
#include "render/material_eval.h"
#include "render/progress.h"
#include "render/sampler.h"

namespace furrow {
namespace {

constexpr int kTile = 16;

struct TileContext {
  const Scene& scene;
  const Accel& accel;
  RTCScene rtc;
  const RenderSettings& settings;
  PixelSampler sampler;       // the full spp
  PixelSampler firstPass;     // adaptive: the first, coarse pass
  PixelSampler edgeSampler;   // coverage edges at spp 1
  EffectPlan plan;
};

constexpr int kMiss = -1;

// Per-thread working memory: grown by the first footprints, then reused by
// every sample of every tile the thread renders (no allocation per sample).
struct TileScratch {
  std::vector<LightSample> lights;
  GrooveScratch grooves;
  RenderCounters counters;
  GrooveCounters grooveCounters;
};

// What the coverage-edge pass compares between neighbours: the mesh and the
// instance placing it (instances of one prototype are different surfaces).
int geometryKey(const RTCHit& hit) {
  if (hit.instID[0] == RTC_INVALID_GEOMETRY_ID) return int(hit.geomID);
  return int(((uint64_t(hit.instID[0]) + 1) * 0x9E3779B1ull + hit.geomID) & 0x7FFFFFFF);
}

// Radiance of one pixel sample at screen position (sx, sy) in pixels; geom:
// the geometry it meets, kMiss for the background.
Rgb traceSample(const TileContext& tc, const PixelSampler& sampler, double sx, double sy,
                Rng& lightRng, TileScratch& ts, int& geom) {
  RenderCounters& c = ts.counters;
  const Scene& scene = tc.scene;
  const double W = tc.settings.width, H = tc.settings.height;
  const Vec2d h = sampler.footprintHalfAxes();
  // One lens point per sample, shared by its differential rays.
  const Vec2d lens = scene.camera.lensRadius > 0 ? Vec2d{lightRng.uniform(), lightRng.uniform()}
                                                 : Vec2d{0.5, 0.5};
  const Ray ray = scene.camera.generate(sx / W, sy / H, lens);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = toEmbree(ray);
  ++c.primaryRays;
  rtcIntersect1(tc.rtc, &ctx, &rh);  // cut-outs are skipped by Embree's filter (scene.cpp)
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    geom = kMiss;
    return background(scene, ray.dir);
  }
  SurfaceInteraction si = makeInteraction(scene, tc.accel, rh, ray.dir);
  geom = geometryKey(rh.hit);
  ++c.hits;
  computeDifferentials(si, scene.camera.generate((sx + h.x) / W, sy / H, lens),
                       scene.camera.generate(sx / W, (sy + h.y) / H, lens));
  const Mesh& mesh = scene.meshes[size_t(si.mesh)];
  if (mesh.grooveSurface >= 0 && si.hasUV) {
    const int n = sampleLights(scene, tc.rtc, si, lightRng, ts.lights.data(), c.shadowRays);
    return shadeGrooved(scene, scene.grooveSurfaces[size_t(mesh.grooveSurface)], tc.plan, si,
                        ts.lights.data(), n, ts.grooves, ts.grooveCounters);
  }
  // Textures first: a normal map bends the shading normal the lights see.
  const PreviewSurface m = evaluateMaterial(scene, mesh.materialOf(size_t(si.triangle)), si);
  const int n = sampleLightsMis(scene, tc.rtc, si, m, lightRng, ts.lights.data(), c.shadowRays);
  return shadePlain(m, si, ts.lights.data(), n);
}

struct PixelValue {
  Rgb sum;
  int covered = 0;
  float minLum = INFINITY, maxLum = 0;
  int firstGeom = kMiss;  // what the first sample met (the centre at spp 1)
};

// All samples of one sampler in one pixel (box filter).
PixelValue samplePixel(const TileContext& tc, const PixelSampler& sampler, int x, int y,
                       TileScratch& ts) {
  const uint64_t pixel = uint64_t(y) * uint64_t(tc.settings.width) + uint64_t(x);
  Rng rng(tc.settings.seed, pixel);
  // Light samples have their own stream: pixel positions do not depend on
  // how many lights the scene has.
  Rng lightRng(tc.settings.seed ^ 0x4c69676874ull, pixel);
  PixelValue v;
  for (int i = 0; i < sampler.count(); ++i) {
    const Vec2d o = sampler.offset(i, rng);
    int geom = kMiss;
    const Rgb L = traceSample(tc, sampler, x + o.x, y + o.y, lightRng, ts, geom);
    const bool hit = geom != kMiss;
    if (i == 0) v.firstGeom = geom;
    const float lum = 0.2126f * L.x + 0.7152f * L.y + 0.0722f * L.z;
    v.sum += L;
    v.covered += hit;
    v.minLum = std::min(v.minLum, hit ? lum : -1.0f);  // coverage edges count as contrast
    v.maxLum = std::max(v.maxLum, lum);
  }
  return v;
}

void writePixel(const RenderSettings& s, int x, int y, const PixelValue& v, int count,
                float* rgba) {
  const float inv = 1.0f / float(count);
  float* px = rgba + (size_t(y) * size_t(s.width) + size_t(x)) * 4;
  px[0] = v.sum.x * inv;
  px[1] = v.sum.y * inv;
  px[2] = v.sum.z * inv;
  px[3] = float(v.covered) * inv;
}

// Coverage-edge antialiasing of one tile rendered at spp 1, once every
// pixel's centre-ray geometry id is known (`centres`, the whole image): a
// pixel that meets other geometry than one of its 8 neighbours is
// re-sampled with the edge sampler. The decision depends on the pixel grid
// only, never on the tiling or the threads.
void refineCoverageEdges(const TileContext& tc, const std::vector<int>& centres, int x0, int x1,
                         int y0, int y1, float* rgba, TileScratch& ts) {
  const RenderSettings& s = tc.settings;
  auto at = [&](int x, int y) { return centres[size_t(y) * size_t(s.width) + size_t(x)]; };
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      bool edge = false;
      for (int ny = std::max(0, y - 1); ny <= std::min(s.height - 1, y + 1) && !edge; ++ny)
        for (int nx = std::max(0, x - 1); nx <= std::min(s.width - 1, x + 1) && !edge; ++nx)
          edge = at(nx, ny) != at(x, y);
      if (!edge) continue;
      writePixel(s, x, y, samplePixel(tc, tc.edgeSampler, x, y, ts), tc.edgeSampler.count(), rgba);
      ++ts.counters.edgePixels;
    }
}

// centres: when not empty, receives each pixel's first-sample geometry id.
void renderTile(const TileContext& tc, int x0, int x1, int y0, int y1, float* rgba,
                std::vector<int>& centres, TileScratch& ts) {
  const RenderSettings& s = tc.settings;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const PixelSampler* used = s.adaptive ? &tc.firstPass : &tc.sampler;
      PixelValue v = samplePixel(tc, *used, x, y, ts);
      if (s.adaptive && tc.sampler.count() > used->count()) {
        const double contrast = v.minLum < 0 ? 1.0
                                : (v.maxLum - v.minLum) / std::max(1e-12f, v.maxLum + v.minLum);
        if (contrast > s.adaptiveContrast) {
          used = &tc.sampler;
          v = samplePixel(tc, *used, x, y, ts);
          ++ts.counters.refinedPixels;
        }
      }
      writePixel(s, x, y, v, used->count(), rgba);
      if (!centres.empty()) centres[size_t(y) * size_t(s.width) + size_t(x)] = v.firstGeom;
    }
}

// Calls tile(x0, x1, y0, y1, scratch) for every tile, in parallel.
template <class Tile>
void forEachTile(const RenderSettings& s, tbb::enumerable_thread_specific<TileScratch>& scratch,
                 Tile&& tile) {
  const int tilesX = (s.width + kTile - 1) / kTile, tilesY = (s.height + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range2d<int>(0, tilesY, 1, 0, tilesX, 1),
                    [&](const tbb::blocked_range2d<int>& r) {
                      for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty)
                        for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx)
                          tile(tx * kTile, std::min(s.width, (tx + 1) * kTile), ty * kTile,
                               std::min(s.height, (ty + 1) * kTile), scratch.local());
                    });
}

}  // namespace

RenderResult render(const Scene& scene, const RenderSettings& settings) {
  RenderResult out;
  out.width = settings.width;
  out.height = settings.height;
  out.rgba.assign(size_t(settings.width) * size_t(settings.height) * 4, 0.0f);
  const int threads = settings.threads > 0 ? settings.threads
                                           : tbb::this_task_arena::max_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  out.threads = threads;

  const auto t0 = std::chrono::steady_clock::now();
  Accel accel(scene);
  const size_t lightCount = scene.lightCount();
  TileContext tc{scene, accel, accel.handle(), settings, PixelSampler(settings.spp, settings.jitter),
                 PixelSampler(std::min(settings.spp, 4), settings.jitter),
                 PixelSampler(std::max(1, settings.edgeSpp), settings.jitter),
                 planEffects(scene.grooveSurfaces, lightCount, scene.grooveSettings)};
  const bool edges = settings.spp == 1 && !settings.adaptive && tc.edgeSampler.count() > 1;
  const long tiles = long((settings.width + kTile - 1) / kTile) *
                     long((settings.height + kTile - 1) / kTile);
  Progress progress(settings.progress, edges ? 2 * tiles : tiles);
  tbb::enumerable_thread_specific<TileScratch> scratch([lightCount] {
    TileScratch ts;
    ts.lights.resize(2 * lightCount + 1);  // a light and a BSDF sample per light
    return ts;
  });
  std::vector<int> centres(edges ? size_t(settings.width) * size_t(settings.height) : 0, kMiss);
  forEachTile(settings, scratch, [&](int x0, int x1, int y0, int y1, TileScratch& ts) {
    renderTile(tc, x0, x1, y0, y1, out.rgba.data(), centres, ts);
    progress.tick();
  });
  if (edges)  // a second pass: edges need the neighbours' centres, across tiles
    forEachTile(settings, scratch, [&](int x0, int x1, int y0, int y1, TileScratch& ts) {
      refineCoverageEdges(tc, centres, x0, x1, y0, y1, out.rgba.data(), ts);
      progress.tick();
    });
  out.renderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Sums of per-thread counters: the same totals whatever the scheduling.
  scratch.combine_each([&](const TileScratch& ts) {
    out.counters.primaryRays += ts.counters.primaryRays;
    out.counters.hits += ts.counters.hits;
    out.counters.shadowRays += ts.counters.shadowRays;
    out.counters.refinedPixels += ts.counters.refinedPixels;
    out.counters.edgePixels += ts.counters.edgePixels;
    out.grooveCounters.add(ts.grooveCounters);
  });
  out.effects = tc.plan;
  out.sceneBytes = scene.memoryBytes();
  out.grooveBytes = scene.grooveBytes();
  out.bvhBytes = accel.bvhBytes();
  out.textureBytes = scene.textures ? scene.textures->memoryBytes() : 0;
  return out;
}

}  // namespace furrow
