// Parallel tiled rendering of a Scene: primary rays, footprints, shading.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "grooves/effects.h"
#include "scene/scene.h"

namespace furrow {

struct RenderSettings {
  int width = 512, height = 512;
  int spp = 1;          // 1 = the pixel centre, footprint = the whole pixel
  bool jitter = false;  // jitter samples in their strata (point-sampling methods)
  uint64_t seed = 0;
  int threads = 0;      // 0 = all cores
  bool progress = false;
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
};

struct RenderCounters {
  uint64_t primaryRays = 0;
  uint64_t hits = 0;
  uint64_t shadowRays = 0;
  uint64_t refinedPixels = 0;  // adaptive: pixels re-sampled at full spp
  uint64_t edgePixels = 0;     // coverage edges re-sampled with edgeSpp
};

struct RenderResult {
  int width = 0, height = 0;
  std::vector<float> rgba;  // linear, row-major from the top-left pixel
  RenderCounters counters;
  GrooveCounters grooveCounters;
  EffectPlan effects;
  double renderSeconds = 0;  // scene build (BVH) to finished image
  size_t sceneBytes = 0, bvhBytes = 0, grooveBytes = 0, textureBytes = 0;
  int threads = 0;
};

RenderResult render(const Scene& scene, const RenderSettings& settings);

}  // namespace furrow
