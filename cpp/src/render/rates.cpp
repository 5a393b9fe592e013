#include "render/rates.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <chrono>

#include "grooves/effect_plan.h"
#include "render/embree_ray.h"

namespace furrow {

double tracePrimaryRays(const Scene& scene, int width, int height, int threads, uint64_t& hits) {
  const int n = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(n));
  Accel accel(scene);
  const auto t0 = std::chrono::steady_clock::now();
  hits = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, height), uint64_t(0),
      [&](const tbb::blocked_range<int>& rows, uint64_t count) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (int y = rows.begin(); y < rows.end(); ++y)
          for (int x = 0; x < width; ++x) {
            RTCRayHit rh = toEmbree(scene.camera.generate((x + 0.5) / width, (y + 0.5) / height));
            rtcIntersect1(accel.handle(), &ctx, &rh);
            count += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
          }
        return count;
      },
      [](uint64_t a, uint64_t b) { return a + b; });
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double evaluateFootprints(const Scene& scene, int surface, const std::vector<GrooveQuery>& queries,
                          int threads, uint64_t& withGrooves, uint64_t& groovesFound,
                          bool warmUp) {
  const int n = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(n));
  const GrooveSurface& g = scene.grooveSurfaces.at(size_t(surface));
  const EffectPlan plan = planEffects(scene.grooveSurfaces, size_t(queries.empty() ? 0 : queries[0].lightCount),
                                      scene.grooveSettings);
  tbb::enumerable_thread_specific<GrooveScratch> scratch;
  struct Counts {
    uint64_t with = 0, grooves = 0;
  };
  auto pass = [&] {
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, queries.size(), 256), Counts{},
        [&](const tbb::blocked_range<size_t>& r, Counts c) {
          GrooveScratch& s = scratch.local();
          GrooveCounters counters;
          for (size_t i = r.begin(); i < r.end(); ++i)
            c.with += evaluateFootprint(g, scene.grooveSettings, plan, queries[i], s, counters);
          c.grooves += counters.grooves;
          return c;
        },
        [](Counts a, Counts b) { return Counts{a.with + b.with, a.grooves + b.grooves}; });
  };
  if (warmUp) pass();
  const auto t0 = std::chrono::steady_clock::now();
  const Counts c = pass();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  withGrooves = c.with;
  groovesFound = c.grooves;
  return seconds;
}

}  // namespace furrow
