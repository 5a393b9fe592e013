// A mesh flattened by the Python mesh adapter: primvars of any interpolation
// arrive expanded to triangle corners. Points are in world space for a mesh
// of the world, in the prototype's space for a mesh of a Prototype (then
// every Instance of the prototype places it in the world).
#pragma once
#include <cstdint>
#include <vector>

namespace furrow {

struct Mesh {
  std::vector<float> points;      // 3 per vertex
  std::vector<uint32_t> indices;  // 3 per triangle; subdivision: faceVertexIndices
  std::vector<float> normals;     // 9 per triangle (corner normals) or empty
  std::vector<float> uvs;         // 6 per triangle (corner uv); subdivision: 2 per uvIndices value
  // displayColor: 3 (constant), 3 per primitive (uniform) or 9 per triangle
  // (corners; triangle meshes only), or empty.
  std::vector<float> colors;
  std::vector<int32_t> triangleMaterials;  // per primitive, or empty = `material` for all
  int material = -1;              // index into Scene::materials, -1 = default grey
  int grooveSurface = -1;         // index into Scene::grooveSurfaces, -1 = plain

  // Subdivision surface (Embree's RTC_GEOMETRY_TYPE_SUBDIVISION: the
  // Catmull-Clark limit surface) when faceCounts is not empty: `indices` are
  // the cage's face vertices, `uvs` face-varying values indexed by uvIndices
  // (one per face vertex), normals are unused (USD ignores them on
  // subdivision surfaces) and primitives are faces.
  std::vector<uint32_t> faceCounts;
  std::vector<uint32_t> uvIndices;
  std::vector<uint32_t> creaseEdges;  // 2 vertex indices per creased edge
  std::vector<float> creaseWeights;   // sharpness per creased edge
  std::vector<uint32_t> cornerVertices;
  std::vector<float> cornerWeights;
  std::vector<uint32_t> holes;        // faces left out
  int boundaryMode = 2;               // RTCSubdivisionMode of the vertex topology

  bool subdivision() const { return !faceCounts.empty(); }
  size_t triangleCount() const { return subdivision() ? 0 : indices.size() / 3; }
  size_t primitiveCount() const { return subdivision() ? faceCounts.size() : indices.size() / 3; }
  int materialOf(size_t primitive) const {
    return triangleMaterials.empty() ? material : triangleMaterials[primitive];
  }
};

// Meshes stored once and placed many times (USD native instances and
// PointInstancer prototypes): one Embree scene per prototype, instanced by
// RTC_GEOMETRY_TYPE_INSTANCE, so N instances cost one prototype plus N
// transforms.
struct Prototype {
  std::vector<int> meshes;  // indices into Scene::meshes (their points in prototype space)
};

}  // namespace furrow
