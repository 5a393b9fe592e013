// The materials of one grooved footprint: the base (ground facet) material
// and every groove facet's go through sampleMaterial with the footprint's
// derivatives, a constant one once per footprint, a textured one where each
// facet is seen (a facet's point has the texture coordinates of the UV
// point it lies over, as the geometry method's triangles do;
// docs/grooves.md).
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
  // The material of a facet seen at texture coordinates `uv` (where the view
  // meets it, not the footprint's centre): one that reads any input is
  // looked up there, into `moved`, with the footprint's derivatives; any
  // other is get(material).
  const MaterialSample& at(int material, const Vec2d& uv, MaterialSample& moved);
  // Whether `material` reads inputs (textures, primvars): only then does
  // where a facet is seen change what it looks like.
  bool varies(int material) const;

 private:
  const Scene* scene_ = nullptr;
  const SurfaceInteraction* si_ = nullptr;
  std::vector<MaterialSample> samples_;  // [material + 1]
  std::vector<uint32_t> stamps_;         // the footprint each sample belongs to
  uint32_t stamp_ = 0;
};

}  // namespace furrow
