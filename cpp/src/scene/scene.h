// The render delegate's scene: everything the Python scene delegate hands
// over, plus the Embree BVH built from it (RTC_SCENE_FLAG_ROBUST).
#pragma once
#include <embree3/rtcore.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "grooves/effects.h"
#include "grooves/groove_data.h"
#include "scene/border_skirts.h"
#include "scene/camera.h"
#include "scene/lights.h"
#include "scene/mesh.h"
#include "scene/preview_surface.h"
#include "scene/textures.h"

namespace furrow {

// One placement of a prototype: its meshes drawn through toWorld.
struct Instance {
  int prototype = -1;
  Xform toWorld;
  double normalToWorld[3][3];  // inverse transpose of toWorld's linear part
  Vec3d normal(const Vec3d& n) const {
    return normalize(Vec3d{normalToWorld[0][0] * n.x + normalToWorld[0][1] * n.y + normalToWorld[0][2] * n.z,
                           normalToWorld[1][0] * n.x + normalToWorld[1][1] * n.y + normalToWorld[1][2] * n.z,
                           normalToWorld[2][0] * n.x + normalToWorld[2][1] * n.y + normalToWorld[2][2] * n.z});
  }
};

struct Scene {
  std::vector<Mesh> meshes;
  std::vector<int> worldMeshes;       // meshes placed directly (world-space points)
  std::vector<Prototype> prototypes;
  std::vector<Instance> instances;
  std::vector<PreviewSurface> materials;
  std::vector<MaterialInputs> materialInputs;  // parallel to materials
  std::vector<TextureInput> textureInputs;
  std::shared_ptr<TextureCache> textures;      // created with the first texture
  std::vector<DistantLight> distantLights;
  std::vector<PointLight> pointLights;
  std::vector<SphereLight> sphereLights;
  std::vector<RectLight> rectLights;
  std::vector<DiskLight> diskLights;
  std::vector<CylinderLight> cylinderLights;
  std::vector<DomeLight> domeLights;
  std::vector<GrooveSurface> grooveSurfaces;
  GrooveSettings grooveSettings;
  Camera camera;
  PreviewSurface defaultMaterial;  // for meshes without material:binding

  const PreviewSurface& material(int id) const {
    return id >= 0 && id < int(materials.size()) ? materials[size_t(id)] : defaultMaterial;
  }
  // The material has an opacityThreshold, and its opacity at texture
  // coordinates st is below it: the surface is cut out there.
  bool hasCutOut(int material) const;
  bool cutOutAt(int material, const Vec2d& st) const;
  size_t lightCount() const {
    return distantLights.size() + pointLights.size() + sphereLights.size() + rectLights.size() +
           diskLights.size() + cylinderLights.size() + domeLights.size();
  }
  size_t memoryBytes() const;  // mesh arrays (each prototype's once) and instance transforms
  size_t grooveBytes() const;  // groove representation: paths, profiles, grids
};

// Embree device + scenes, owned RAII: one scene per prototype and the
// top-level scene of the world's meshes and the instances.
class Accel {
 public:
  explicit Accel(const Scene& scene);
  ~Accel();
  Accel(const Accel&) = delete;
  Accel& operator=(const Accel&) = delete;
  RTCScene handle() const { return scene_; }
  size_t bvhBytes() const { return bytes_; }
  // What a hit met: the mesh and the instance placing it (-1 = the world).
  void resolve(unsigned geomID, unsigned instID, int& mesh, int& instance) const;
  RTCGeometry geometry(int mesh) const { return geometries_[size_t(mesh)]; }
  // The grooved meshes' border skirts (scene/border_skirts.h), a scene of
  // their own that only camera rays meet (null: none); triangles 2k and
  // 2k + 1 are edge k's.
  RTCScene skirts() const { return skirts_; }
  const SkirtEdge& skirtEdge(unsigned primID) const { return skirtEdges_[primID / 2]; }

  // What the cut-out filter of a mesh's geometry needs (rays of every kind
  // pass through cut-outs: Embree's intersection and occlusion filters).
  struct CutOutFilterData {
    const Scene* scene;
    int mesh;
    RTCGeometry geometry;
  };

 private:
  RTCGeometry meshGeometry(const Mesh& m);
  std::vector<CutOutFilterData> filters_;  // per mesh, stable once built
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  RTCScene skirts_ = nullptr;
  std::vector<SkirtEdge> skirtEdges_;
  std::vector<RTCScene> prototypeScenes_;
  std::vector<RTCGeometry> geometries_;  // per mesh (held by its scene)
  std::vector<int> topMesh_, topInstance_;  // top-level geometry id -> mesh / instance
  const Scene& sceneData_;
  std::atomic<long long> allocated_{0};
  size_t bytes_ = 0;
};

}  // namespace furrow
