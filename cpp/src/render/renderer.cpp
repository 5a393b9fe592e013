#include "render/renderer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/rng.h"
#include "render/differentials.h"
#include "render/direct_lighting.h"
#include "render/embree_ray.h"
#include "grooves/effect_plan.h"
#include "render/grooved_shading.h"
#include "render/hit.h"
#include "render/integrator.h"
#include "render/light_reach.h"
#include "render/material_eval.h"
#include "render/notch_hit.h"
#include "render/progress.h"
#include "render/sampler.h"

namespace furrow {
namespace {

constexpr int kTile = 16;

// A rectangle of pixels [x0, x1) x [y0, y1) and the row-major index of a
// pixel in a buffer covering exactly it.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  size_t count() const { return size_t(width()) * size_t(height()); }
  size_t index(int x, int y) const { return size_t(y - y0) * size_t(width()) + size_t(x - x0); }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

PixelRect regionOf(const RenderSettings& s) {
  if (s.regionX1 > s.regionX0 && s.regionY1 > s.regionY0)
    return {s.regionX0, s.regionY0, s.regionX1, s.regionY1};
  return {0, 0, s.width, s.height};
}

struct TileContext {
  const Scene& scene;
  const Accel& accel;
  RTCScene rtc;
  const RenderSettings& settings;
  const Integrator& integrator;
  PixelSampler sampler;       // the full spp
  PixelSampler firstPass;     // adaptive: the first, coarse pass
  PixelSampler edgeSampler;   // coverage edges at spp 1
  EffectPlan plan;
  PixelRect region;           // the pixels rendered (the output buffers)
  PixelRect apron;            // region + edgeReach pixels (in the image): centres for edges
  int edgeReach;              // neighbours compared for coverage edges, in pixels
  // Per mesh: every triangle in one plane, so that its outline is its UV
  // border, which a grooved footprint integrates (GrooveScratch::offSurface).
  const std::vector<char>& planar;
};

// Whether every vertex the mesh uses lies in the plane of its first three
// (to 1e-9 of the mesh's extent): its silhouette from any view is then its
// border. A subdivision surface's limit lies in its cage's plane (the
// subdivision rules are affine combinations).
bool isPlanar(const Mesh& m) {
  if (m.indices.size() < 3) return false;
  const auto point = [&](uint32_t i) {
    return Vec3d{m.points[3 * size_t(i)], m.points[3 * size_t(i) + 1], m.points[3 * size_t(i) + 2]};
  };
  const Vec3d a = point(m.indices[0]);
  const Vec3d n = cross(point(m.indices[1]) - a, point(m.indices[2]) - a);
  double extent = 0;
  for (size_t i = 0; i + 2 < m.points.size(); i += 3)
    extent = std::max({extent, std::abs(m.points[i] - a.x), std::abs(m.points[i + 1] - a.y),
                       std::abs(m.points[i + 2] - a.z)});
  const double len = length(n);
  if (!(len > 0) || !(extent > 0)) return false;
  const Vec3d u = n / len;
  for (uint32_t i : m.indices)
    if (std::abs(dot(point(i) - a, u)) > 1e-9 * extent) return false;
  return true;
}

constexpr int kMiss = -1;

// What the edge pass compares between neighbouring pixel centres: the
// geometry met (geometryKey, kMiss for the background) and, on a grooved
// surface, which delta lights reach it (sampleLights' deltaMask): the
// footprint integrates the grooves' own shadows exactly, but a hard shadow
// cast on it by other geometry is one ray per pixel, whose edge would alias.
using CentreKey = uint64_t;
CentreKey centreKey(int geom, uint32_t deltaMask) {
  return geom == kMiss ? 0 : (uint64_t(uint32_t(geom) + 1) << 32) | deltaMask;
}

// Per-thread working memory: grown by the first footprints, then reused by
// every sample of every tile the thread renders (no allocation per sample).
using TileScratch = IntegratorScratch;

// What the coverage-edge pass compares between neighbours: the mesh and the
// instance placing it (instances of one prototype are different surfaces).
int geometryKey(const RTCHit& hit) {
  if (hit.instID[0] == RTC_INVALID_GEOMETRY_ID) return int(hit.geomID);
  return int(((uint64_t(hit.instID[0]) + 1) * 0x9E3779B1ull + hit.geomID) & 0x7FFFFFFF);
}

// The primary ray through screen position (sx, sy) in pixels and lens point
// `lens`, with a footprint of half-axes h pixels; false (geom = kMiss) for
// the background. `ray` is the camera ray either way.
bool primaryHit(const TileContext& tc, double sx, double sy, const Vec2d& h, const Vec2d& lens,
                RenderCounters& c, SurfaceInteraction& si, int& geom, RayDifferential& rd) {
  const Scene& scene = tc.scene;
  const double W = tc.settings.width, H = tc.settings.height;
  Ray& ray = rd.ray;
  ray = scene.camera.generate(sx / W, sy / H, lens);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = toEmbree(ray);
  ++c.primaryRays;
  rtcIntersect1(tc.rtc, &ctx, &rh);  // cut-outs are skipped by Embree's filter (scene.cpp)
  // Below a grooved mesh's edge before anything else: into its notches,
  // seen through the footprint where the ray crossed the surface's plane.
  Vec3d crossing;
  bool notch = false;
  if (const RTCScene skirts = tc.accel.skirts()) {
    RTCRayHit sk = toEmbree(ray);
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) sk.ray.tfar = rh.ray.tfar;
    rtcIntersect1(skirts, &ctx, &sk);
    notch = sk.hit.geomID != RTC_INVALID_GEOMETRY_ID &&
            notchHit(tc.accel, tc.rtc, ray, sk, rh, crossing);
    if (notch) ++c.notchHits;
  }
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    geom = kMiss;
    return false;
  }
  si = makeInteraction(scene, tc.accel, rh, ray.dir);
  if (notch) moveInPlane(si, crossing);
  geom = geometryKey(rh.hit);
  ++c.hits;
  rd.rx = scene.camera.generate((sx + h.x) / W, sy / H, lens);
  rd.ry = scene.camera.generate(sx / W, (sy + h.y) / H, lens);
  computeDifferentials(si, rd.rx, rd.ry);
  return true;
}

