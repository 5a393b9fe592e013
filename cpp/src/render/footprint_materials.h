// The materials of one grooved footprint, each evaluated once: the base
// (ground facet) material and every groove facet's go through
// sampleMaterial at the footprint's texture coordinates and derivatives
// (a facet's point has the texture coordinates of the UV point it lies
// over, as the geometry method's triangles do; docs/grooves.md).
// Per-thread scratch: storage grows to the scene's material count once,
// then a new footprint only advances a stamp.
#pragma once
#include <cstdint>
#include <vector>

#include "render/material_eval.h"

namespace furrow {

class FootprintMaterials {
 public:
  // Forgets the previous footprint's materials; si must outlive the lookups.
  void begin(const Scene& scene, const SurfaceInteraction& si);
  // material: a core material id, or -1 for the default material.
  const MaterialSample& get(int material);

 private:
  const Scene* scene_ = nullptr;
  const SurfaceInteraction* si_ = nullptr;
  std::vector<MaterialSample> samples_;  // [material + 1]
  std::vector<uint32_t> stamps_;         // the footprint each sample belongs to
  uint32_t stamp_ = 0;
};

}  // namespace furrow
