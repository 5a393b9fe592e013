#include "scene/scene.h"

#include <atomic>
#include <cstring>
#include <stdexcept>

namespace furrow {

size_t Scene::memoryBytes() const {
  size_t n = 0;
  for (const Mesh& m : meshes)
    n += (m.points.size() + m.normals.size() + m.uvs.size() + m.colors.size() +
          m.creaseWeights.size() + m.cornerWeights.size()) * sizeof(float) +
         (m.indices.size() + m.triangleMaterials.size() + m.faceCounts.size() +
          m.uvIndices.size() + m.creaseEdges.size() + m.cornerVertices.size() +
          m.holes.size()) * sizeof(uint32_t);
  return n + instances.size() * sizeof(Instance);
}

size_t Scene::grooveBytes() const {
  size_t n = 0;
  for (const GrooveSurface& g : grooveSurfaces) n += g.memoryBytes();
  return n;
}

bool Scene::hasCutOut(int material) const {
  return material >= 0 && material < int(materialInputs.size()) &&
         materialInputs[size_t(material)].opacityThreshold > 0;
}

bool Scene::cutOutAt(int material, const Vec2d& st) const {
  if (!hasCutOut(material)) return false;
  const MaterialInputs& in = materialInputs[size_t(material)];
  float opacity = this->material(material).opacity;
  if (in.opacity >= 0) {
    TextureLookup at;  // a point lookup: filters run before any footprint is known
    at.st = st;
    float v[3];
    evaluateInput(textures.get(), textureInputs[size_t(in.opacity)], at, v);
    opacity = v[0];
  }
  return opacity < in.opacityThreshold;
}

namespace {
// Texture coordinates of a hit on a mesh's primitive at Embree's (u, v).
Vec2d hitST(const Mesh& m, RTCGeometry g, unsigned prim, float u, float v) {
  if (m.subdivision()) {
    if (m.uvIndices.empty()) return {};
    float st[2];
    rtcInterpolate1(g, prim, u, v, RTC_BUFFER_TYPE_VERTEX_ATTRIBUTE, 0, st, nullptr, nullptr, 2);
    return {st[0], st[1]};
  }
  if (m.uvs.empty()) return {};
  const float* c = &m.uvs[size_t(prim) * 6];
  const double w = 1.0 - u - v;
  return {c[0] * w + c[2] * u + c[4] * v, c[1] * w + c[3] * u + c[5] * v};
}

void cutOutFilter(const RTCFilterFunctionNArguments* args) {
  const auto* f = static_cast<const Accel::CutOutFilterData*>(args->geometryUserPtr);
  const Mesh& m = f->scene->meshes[size_t(f->mesh)];
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const Vec2d st = hitST(m, f->geometry, prim, RTCHitN_u(args->hit, args->N, i),
                           RTCHitN_v(args->hit, args->N, i));
    if (f->scene->cutOutAt(m.materialOf(prim), st)) args->valid[i] = 0;
  }
}

// Embree reports its allocations through this callback; we sum them so that
// --stats can state the BVH's memory next to the groove data's.
bool memoryMonitor(void* user, ssize_t bytes, bool) {
  static_cast<std::atomic<long long>*>(user)->fetch_add(bytes);
  return true;
}

template <class T>
void copyBuffer(RTCGeometry g, RTCBufferType type, unsigned slot, RTCFormat format, size_t stride,
                const std::vector<T>& data, size_t items, size_t padItems = 0,
                bool required = false) {
  if (items == 0 && !required) return;  // optional buffers (creases, holes) stay unset
  void* dst = rtcSetNewGeometryBuffer(g, type, slot, format, stride, items + padItems);
  if (items) std::memcpy(dst, data.data(), items * stride);
  // Embree loads vertices as 4-wide vectors: the padding is read, and
  // subdivision checks that what it reads is finite.
  std::memset(static_cast<char*>(dst) + items * stride, 0, padItems * stride);
}

// Subdivision edge sharpness in Embree is the crease weight; USD's 10 means
// infinitely sharp, which Embree spells inf.
constexpr float kUsdInfinitelySharp = 10.0f;

// Edges of the limit surface are tessellated into this many segments: fine
// enough that silhouettes stay within a fraction of a pixel at 640x480 for
// cages of a few hundred faces on screen.
constexpr float kSubdivisionTessellationRate = 16.0f;

}  // namespace

