// The render delegate's scene: everything the Python scene delegate hands
// over, plus the Embree BVH built from it (RTC_SCENE_FLAG_ROBUST).
#pragma once
#include <embree3/rtcore.h>

#include <atomic>
#include <string>
#include <vector>

#include "grooves/effects.h"
#include "grooves/groove_data.h"
#include "scene/camera.h"
#include "scene/lights.h"
#include "scene/mesh.h"
#include "scene/preview_surface.h"

namespace furrow {

struct Scene {
  std::vector<Mesh> meshes;
  std::vector<PreviewSurface> materials;
  std::vector<DistantLight> distantLights;
  std::vector<PointLight> pointLights;
  std::vector<GrooveSurface> grooveSurfaces;
  GrooveSettings grooveSettings;
  Camera camera;
  PreviewSurface defaultMaterial;  // for meshes without material:binding

  const PreviewSurface& material(int id) const {
    return id >= 0 && id < int(materials.size()) ? materials[size_t(id)] : defaultMaterial;
  }
  size_t memoryBytes() const;  // mesh arrays
  size_t grooveBytes() const;  // groove representation: paths, profiles, grids
};

// Embree device + scene, owned RAII; geometry IDs equal mesh indices.
class Accel {
 public:
  explicit Accel(const Scene& scene);
  ~Accel();
  Accel(const Accel&) = delete;
  Accel& operator=(const Accel&) = delete;
  RTCScene handle() const { return scene_; }
  size_t bvhBytes() const { return bytes_; }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::atomic<long long> allocated_{0};
  size_t bytes_ = 0;
};

}  // namespace furrow
