// Parallel tiled rendering of a Scene: primary rays, footprints, shading.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/pixel_filter.h"
#include "grooves/effects.h"
#include "scene/scene.h"

namespace furrow {

struct RenderSettings {
  int width = 512, height = 512;
  int spp = 1;          // 1 = the pixel centre, footprint = the whole pixel
  bool jitter = false;  // jitter samples in their strata (point-sampling methods)
  uint64_t seed = 0;
  int threads = 0;      // 0 = all cores
  bool progress = false;     // a progress bar on stderr
  bool alfProgress = false;  // "ALF_PROGRESS n%" lines on stderr instead
  // Adaptive supersampling (the paper's geometry baseline): a first pass of
  // min(spp, 4) samples; pixels whose sample luminances differ by more than
  // `adaptiveContrast` ((max - min) / (max + min)) are re-sampled with spp.
  bool adaptive = false;
  double adaptiveContrast = 0.05;
  // Coverage-edge antialiasing at spp = 1: a pixel whose centre ray meets a
  // different mesh (or the background) than one of its 8 neighbours' is
  // re-sampled with edgeSpp strata (1 = off). The per-footprint methods
  // integrate a pixel only over the surface its centre hits; at silhouettes
  // the pixel's coverage is fractional and needs samples.
  int edgeSpp = 16;
  // The pixel reconstruction filter (sampler.h); the unit box by default.
  PixelFilter filter;
  // Set (from a signal handler's thread) to stop early: tiles not yet
  // started are skipped and the result is marked cancelled. Polled once per
  // tile, i.e. every few milliseconds of work per thread.
  const std::atomic<bool>* cancel = nullptr;
  // Fill RenderResult::aovs (a separate pass; the beauty is unchanged).
  bool aovs = false;
  // The pixels to render, [x0, x1) x [y0, y1) of the width x height image
  // (a product's data window, a farm bucket); empty = the whole image. Each
  // pixel is bit-identical to the whole image's: rays, random streams and
  // coverage edges depend on the full image's pixel grid only.
  int regionX0 = 0, regionY0 = 0, regionX1 = 0, regionY1 = 0;
};

// Per-pixel data for render products' AOVs, from one ray through each pixel
// centre whose footprint is the whole pixel: unfiltered (ids and coverage
// must never be averaged across surfaces), whatever --spp the beauty uses.
// Row-major from the region's top-left pixel; background pixels keep the
// defaults.
struct AovBuffers {
  std::vector<float> depth;           // along the camera's view axis, world units; +inf
  std::vector<float> normal;          // 3 per pixel: world shading normal, facing the camera
  std::vector<float> st;              // 2 per pixel: texture coordinates
  std::vector<float> primId;          // mesh index (scene order); -1
  std::vector<float> grooveCoverage;  // sum of the groove facets' visible ratios; 0
  std::vector<float> grooveFacet;     // profile facet with the largest visible ratio; -1
  std::vector<float> grooveId;        // path nearest the pixel centre (surface's index); -1
};

struct RenderCounters {
  uint64_t primaryRays = 0;
  uint64_t hits = 0;
  uint64_t shadowRays = 0;
  uint64_t sceneRays = 0;      // section 6.2 and mirror reflections: secondary rays traced
  uint64_t escapesSampled = 0; // below the camera level: one escape chosen for the lightest ones
  uint64_t refinedPixels = 0;  // adaptive: pixels re-sampled at full spp
  uint64_t edgePixels = 0;     // coverage edges re-sampled with edgeSpp
  // Coverage edges kept from the first pass: a planar grooved surface's own
  // UV border against nothing, which the footprint integrates exactly.
  uint64_t borderPixels = 0;
  // Camera rays that passed below a grooved mesh's edge into its notches
  // (render/notch_hit.h).
  uint64_t notchHits = 0;
};

struct RenderResult {
  int width = 0, height = 0;  // of the region rendered
  std::vector<float> rgba;  // linear, row-major from the region's top-left pixel
  RenderCounters counters;
  GrooveCounters grooveCounters;
  EffectPlan effects;
  double renderSeconds = 0;  // scene build (BVH) to finished image
  size_t sceneBytes = 0, bvhBytes = 0, grooveBytes = 0, textureBytes = 0;
  int threads = 0;
  bool cancelled = false;  // settings.cancel was set: the image is incomplete
  AovBuffers aovs;  // empty unless RenderSettings::aovs
};

RenderResult render(const Scene& scene, const RenderSettings& settings);

}  // namespace furrow