RTCGeometry Accel::meshGeometry(const Mesh& m) {
  const size_t nv = m.points.size() / 3;
  // Embree reads vertices as 16-byte aligned float3 with padding (nv + 1).
  if (!m.subdivision()) {
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    copyBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.points, nv, 1, true);
    copyBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), m.indices,
               m.triangleCount(), 0, true);
    return g;
  }
  RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SUBDIVISION);
  copyBuffer(g, RTC_BUFFER_TYPE_FACE, 0, RTC_FORMAT_UINT, sizeof(uint32_t), m.faceCounts,
             m.faceCounts.size());
  copyBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(uint32_t), m.indices,
             m.indices.size());
  copyBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.points, nv, 1);
  std::vector<float> creases = m.creaseWeights, corners = m.cornerWeights;
  for (float& w : creases) if (w >= kUsdInfinitelySharp) w = INFINITY;
  for (float& w : corners) if (w >= kUsdInfinitelySharp) w = INFINITY;
  copyBuffer(g, RTC_BUFFER_TYPE_EDGE_CREASE_INDEX, 0, RTC_FORMAT_UINT2, 2 * sizeof(uint32_t),
             m.creaseEdges, m.creaseEdges.size() / 2);
  copyBuffer(g, RTC_BUFFER_TYPE_EDGE_CREASE_WEIGHT, 0, RTC_FORMAT_FLOAT, sizeof(float), creases,
             creases.size());
  copyBuffer(g, RTC_BUFFER_TYPE_VERTEX_CREASE_INDEX, 0, RTC_FORMAT_UINT, sizeof(uint32_t),
             m.cornerVertices, m.cornerVertices.size());
  copyBuffer(g, RTC_BUFFER_TYPE_VERTEX_CREASE_WEIGHT, 0, RTC_FORMAT_FLOAT, sizeof(float), corners,
             corners.size());
  copyBuffer(g, RTC_BUFFER_TYPE_HOLE, 0, RTC_FORMAT_UINT, sizeof(uint32_t), m.holes, m.holes.size());
  rtcSetGeometrySubdivisionMode(g, 0, RTCSubdivisionMode(m.boundaryMode));
  if (!m.uvIndices.empty()) {
    // Face-varying texture coordinates: their own topology (USD's default
    // faceVaryingLinearInterpolation cornersPlus1 pins the corners).
    rtcSetGeometryTopologyCount(g, 2);
    copyBuffer(g, RTC_BUFFER_TYPE_INDEX, 1, RTC_FORMAT_UINT, sizeof(uint32_t), m.uvIndices,
               m.uvIndices.size());
    rtcSetGeometrySubdivisionMode(g, 1, RTC_SUBDIVISION_MODE_PIN_CORNERS);
    rtcSetGeometryVertexAttributeCount(g, 1);
    rtcSetGeometryVertexAttributeTopology(g, 0, 1);
    copyBuffer(g, RTC_BUFFER_TYPE_VERTEX_ATTRIBUTE, 0, RTC_FORMAT_FLOAT2, 2 * sizeof(float), m.uvs,
               m.uvs.size() / 2, 2);
  }
  rtcSetGeometryTessellationRate(g, kSubdivisionTessellationRate);
  return g;
}

