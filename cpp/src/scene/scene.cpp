#include "scene/scene.h"

#include <atomic>
#include <cstring>
#include <stdexcept>

namespace furrow {

size_t Scene::memoryBytes() const {
  size_t n = 0;
  for (const Mesh& m : meshes)
    n += (m.points.size() + m.normals.size() + m.uvs.size()) * sizeof(float) +
         (m.indices.size() + m.triangleMaterials.size()) * sizeof(uint32_t);
  return n;
}

size_t Scene::grooveBytes() const {
  size_t n = 0;
  for (const GrooveSurface& g : grooveSurfaces) n += g.memoryBytes();
  return n;
}

namespace {
// Embree reports its allocations through this callback; we sum them so that
// --stats can state the BVH's memory next to the groove data's.
bool memoryMonitor(void* user, ssize_t bytes, bool) {
  static_cast<std::atomic<long long>*>(user)->fetch_add(bytes);
  return true;
}
}  // namespace

Accel::Accel(const Scene& scene) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("embree: cannot create device");
  rtcSetDeviceMemoryMonitorFunction(device_, memoryMonitor, &allocated_);
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const Mesh& m = scene.meshes[i];
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    const size_t nv = m.points.size() / 3, nt = m.triangleCount();
    // Embree reads vertices as 16-byte aligned float3 with padding.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          nv + 1));
    std::memcpy(v, m.points.data(), nv * 3 * sizeof(float));
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), nt));
    std::memcpy(idx, m.indices.data(), nt * 3 * sizeof(uint32_t));
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(scene_, g);
    rtcReleaseGeometry(g);
    if (id != i) throw std::runtime_error("embree: unexpected geometry id");
  }
  rtcCommitScene(scene_);
  bytes_ = size_t(std::max(0LL, allocated_.load()));
}

Accel::~Accel() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

}  // namespace furrow
