// Rates for benchmarks: the raw Embree primary-ray rate (intersection only,
// no shading), the yardstick for the groove kernel's own footprint rate.
#pragma once
#include <vector>

#include "grooves/footprint_kernel.h"
#include "scene/scene.h"

namespace furrow {

// Traces one primary ray per pixel centre, in parallel tiles; returns the
// seconds spent tracing (BVH build excluded) and the hit count.
double tracePrimaryRays(const Scene& scene, int width, int height, int threads, uint64_t& hits);

// Evaluates the per-footprint kernel on every query (in parallel, scratch
// per thread); returns the seconds spent, the footprints that found
// grooves and the grooves 4.1 found over them. With warmUp the queries are
// evaluated once untimed first, so that every thread's scratch has grown
// and the timed pass allocates nothing (the kernel's scratch contract).
double evaluateFootprints(const Scene& scene, int surface, const std::vector<GrooveQuery>& queries,
                          int threads, uint64_t& withGrooves, uint64_t& groovesFound,
                          bool warmUp = false);

}  // namespace furrow