// Radiance of one pixel sample at screen position (sx, sy) in pixels; geom:
// the geometry it meets, kMiss for the background; cover: how much of the
// sample's footprint it covers (1 - the part of a grooved footprint past
// its surface's UV border, which the radiance has as the scene behind);
// border: that part is more than rounding, on a planar surface.
Rgb traceSample(const TileContext& tc, const PixelSampler& sampler, int i, double sx, double sy,
                Rng& lightRng, TileScratch& ts, int& geom, double& cover, bool& border) {
  RenderCounters& c = ts.counters;
  const Scene& scene = tc.scene;
  // One lens point per sample, shared by its differential rays.
  const Vec2d lens = scene.camera.lensRadius > 0 ? Vec2d{lightRng.uniform(), lightRng.uniform()}
                                                 : Vec2d{0.5, 0.5};
  SurfaceInteraction si;
  RayDifferential ray;
  cover = 0;
  border = false;
  if (!primaryHit(tc, sx, sy, sampler.footprintHalfAxes(i), lens, c, si, geom, ray))
    return background(scene, ray.ray.dir);
  ray.filter = sampler.footprintFilter();
  const Rgb L = tc.integrator.shade(si, ray, 0, lightRng, ts);
  cover = 1;
  if (scene.meshes[size_t(si.mesh)].grooveSurface >= 0 && si.hasUV) {
    const double off = ts.grooves.front().offSurface;  // the camera footprint's (depth 0)
    cover = 1 - off;
    // (A share of rounding size is no border: the pixel keeps its strata.)
    border = off > 1e-6 && tc.planar[size_t(si.mesh)];
  }
  return L;
}

// Polled per pixel row: a row of a tile is well under a millisecond of work.
bool cancelled(const RenderSettings& s) {
  return s.cancel && s.cancel->load(std::memory_order_relaxed);
}

struct PixelValue {
  Rgb sum;
  double covered = 0;
  bool border = false;  // the first sample's footprint reached a planar surface's UV border
  float minLum = INFINITY, maxLum = 0;
  CentreKey first = 0;  // what the first sample met (the centre at spp 1): centreKey
};

