// The base mesh seen from UV space (geometry method, docs/geometry.md):
// per triangle the affine maps between UV and world, the displacement
// direction and the UV-to-world scale.
//
// A height w (UV units) at UV point X of triangle t is the world point
// P_t(X) + w s_t n_t(X): P_t the triangle's affine UV -> world map, s_t =
// sqrt(|dP/du x dP/dv|), n_t the unit face normal (right-hand winding, turned
// to agree with authored normals) or, when the mesh has normals, the
// normalised interpolated corner normal (continuous across the shared edges
// of a smooth mesh). Triangles whose UVs have no area cannot carry grooves
// and are passed through unchanged.
#pragma once
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace furrow::geometry {

struct MeshInput {
  std::vector<Vec3d> points;      // world
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<Vec3d> normals;     // 3 per triangle (corners), or empty
  std::vector<Vec2d> uvs;         // 3 per triangle (corners)
};

class BaseMesh {
 public:
  // Throws std::invalid_argument on inconsistent sizes or indices.
  explicit BaseMesh(const MeshInput& mesh);

  size_t size() const { return valid_.size(); }
  bool valid(size_t t) const { return valid_[t] != 0; }
  bool hasNormals() const { return !mesh_.normals.empty(); }
  uint32_t index(size_t t, int c) const { return mesh_.indices[3 * t + size_t(c)]; }
  Vec2d uv(size_t t, int c) const { return mesh_.uvs[3 * t + size_t(c)]; }
  Vec3d world(size_t t, int c) const { return mesh_.points[index(t, c)]; }
  Vec3d normal(size_t t, int c) const { return mesh_.normals[3 * t + size_t(c)]; }
  // The UV-to-world scale s_t of triangle t (meaningful where valid(t)).
  double scale(size_t t) const { return frames_[t].scale; }
  // Triangles of one group share one affine UV -> world map (a planar mesh
  // with affine UVs): their cells may merge across the triangles' edges.
  int64_t group(size_t t) const { return group_[t]; }

  // World point at UV `uv` of triangle t raised by `height` (UV units).
  Vec3d lift(size_t t, Vec2d uv, double height) const;
  // Shading normal: the texture-space normal nTex through the frame
  // M = [dP/du, dP/dv, s n] at uv (normals go by M^-T), as the grooves
  // method shades facets.
  Vec3d worldNormal(size_t t, Vec2d uv, Vec3d nTex) const;

  size_t bytes() const;

 private:
  struct Frame {
    double inv[2][2];  // barycentric (l1, l2) = inv (X - uv0)
    Vec3d dpdu, dpdv, faceNormal;
    double scale;
  };
  void barycentric(size_t t, Vec2d uv, double lam[3]) const;
  Vec3d direction(size_t t, const double lam[3]) const;
  void coplanarGroups();

  const MeshInput& mesh_;
  std::vector<Frame> frames_;
  std::vector<uint8_t> valid_;
  std::vector<int64_t> group_;
};

}  // namespace furrow::geometry
