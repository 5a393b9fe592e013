// The base mesh's per-triangle UV <-> world frames (base_mesh.h).
#include "geometry/base_mesh.h"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

namespace furrow::geometry {

BaseMesh::BaseMesh(const MeshInput& mesh) : mesh_(mesh) {
  const size_t n = mesh.indices.size() / 3;
  if (mesh.indices.size() % 3 != 0) throw std::invalid_argument("indices: not 3 per triangle");
  if (mesh.uvs.size() != 3 * n) throw std::invalid_argument("uvs: not 3 per triangle");
  if (!mesh.normals.empty() && mesh.normals.size() != 3 * n)
    throw std::invalid_argument("normals: not 3 per triangle");
  for (uint32_t i : mesh.indices)
    if (i >= mesh.points.size()) throw std::invalid_argument("indices: out of range");
  frames_.resize(n);
  valid_.resize(n);
  for (size_t t = 0; t < n; ++t) {
    Frame& f = frames_[t];
    const Vec3d P0 = world(t, 0), E1 = world(t, 1) - P0, E2 = world(t, 2) - P0;
    const Vec2d d1 = uv(t, 1) - uv(t, 0), d2 = uv(t, 2) - uv(t, 0);
    const double det = d1.x * d2.y - d1.y * d2.x;
    const Vec3d face = cross(E1, E2);
    const double area = length(face);
    valid_[t] = std::abs(det) > 1e-300 && area > 0;
    const double safe = valid_[t] ? det : 1.0;
    f.inv[0][0] = d2.y / safe;
    f.inv[0][1] = -d2.x / safe;
    f.inv[1][0] = -d1.y / safe;
    f.inv[1][1] = d1.x / safe;
    f.dpdu = E1 * f.inv[0][0] + E2 * f.inv[1][0];
    f.dpdv = E1 * f.inv[0][1] + E2 * f.inv[1][1];
    f.scale = std::sqrt(length(cross(f.dpdu, f.dpdv)));
    Vec3d nrm = face / (area > 0 ? area : 1.0);
    if (hasNormals()) {
      const Vec3d sum = normal(t, 0) + normal(t, 1) + normal(t, 2);
      if (dot(sum, nrm) < 0) nrm = -nrm;
    }
    f.faceNormal = nrm;
  }
  coplanarGroups();
}

// With authored normals (interpolated displacement directions) every
// triangle is its own group; else triangles whose maps (origin, dP/du,
// dP/dv, normal) agree to 1e-9 of the largest coefficient share one.
void BaseMesh::coplanarGroups() {
  const size_t n = size();
  group_.resize(n);
  if (hasNormals() || n == 0) {
    for (size_t t = 0; t < n; ++t) group_[t] = int64_t(t);
    return;
  }
  std::vector<std::array<double, 12>> maps(n);
  double scale = 1e-300;
  for (size_t t = 0; t < n; ++t) {
    const Frame& f = frames_[t];
    const Vec2d u0 = uv(t, 0);
    const Vec3d o = world(t, 0) - f.dpdu * u0.x - f.dpdv * u0.y;
    maps[t] = {o.x, o.y, o.z, f.dpdu.x, f.dpdu.y, f.dpdu.z, f.dpdv.x, f.dpdv.y, f.dpdv.z,
               f.faceNormal.x, f.faceNormal.y, f.faceNormal.z};
    for (double v : maps[t]) scale = std::max(scale, std::abs(v));
  }
  std::map<std::array<int64_t, 12>, int64_t> ids;
  int64_t invalid = 0;
  for (size_t t = 0; t < n; ++t) {
    if (!valid_[t]) {
      group_[t] = -1 - invalid++;
      continue;
    }
    std::array<int64_t, 12> key;
    for (int k = 0; k < 12; ++k) key[size_t(k)] = int64_t(std::nearbyint(maps[t][size_t(k)] / scale * 1e9));
    group_[t] = ids.emplace(key, int64_t(ids.size())).first->second;
  }
}

void BaseMesh::barycentric(size_t t, Vec2d p, double lam[3]) const {
  const Frame& f = frames_[t];
  const Vec2d d = p - uv(t, 0);
  lam[1] = f.inv[0][0] * d.x + f.inv[0][1] * d.y;
  lam[2] = f.inv[1][0] * d.x + f.inv[1][1] * d.y;
  lam[0] = 1.0 - lam[1] - lam[2];
}

Vec3d BaseMesh::direction(size_t t, const double lam[3]) const {
  const Vec3d face = frames_[t].faceNormal;
  if (!hasNormals()) return face;
  Vec3d n = normal(t, 0) * lam[0] + normal(t, 1) * lam[1] + normal(t, 2) * lam[2];
  const double len = length(n);
  n = len > 0 ? n / len : face;
  return dot(n, face) < 0 ? -n : n;
}

Vec3d BaseMesh::lift(size_t t, Vec2d p, double height) const {
  double lam[3];
  barycentric(t, p, lam);
  const Vec3d base = world(t, 0) * lam[0] + world(t, 1) * lam[1] + world(t, 2) * lam[2];
  return base + direction(t, lam) * (height * frames_[t].scale);
}

Vec3d BaseMesh::worldNormal(size_t t, Vec2d p, Vec3d nTex) const {
  double lam[3];
  barycentric(t, p, lam);
  const Frame& f = frames_[t];
  // Solve M^T x = nTex, M^T's rows r0 = dP/du, r1 = dP/dv, r2 = s n.
  const Vec3d r0 = f.dpdu, r1 = f.dpdv, r2 = direction(t, lam) * f.scale;
  const Vec3d c0 = cross(r1, r2), c1 = cross(r2, r0), c2 = cross(r0, r1);
  const double det = dot(r0, c0);
  const Vec3d x = (c0 * nTex.x + c1 * nTex.y + c2 * nTex.z) / det;
  return x / length(x);
}

size_t BaseMesh::bytes() const {
  return frames_.capacity() * sizeof(Frame) + valid_.capacity() + group_.capacity() * 8;
}

}  // namespace furrow::geometry