// All samples of one sampler in one pixel, each weighing 1 / count (the
// sampler draws them from the pixel filter).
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
    double cover;
    bool border;
    const Rgb L = traceSample(tc, sampler, i, x + o.x, y + o.y, lightRng, ts, geom, cover, border);
    const bool hit = geom != kMiss;
    if (i == 0) {
      v.first = centreKey(geom, ts.deltaMask);
      v.border = border;
    }
    const float lum = 0.2126f * L.x + 0.7152f * L.y + 0.0722f * L.z;
    v.sum += L;
    v.covered += cover;
    v.minLum = std::min(v.minLum, hit ? lum : -1.0f);  // coverage edges count as contrast
    v.maxLum = std::max(v.maxLum, lum);
  }
  return v;
}

void writePixel(const PixelRect& region, int x, int y, const PixelValue& v, int count,
                float* rgba) {
  const float inv = 1.0f / float(count);
  float* px = rgba + region.index(x, y) * 4;
  px[0] = v.sum.x * inv;
  px[1] = v.sum.y * inv;
  px[2] = v.sum.z * inv;
  px[3] = float(v.covered) * inv;
}

// Coverage-edge antialiasing of one tile rendered at spp 1, once every
// pixel's centre key is known (`centres`, over tc.apron): a pixel that
// meets other geometry, or is reached by other delta lights, than one of
// its neighbours within tc.edgeReach (the 8 neighbours for a filter of
// radius <= 1 pixel: an edge inside the support lies between two centres at
// most that far apart) is re-sampled with the edge sampler. The decision
// depends on the pixel grid only, never on the tiling or the threads.
// A pixel whose first sample's footprint reached a planar grooved surface's
// UV border (`borders`, over tc.region) has the border integrated exactly:
// the part of the footprint past it is the scene behind, its coverage
// 1 - that part. When every neighbour met that surface too or nothing,
// there is no other edge to refine and the first pass stands.
void refineCoverageEdges(const TileContext& tc, const std::vector<CentreKey>& centres,
                         const std::vector<char>& borders, int x0, int x1, int y0, int y1,
                         float* rgba, TileScratch& ts) {
  const RenderSettings& s = tc.settings;
  auto at = [&](int x, int y) { return centres[tc.apron.index(x, y)]; };
  for (int y = y0; y < y1 && !cancelled(s); ++y)
    for (int x = x0; x < x1; ++x) {
      bool edge = false, otherThanNothing = false;
      const int r = tc.edgeReach;
      const CentreKey own = at(x, y);
      for (int ny = std::max(0, y - r); ny <= std::min(s.height - 1, y + r); ++ny)
        for (int nx = std::max(0, x - r); nx <= std::min(s.width - 1, x + r); ++nx) {
          const CentreKey k = at(nx, ny);
          edge = edge || k != own;
          otherThanNothing = otherThanNothing || (k != own && k != centreKey(kMiss, 0));
        }
      if (!edge) continue;
      if (borders[tc.region.index(x, y)] && !otherThanNothing) {
        ++ts.counters.borderPixels;
        continue;
      }
      writePixel(tc.region, x, y, samplePixel(tc, tc.edgeSampler, x, y, ts),
                 tc.edgeSampler.count(), rgba);
      ++ts.counters.edgePixels;
    }
}

// centres: when not empty, receives each pixel's first-sample centre key
// (over tc.apron), and borders whether it reached a UV border (over tc.region).
void renderTile(const TileContext& tc, int x0, int x1, int y0, int y1, float* rgba,
                std::vector<CentreKey>& centres, std::vector<char>& borders, TileScratch& ts) {
  const RenderSettings& s = tc.settings;
  for (int y = y0; y < y1 && !cancelled(s); ++y)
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
      writePixel(tc.region, x, y, v, used->count(), rgba);
      if (!centres.empty()) {
        centres[tc.apron.index(x, y)] = v.first;
        borders[tc.region.index(x, y)] = v.border;
      }
    }
}

