#include "render/renderer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <memory>

#include "core/rng.h"
#include "render/differentials.h"
#include "render/direct_lighting.h"
#include "render/hit.h"
#include "render/progress.h"
#include "render/sampler.h"

namespace furrow {
namespace {

constexpr int kTile = 16;

RTCRayHit toEmbree(const Ray& r) {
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

struct TileContext {
  const Scene& scene;
  RTCScene rtc;
  const RenderSettings& settings;
  PixelSampler sampler;
};

// Radiance and coverage of one pixel sample at screen position (sx, sy) in pixels.
Rgb traceSample(const TileContext& tc, double sx, double sy, LightSample* lights,
                RenderCounters& c, bool& hit) {
  const Scene& scene = tc.scene;
  const double W = tc.settings.width, H = tc.settings.height;
  const double h = tc.sampler.footprintHalfWidth();
  const Ray ray = scene.camera.generate(sx / W, sy / H);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = toEmbree(ray);
  ++c.primaryRays;
  rtcIntersect1(tc.rtc, &ctx, &rh);
  hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  if (!hit) return {};
  ++c.hits;
  SurfaceInteraction si = makeInteraction(scene, rh, ray.dir);
  computeDifferentials(si, scene.camera.generate((sx + h) / W, sy / H),
                       scene.camera.generate(sx / W, (sy + h) / H));
  const PreviewSurface& mat = scene.material(scene.meshes[size_t(si.mesh)].material);
  const int n = sampleLights(scene, tc.rtc, si, lights, c.shadowRays);
  return shadePlain(mat, si, lights, n);
}

void renderTile(const TileContext& tc, int x0, int x1, int y0, int y1, float* rgba,
                RenderCounters& c) {
  const RenderSettings& s = tc.settings;
  // One scratch buffer per tile: no allocation per sample.
  std::unique_ptr<LightSample[]> lights(
      new LightSample[tc.scene.distantLights.size() + tc.scene.pointLights.size() + 1]);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      Rng rng(s.seed, uint64_t(y) * uint64_t(s.width) + uint64_t(x));
      Rgb sum;
      int covered = 0;
      for (int i = 0; i < tc.sampler.count(); ++i) {
        const Vec2d o = tc.sampler.offset(i, rng);
        bool hit = false;
        sum += traceSample(tc, x + o.x, y + o.y, lights.get(), c, hit);
        covered += hit;
      }
      const float inv = 1.0f / float(tc.sampler.count());
      float* px = rgba + (size_t(y) * size_t(s.width) + size_t(x)) * 4;
      px[0] = sum.x * inv;
      px[1] = sum.y * inv;
      px[2] = sum.z * inv;
      px[3] = float(covered) * inv;
    }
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
  TileContext tc{scene, accel.handle(), settings, PixelSampler(settings.spp)};
  const int tilesX = (settings.width + kTile - 1) / kTile;
  const int tilesY = (settings.height + kTile - 1) / kTile;
  Progress progress(settings.progress, long(tilesX) * tilesY);
  std::atomic<uint64_t> primary{0}, hits{0}, shadow{0};
  tbb::parallel_for(tbb::blocked_range2d<int>(0, tilesY, 1, 0, tilesX, 1),
                    [&](const tbb::blocked_range2d<int>& r) {
                      for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty)
                        for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
                          RenderCounters c;
                          renderTile(tc, tx * kTile, std::min(settings.width, (tx + 1) * kTile),
                                     ty * kTile, std::min(settings.height, (ty + 1) * kTile),
                                     out.rgba.data(), c);
                          primary += c.primaryRays;
                          hits += c.hits;
                          shadow += c.shadowRays;
                          progress.tick();
                        }
                    });
  out.renderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.counters = {primary.load(), hits.load(), shadow.load()};
  out.sceneBytes = scene.memoryBytes();
  out.bvhBytes = accel.bvhBytes();
  return out;
}

}  // namespace furrow
