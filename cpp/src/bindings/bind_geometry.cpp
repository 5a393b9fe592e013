// The geometry method's builder (cpp/src/geometry, docs/geometry.md) from
// Python: the delegate reads USD and hands over flat numpy arrays; the
// triangles come back as numpy arrays, built with the GIL released.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <stdexcept>

#include "bindings/bindings.h"
#include "geometry/base_mesh.h"
#include "geometry/build_geometry.h"
#include "geometry/pieces.h"

namespace py = pybind11;

namespace furrow {
namespace {

template <class T>
py::array_t<T> toArray(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, heap->data(), owner);
}

std::vector<Vec3d> toVec3(const FloatArray& a, const char* name) {
  const std::vector<float> flat = toVector<float>(a, 3, name);
  std::vector<Vec3d> out(flat.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

std::vector<Vec2d> floatVec2(const FloatArray& a, const char* name) {
  const std::vector<float> flat = toVector<float>(a, 2, name);
  std::vector<Vec2d> out(flat.size() / 2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {flat[2 * i], flat[2 * i + 1]};
  return out;
}

py::dict buildGeometryPy(const FloatArray& points, const UIntArray& indices,
                         const FloatArray& normals, const FloatArray& uvs,
                         const DoubleArray& profilePoints, const IntArray& profileCounts,
                         const IntArray& facetMaterials, const DoubleArray& pathPoints,
                         const IntArray& pathCounts, const IntArray& pathProfiles,
                         const DoubleArray& pathScales, const IntArray& pathCubic,
                         const IntArray& pathPeriodic, bool repeat, int surfaceMaterial,
                         double chordalTolerance, bool keepUvs, py::object onPieces) {
  geometry::MeshInput mesh;
  mesh.points = toVec3(points, "points");
  mesh.indices = toVector<uint32_t>(indices, 3, "indices");
  mesh.normals = toVec3(normals, "normals");
  mesh.uvs = floatVec2(uvs, "uvs");
  const GrooveSurfaceInput in =
      grooveSurfaceInput(profilePoints, profileCounts, facetMaterials, pathPoints, pathCounts,
                         pathProfiles, pathScales, pathCubic, pathPeriodic, repeat, surfaceMaterial);
  std::function<void(size_t)> callback;
  if (!onPieces.is_none())
    callback = [&onPieces](size_t n) {
      py::gil_scoped_acquire gil;
      onPieces(n);
    };
  geometry::GrooveGeometry g;
  try {
    py::gil_scoped_release release;
    g = geometry::buildGrooveGeometry(mesh, in, chordalTolerance, keepUvs, callback);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  const py::ssize_t nv = py::ssize_t(g.points.size() / 3), nt = py::ssize_t(g.materials.size());
  const geometry::GeometryInfo& i = g.info;
  py::dict info;
  info["triangles"] = i.triangles;
  info["wall_triangles"] = i.wallTriangles;
  info["cells"] = i.cells;
  info["pieces"] = i.pieces;
  info["strips"] = i.strips;
  info["quadtree_splits"] = i.quadtreeSplits;
  info["merges"] = i.merges;
  info["chordal_tolerance"] = i.chordalTolerance;
  info["build_seconds"] = i.buildSeconds;
  info["peak_bytes"] = i.peakBytes;
  py::dict out;
  out["points"] = toArray(std::move(g.points), {nv, 3});
  out["indices"] = toArray(std::move(g.indices), {nt, 3});
  out["normals"] = g.normals.empty() ? toArray(std::move(g.normals), {0})
                                     : toArray(std::move(g.normals), {nt, 3, 3});
  out["uvs"] = g.uvs.empty() ? toArray(std::move(g.uvs), {0}) : toArray(std::move(g.uvs), {nt, 3, 2});
  out["triangle_materials"] = toArray(std::move(g.materials), {nt});
  out["info"] = info;
  return out;
}

// Test entry points: the straight pieces of a grooved surface and one
// Bezier piece's polyline, as the builder makes them.
py::dict straightPiecesPy(const DoubleArray& profilePoints, const IntArray& profileCounts,
                          const IntArray& facetMaterials, const DoubleArray& pathPoints,
                          const IntArray& pathCounts, const IntArray& pathProfiles,
                          const DoubleArray& pathScales, const IntArray& pathCubic,
                          const IntArray& pathPeriodic, double tolerance) {
  const GrooveSurfaceInput in =
      grooveSurfaceInput(profilePoints, profileCounts, facetMaterials, pathPoints, pathCounts,
                         pathProfiles, pathScales, pathCubic, pathPeriodic, false, 0);
  geometry::StraightPieces p;
  try {
    p = geometry::straightPieces(in, tolerance);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  const py::ssize_t n = py::ssize_t(p.size());
  auto flat = [n](std::vector<Vec2d>& v) {
    std::vector<double> f;
    for (const Vec2d& q : v) f.insert(f.end(), {q.x, q.y});
    return toArray(std::move(f), {n, 2});
  };
  py::dict out;
  out["p0"] = flat(p.p0);
  out["p1"] = flat(p.p1);
  out["m0"] = flat(p.m0);
  out["m1"] = flat(p.m1);
  out["s0"] = toArray(std::move(p.s0), {n});
  out["s1"] = toArray(std::move(p.s1), {n});
  out["profile"] = toArray(std::move(p.profile), {n});
  out["path"] = toArray(std::move(p.path), {n});
  return out;
}

py::tuple bezierPolylinePy(const DoubleArray& control, const DoubleArray& scales, double tolerance) {
  const std::vector<Vec2d> c = toPointList(control, "control");
  const std::vector<double> s = toVector<double>(scales, 1, "scales");
  if (c.size() != 4 || s.size() != 4) throw py::value_error("a cubic piece has 4 control points and scales");
  std::vector<Vec2d> pts;
  std::vector<double> sc;
  geometry::bezierPolyline(c.data(), s.data(), tolerance, true, pts, sc);
  std::vector<double> flat;
  for (const Vec2d& q : pts) flat.insert(flat.end(), {q.x, q.y});
  const py::ssize_t n = py::ssize_t(pts.size());
  return py::make_tuple(toArray(std::move(flat), {n, 2}), toArray(std::move(sc), {n}));
}

// Every triangle's UV-to-world scale s = sqrt(|dP/du x dP/dv|) as the
// geometry method lifts grooves (BaseMesh), 0 where the triangle has no UV
// or world area: furrow author --units world converts lengths with it.
py::array_t<double> uvToWorldScalesPy(const FloatArray& points, const UIntArray& indices,
                                      const FloatArray& uvs) {
  geometry::MeshInput mesh;
  mesh.points = toVec3(points, "points");
  mesh.indices = toVector<uint32_t>(indices, 3, "indices");
  mesh.uvs = floatVec2(uvs, "uvs");
  std::vector<double> scales;
  try {
    const geometry::BaseMesh base(mesh);
    scales.resize(base.size());
    for (size_t t = 0; t < base.size(); ++t) scales[t] = base.valid(t) ? base.scale(t) : 0.0;
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  const py::ssize_t n = py::ssize_t(scales.size());
  return toArray(std::move(scales), {n});
}

}  // namespace

void bindGeometry(py::module_& m) {
  m.def("uv_to_world_scales", &uvToWorldScalesPy, py::arg("points"), py::arg("indices"),
        py::arg("uvs"),
        "(T,) UV-to-world scale sqrt(|dP/du x dP/dv|) of each triangle of points (N, 3), "
        "indices (T, 3), corner uvs (T, 3, 2); 0 where a triangle has no UV or world area.");
  m.def("build_groove_geometry", &buildGeometryPy, py::arg("points"), py::arg("indices"),
        py::arg("normals"), py::arg("uvs"), py::arg("profile_points"), py::arg("profile_counts"),
        py::arg("facet_materials"), py::arg("path_points"), py::arg("path_counts"),
        py::arg("path_profiles"), py::arg("path_scales"), py::arg("path_cubic"),
        py::arg("path_periodic"), py::arg("repeat"), py::arg("surface_material"),
        py::arg("chordal_tolerance"), py::arg("keep_uvs") = false,
        py::arg("on_pieces") = py::none(),
        "The geometry method's triangles of a grooved mesh: dict of points (N, 3), indices "
        "(T, 3), normals (T, 3, 3) or (0,), uvs (T, 3, 2) or (0,), triangle_materials (T,) and "
        "info (counts, build_seconds, peak_bytes). on_pieces(n) is called with the number of "
        "straight pieces before the cells are built.");
  m.def("geometry_straight_pieces", &straightPiecesPy, py::arg("profile_points"),
        py::arg("profile_counts"), py::arg("facet_materials"), py::arg("path_points"),
        py::arg("path_counts"), py::arg("path_profiles"), py::arg("path_scales"),
        py::arg("path_cubic"), py::arg("path_periodic"), py::arg("chordal_tolerance"));
  m.def("geometry_bezier_polyline", &bezierPolylinePy, py::arg("control"), py::arg("scales"),
        py::arg("chordal_tolerance"));
}

}  // namespace furrow