// The AOVs of one tile (AovBuffers): the centre ray of each pixel with the
// whole pixel as its footprint, so groove coverage is the kernel's exact
// integral over the pixel. No lights are sampled: nothing here is shaded.
void renderAovTile(const TileContext& tc, int x0, int x1, int y0, int y1, AovBuffers& a,
                   TileScratch& ts) {
  const Scene& scene = tc.scene;
  const Vec3d eye = scene.camera.camToWorld.point({0.0, 0.0, 0.0});
  const Vec3d axis = normalize(scene.camera.camToWorld.vector({0.0, 0.0, -1.0}));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      SurfaceInteraction si;
      int geom = kMiss;
      RayDifferential ray;
      if (!primaryHit(tc, x + 0.5, y + 0.5, {0.5, 0.5}, {0.5, 0.5}, ts.counters, si, geom, ray))
        continue;
      const size_t i = tc.region.index(x, y);
      a.depth[i] = float(dot(si.p - eye, axis));
      a.normal[i * 3] = float(si.ns.x);
      a.normal[i * 3 + 1] = float(si.ns.y);
      a.normal[i * 3 + 2] = float(si.ns.z);
      a.st[i * 2] = float(si.uv.x);
      a.st[i * 2 + 1] = float(si.uv.y);
      a.primId[i] = float(si.mesh);
      const Mesh& mesh = scene.meshes[size_t(si.mesh)];
      if (mesh.grooveSurface < 0 || !si.hasUV) continue;
      const GrooveAov g = grooveAov(scene.grooveSurfaces[size_t(mesh.grooveSurface)],
                                    tc.integrator.grooveSettings(), tc.plan, si,
                                    ts.grooves.front(), ts.grooveCounters);
      a.grooveCoverage[i] = float(g.coverage);
      a.grooveFacet[i] = float(g.facet);
      a.grooveId[i] = float(g.path);
    }
}

long tileCount(const PixelRect& r) {
  return long((r.width() + kTile - 1) / kTile) * long((r.height() + kTile - 1) / kTile);
}

// Calls tile(x0, x1, y0, y1, scratch) for every tile of the region, in
// parallel, until the render is cancelled.
template <class Tile>
void forEachTile(const PixelRect& g, const RenderSettings& s,
                 tbb::enumerable_thread_specific<TileScratch>& scratch, Tile&& tile) {
  const int tilesX = (g.width() + kTile - 1) / kTile, tilesY = (g.height() + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range2d<int>(0, tilesY, 1, 0, tilesX, 1),
                    [&](const tbb::blocked_range2d<int>& r) {
                      for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty)
                        for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
                          if (cancelled(s)) return;
                          tile(g.x0 + tx * kTile, std::min(g.x1, g.x0 + (tx + 1) * kTile),
                               g.y0 + ty * kTile, std::min(g.y1, g.y0 + (ty + 1) * kTile),
                               scratch.local());
                        }
                    });
}

// The centre keys of the apron pixels outside the region: what the first
// pass found for the region's own (spp 1: sample 0 is the centre), the
// delta lights' shadow rays being the same rays as the shading's.
void apronCentres(const TileContext& tc, std::vector<CentreKey>& centres, TileScratch& ts) {
  const PixelRect& a = tc.apron;
  for (int y = a.y0; y < a.y1; ++y)
    for (int x = a.x0; x < a.x1; ++x) {
      if (tc.region.contains(x, y)) continue;
      SurfaceInteraction si;
      int geom = kMiss;
      RayDifferential ray;
      const bool hit =
          primaryHit(tc, x + 0.5, y + 0.5, {0.5, 0.5}, {0.5, 0.5}, ts.counters, si, geom, ray);
      const bool grooved =
          hit && tc.scene.meshes[size_t(si.mesh)].grooveSurface >= 0 && si.hasUV;
      centres[a.index(x, y)] = centreKey(
          geom, grooved ? deltaLightMask(tc.scene, tc.rtc, si, ts.counters.shadowRays) : 0);
    }
}

}  // namespace

