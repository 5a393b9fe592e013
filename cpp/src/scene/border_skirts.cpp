#include "scene/border_skirts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "scene/scene.h"

namespace furrow {
namespace {

Vec3d pointOf(const Mesh& m, uint32_t i) {
  return {m.points[3 * size_t(i)], m.points[3 * size_t(i) + 1], m.points[3 * size_t(i) + 2]};
}

// A face's corners: its vertex indices, and where its UVs are.
struct Face {
  size_t first = 0, count = 0;  // into m.indices (and m.uvIndices)
  size_t index = 0;             // the primitive
};

Vec2d uvOf(const Mesh& m, const Face& f, size_t k) {
  if (m.subdivision()) {
    const uint32_t u = m.uvIndices[f.first + k];
    return {m.uvs[2 * size_t(u)], m.uvs[2 * size_t(u) + 1]};
  }
  return {m.uvs[6 * f.index + 2 * k], m.uvs[6 * f.index + 2 * k + 1]};
}

// Newell's normal of a polygon (twice its area, by its winding).
template <class Corner>
Vec3d newell(size_t n, Corner&& at) {
  Vec3d s{0, 0, 0};
  for (size_t k = 0; k < n; ++k) {
    const Vec3d p = at(k), q = at((k + 1) % n);
    s = s + Vec3d{(p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y)};
  }
  return s;
}

void meshSkirts(const Scene& scene, int mi, std::vector<SkirtEdge>& out) {
  const Mesh& m = scene.meshes[size_t(mi)];
  const GrooveSurface& surface = scene.grooveSurfaces[size_t(m.grooveSurface)];
  const bool hasUv = m.subdivision() ? m.uvIndices.size() == m.indices.size() && !m.uvs.empty()
                                     : m.uvs.size() == m.triangleCount() * 6;
  if (!(surface.d > 0) || !hasUv) return;
  std::vector<Face> faces;
  if (m.subdivision()) {
    size_t first = 0;
    for (size_t f = 0; f < m.faceCounts.size(); ++f) {
      // A hole is no face: its edges border the surface.
      if (std::find(m.holes.begin(), m.holes.end(), uint32_t(f)) == m.holes.end())
        faces.push_back({first, m.faceCounts[f], f});
      first += m.faceCounts[f];
    }
  } else {
    for (size_t t = 0; t < m.triangleCount(); ++t) faces.push_back({3 * t, 3, t});
  }
  // Edges by their vertex pair: how many faces use each.
  std::unordered_map<uint64_t, int> uses;
  const auto key = [](uint32_t i, uint32_t j) {
    return (uint64_t(std::min(i, j)) << 32) | uint64_t(std::max(i, j));
  };
  for (const Face& f : faces)
    for (size_t k = 0; k < f.count; ++k)
      ++uses[key(m.indices[f.first + k], m.indices[f.first + (k + 1) % f.count])];
  for (const Face& f : faces) {
    const auto corner = [&](size_t k) { return pointOf(m, m.indices[f.first + k]); };
    Vec3d n = newell(f.count, corner);
    const auto uvCorner = [&](size_t k) {
      const Vec2d t = uvOf(m, f, k);
      return Vec3d{t.x, t.y, 0};
    };
    const double areaUv = std::abs(newell(f.count, uvCorner).z), area = length(n);
    if (!(area > 0) || !(areaUv > 0)) continue;
    n = n / area;
    if (!m.normals.empty() && !m.subdivision()) {
      const float* c = &m.normals[9 * f.index];
      const Vec3d authored{c[0] + c[3] + c[6], c[1] + c[4] + c[7], c[2] + c[5] + c[8]};
      if (dot(authored, n) < 0) n = -n;
    }
    const Vec3d down = n * (-1.05 * surface.d * std::sqrt(area / areaUv));
    Vec3d centre{0, 0, 0};
    for (size_t k = 0; k < f.count; ++k) centre = centre + corner(k) * (1.0 / double(f.count));
    for (size_t k = 0; k < f.count; ++k) {
      const uint32_t i = m.indices[f.first + k], j = m.indices[f.first + (k + 1) % f.count];
      if (uses.at(key(i, j)) != 1) continue;
      SkirtEdge e;
      e.a = pointOf(m, i);
      e.b = pointOf(m, j);
      e.down = down;
      e.inward = normalize(cross(n, e.b - e.a));
      if (dot(e.inward, centre - e.a) < 0) e.inward = -e.inward;
      e.mesh = mi;
      out.push_back(e);
    }
  }
}

}  // namespace

std::vector<SkirtEdge> borderSkirts(const Scene& scene) {
  std::vector<SkirtEdge> out;
  for (int mi : scene.worldMeshes)
    if (scene.meshes[size_t(mi)].grooveSurface >= 0) meshSkirts(scene, mi, out);
  return out;
}

}  // namespace furrow