Accel::Accel(const Scene& scene) : sceneData_(scene) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("embree: cannot create device");
  rtcSetDeviceMemoryMonitorFunction(device_, memoryMonitor, &allocated_);
  auto newScene = [&] {
    RTCScene s = rtcNewScene(device_);
    rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    return s;
  };
  geometries_.assign(scene.meshes.size(), nullptr);
  filters_.assign(scene.meshes.size(), {&scene, -1, nullptr});
  auto attach = [&](RTCScene s, int mesh) {
    const Mesh& m = scene.meshes[size_t(mesh)];
    RTCGeometry g = meshGeometry(m);
    bool cutOut = scene.hasCutOut(m.material);
    for (int32_t id : m.triangleMaterials) cutOut = cutOut || scene.hasCutOut(id);
    if (cutOut) {
      filters_[size_t(mesh)] = {&scene, mesh, g};
      rtcSetGeometryUserData(g, &filters_[size_t(mesh)]);
      rtcSetGeometryIntersectFilterFunction(g, cutOutFilter);
      rtcSetGeometryOccludedFilterFunction(g, cutOutFilter);
    }
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(s, g);
    rtcReleaseGeometry(g);  // the scene holds it
    geometries_[size_t(mesh)] = g;
    return id;
  };
  // Prototypes: their geometry ids are the positions in Prototype::meshes.
  for (const Prototype& p : scene.prototypes) {
    RTCScene s = newScene();
    for (size_t k = 0; k < p.meshes.size(); ++k)
      if (attach(s, p.meshes[k]) != k) throw std::runtime_error("embree: unexpected geometry id");
    rtcCommitScene(s);
    prototypeScenes_.push_back(s);
  }
  scene_ = newScene();
  for (int mesh : scene.worldMeshes) {
    const unsigned id = attach(scene_, mesh);
    topMesh_.resize(id + 1, -1);
    topInstance_.resize(id + 1, -1);
    topMesh_[id] = mesh;
  }
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, prototypeScenes_[size_t(inst.prototype)]);
    // USD's row-vector matrix, read row by row, is the column-major matrix
    // of Embree's column-vector convention.
    float m[16];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[r * 4 + c] = float(inst.toWorld.m[r][c]);
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, m);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(scene_, g);
    rtcReleaseGeometry(g);
    topMesh_.resize(id + 1, -1);
    topInstance_.resize(id + 1, -1);
    topInstance_[id] = int(i);
  }
  rtcCommitScene(scene_);
  skirtEdges_ = borderSkirts(scene);
  if (!skirtEdges_.empty()) {
    std::vector<float> points;
    std::vector<uint32_t> indices;
    for (const SkirtEdge& e : skirtEdges_) {
      const uint32_t v = uint32_t(points.size() / 3);
      for (const Vec3d& p : {e.a, e.b, e.b + e.down, e.a + e.down})
        points.insert(points.end(), {float(p.x), float(p.y), float(p.z)});
      indices.insert(indices.end(), {v, v + 1, v + 2, v, v + 2, v + 3});
    }
    skirts_ = newScene();
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    copyBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), points,
               points.size() / 3, 1, true);
    copyBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), indices,
               indices.size() / 3, 0, true);
    rtcCommitGeometry(g);
    rtcAttachGeometry(skirts_, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(skirts_);
  }
  bytes_ = size_t(std::max(0LL, allocated_.load()));
}

void Accel::resolve(unsigned geomID, unsigned instID, int& mesh, int& instance) const {
  if (instID == RTC_INVALID_GEOMETRY_ID) {
    mesh = topMesh_[geomID];
    instance = -1;
    return;
  }
  instance = topInstance_[instID];
  const Prototype& p = sceneData_.prototypes[size_t(sceneData_.instances[size_t(instance)].prototype)];
  mesh = p.meshes[geomID];
}

Accel::~Accel() {
  if (scene_) rtcReleaseScene(scene_);
  if (skirts_) rtcReleaseScene(skirts_);
  for (RTCScene s : prototypeScenes_) rtcReleaseScene(s);
  if (device_) rtcReleaseDevice(device_);
}

}  // namespace furrow
