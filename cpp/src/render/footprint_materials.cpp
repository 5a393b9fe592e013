#include "render/footprint_materials.h"

#include <algorithm>

namespace furrow {

void FootprintMaterials::begin(const Scene& scene, const SurfaceInteraction& si) {
  scene_ = &scene;
  si_ = &si;
  const size_t slots = scene.materials.size() + 1;
  if (samples_.size() < slots) {
    samples_.resize(slots);
    stamps_.resize(slots, 0);
  }
  if (++stamp_ == 0) {  // wrapped: no stale stamp may match the new footprint
    std::fill(stamps_.begin(), stamps_.end(), 0u);
    stamp_ = 1;
  }
}

const MaterialSample& FootprintMaterials::get(int material) {
  // Ids outside the scene's materials are the default material (Scene::material).
  const size_t slot =
      material >= 0 && size_t(material) < scene_->materials.size() ? size_t(material) + 1 : 0;
  if (stamps_[slot] != stamp_) {
    samples_[slot] = sampleMaterial(*scene_, slot == 0 ? -1 : material, *si_);
    stamps_[slot] = stamp_;
  }
  return samples_[slot];
}

bool FootprintMaterials::varies(int material) const {
  return material >= 0 && size_t(material) < scene_->materialInputs.size() &&
         scene_->materialInputs[size_t(material)].any();
}

const MaterialSample& FootprintMaterials::at(int material, const Vec2d& uv,
                                             MaterialSample& moved) {
  if (!varies(material)) return get(material);
  SurfaceInteraction seen = *si_;
  seen.uv = uv;
  moved = sampleMaterial(*scene_, material, seen);
  return moved;
}

}  // namespace furrow
