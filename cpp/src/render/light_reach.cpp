#include "render/light_reach.h"

#include <algorithm>

namespace furrow {
namespace {

// Calls f(p0, normal) for each triangle of the world-space grooved meshes;
// returns false when some grooved mesh is not in world space (instanced).
template <class F>
bool forEachGroovedTriangle(const Scene& scene, F&& f) {
  for (const Prototype& proto : scene.prototypes)
    for (int m : proto.meshes)
      if (scene.meshes[size_t(m)].grooveSurface >= 0) return false;
  for (int m : scene.worldMeshes) {
    const Mesh& mesh = scene.meshes[size_t(m)];
    if (mesh.grooveSurface < 0) continue;
    if (!mesh.faceCounts.empty()) return false;  // subdivision: no flat triangles
    const float* p = mesh.points.data();
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      auto P = [&](size_t k) {
        const size_t i = size_t(mesh.indices[t + k]) * 3;
        return Vec3d{p[i], p[i + 1], p[i + 2]};
      };
      const Vec3d a = P(0);
      f(a, cross(P(1) - a, P(2) - a));
    }
  }
  return true;
}

}  // namespace

size_t lightsReachingGroovedSurfaces(const Scene& scene) {
  size_t reaching = scene.lightCount() - scene.distantLights.size() - scene.pointLights.size();
  bool anyTriangle = false;
  std::vector<char> above(scene.distantLights.size() + scene.pointLights.size(), 0);
  const Camera& cam = scene.camera;
  const Vec3d eye = cam.camToWorld.point({0, 0, 0});
  const Vec3d back = cam.camToWorld.vector({0, 0, 1});  // towards an orthographic viewer
  // Surfaces are two-sided (hit.cpp): a light lights the side the camera
  // sees when both are on one side of the triangle's plane.
  const bool known = forEachGroovedTriangle(scene, [&](const Vec3d& p0, const Vec3d& n) {
    anyTriangle = true;
    const double viewer = dot(n, cam.orthographic ? back : eye - p0);
    auto sameSide = [&](double light) { return light * viewer > 0; };
    for (size_t i = 0; i < scene.distantLights.size(); ++i)
      above[i] = above[i] || sameSide(dot(n, scene.distantLights[i].toLight));
    for (size_t i = 0; i < scene.pointLights.size(); ++i)
      above[scene.distantLights.size() + i] = above[scene.distantLights.size() + i] ||
                                              sameSide(dot(n, scene.pointLights[i].position - p0));
  });
  if (!known || !anyTriangle) return scene.lightCount();
  return reaching + size_t(std::count(above.begin(), above.end(), 1));
}

}  // namespace furrow