RenderResult render(const Scene& scene, const RenderSettings& settings) {
  const PixelRect region = regionOf(settings);
  const int reach = std::max(1, int(std::ceil(settings.filter.radius)));
  const PixelRect apron{std::max(0, region.x0 - reach), std::max(0, region.y0 - reach),
                        std::min(settings.width, region.x1 + reach),
                        std::min(settings.height, region.y1 + reach)};
  RenderResult out;
  out.width = region.width();
  out.height = region.height();
  out.rgba.assign(region.count() * 4, 0.0f);
  const int threads = settings.threads > 0 ? settings.threads
                                           : tbb::this_task_arena::max_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  out.threads = threads;

  const auto t0 = std::chrono::steady_clock::now();
  Accel accel(scene);
  const size_t lightCount = scene.lightCount();
  GrooveSettings grooveSettings = scene.grooveSettings;
  grooveSettings.optics = materialOptics(scene);
  EffectPlan plan = planEffects(scene.grooveSurfaces, lightCount, scene.grooveSettings,
                                lightsReachingGroovedSurfaces(scene));
  planIndirect(plan, scene, grooveSettings);
  restrictOptics(grooveSettings.optics, plan);
  const Integrator integrator(scene, accel, plan, grooveSettings);
  std::vector<char> planar(scene.meshes.size(), 0);
  for (size_t m = 0; m < scene.meshes.size(); ++m)
    planar[m] = scene.meshes[m].grooveSurface >= 0 && isPlanar(scene.meshes[m]);
  TileContext tc{scene, accel, accel.handle(), settings, integrator,
                 PixelSampler(settings.spp, settings.jitter, settings.filter),
                 PixelSampler(std::min(settings.spp, 4), settings.jitter, settings.filter),
                 PixelSampler(std::max(1, settings.edgeSpp), settings.jitter, settings.filter),
                 plan,
                 region,
                 apron,
                 reach,
                 planar};
  const bool edges = settings.spp == 1 && !settings.adaptive && tc.edgeSampler.count() > 1;
  const long tiles = tileCount(region);
  Progress progress(settings.progress, settings.alfProgress, edges ? 2 * tiles : tiles);
  tbb::enumerable_thread_specific<TileScratch> scratch(
      [&] { return TileScratch(lightCount, grooveSettings.maxDepth); });
  std::vector<CentreKey> centres(edges ? apron.count() : 0, 0);
  std::vector<char> borders(edges ? region.count() : 0, 0);
  forEachTile(region, settings, scratch, [&](int x0, int x1, int y0, int y1, TileScratch& ts) {
    renderTile(tc, x0, x1, y0, y1, out.rgba.data(), centres, borders, ts);
    progress.tick();
  });
  if (edges && !cancelled(settings)) {  // a second pass: edges need the neighbours' centres, across tiles
    apronCentres(tc, centres, scratch.local());
    forEachTile(region, settings, scratch, [&](int x0, int x1, int y0, int y1, TileScratch& ts) {
      refineCoverageEdges(tc, centres, borders, x0, x1, y0, y1, out.rgba.data(), ts);
      progress.tick();
    });
  }
  if (settings.aovs && !cancelled(settings)) {
    const size_t n = region.count();
    AovBuffers& a = out.aovs;
    a.depth.assign(n, INFINITY);
    a.normal.assign(n * 3, 0.0f);
    a.st.assign(n * 2, 0.0f);
    a.primId.assign(n, -1.0f);
    a.grooveCoverage.assign(n, 0.0f);
    a.grooveFacet.assign(n, -1.0f);
    a.grooveId.assign(n, -1.0f);
    forEachTile(region, settings, scratch, [&](int x0, int x1, int y0, int y1, TileScratch& ts) {
      renderAovTile(tc, x0, x1, y0, y1, a, ts);
    });
  }
  out.cancelled = cancelled(settings);
  out.renderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Sums of per-thread counters: the same totals whatever the scheduling.
  scratch.combine_each([&](const TileScratch& ts) {
    out.counters.primaryRays += ts.counters.primaryRays;
    out.counters.hits += ts.counters.hits;
    out.counters.shadowRays += ts.counters.shadowRays;
    out.counters.sceneRays += ts.counters.sceneRays;
    out.counters.escapesSampled += ts.counters.escapesSampled;
    out.counters.refinedPixels += ts.counters.refinedPixels;
    out.counters.edgePixels += ts.counters.edgePixels;
    out.counters.borderPixels += ts.counters.borderPixels;
    out.counters.notchHits += ts.counters.notchHits;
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
