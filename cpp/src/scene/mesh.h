// A triangle mesh in world space, flattened by the Python mesh adapter:
// primvars of any interpolation arrive expanded to triangle corners.
#pragma once
#include <cstdint>
#include <vector>

namespace furrow {

struct Mesh {
  std::vector<float> points;      // 3 per vertex, world space
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<float> normals;     // 9 per triangle (corner normals, world) or empty
  std::vector<float> uvs;         // 6 per triangle (corner uv) or empty
  std::vector<int32_t> triangleMaterials;  // per triangle, or empty = `material` for all
  int material = -1;              // index into Scene::materials, -1 = default grey
  int grooveSurface = -1;         // index into Scene::grooveSurfaces, -1 = plain
  size_t triangleCount() const { return indices.size() / 3; }
  int materialOf(size_t triangle) const {
    return triangleMaterials.empty() ? material : triangleMaterials[triangle];
  }
};

}  // namespace furrow
