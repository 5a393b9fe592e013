#include <pybind11/stl.h>

#include <cmath>

#include "bindings/bindings.h"
#include "scene/scene.h"
#include "scene/scene_checks.h"

namespace py = pybind11;

namespace furrow {
namespace {

Vec3d vec3(const std::vector<double>& v, const char* name) {
  if (v.size() != 3) throw py::value_error(std::string(name) + ": expected 3 values");
  return {v[0], v[1], v[2]};
}
Rgb rgb(const std::vector<double>& v, const char* name) { return Rgb(vec3(v, name)); }

void addMesh(Scene& s, const FloatArray& points, const UIntArray& indices,
             const FloatArray& normals, const FloatArray& uvs, int material, int grooveSurface,
             const py::array_t<int32_t, py::array::c_style | py::array::forcecast>& triMaterials) {
  Mesh m;
  m.points = toVector<float>(points, 3, "points");
  m.indices = toVector<uint32_t>(indices, 3, "indices");
  m.normals = toVector<float>(normals, 9, "normals");
  m.uvs = toVector<float>(uvs, 6, "uvs");
  const size_t nv = m.points.size() / 3, nt = m.triangleCount();
  for (uint32_t i : m.indices)
    if (i >= nv) throw py::value_error("indices: vertex index out of range");
  if (!m.normals.empty() && m.normals.size() != nt * 9)
    throw py::value_error("normals: expected 9 floats per triangle");
  if (!m.uvs.empty() && m.uvs.size() != nt * 6)
    throw py::value_error("uvs: expected 6 floats per triangle");
  for (float f : m.points)
    if (!std::isfinite(f)) throw py::value_error("points: non-finite coordinate");
  m.material = material;
  m.grooveSurface = grooveSurface;
  m.triangleMaterials = toVector<int32_t>(triMaterials, 1, "triangle_materials");
  if (!m.triangleMaterials.empty() && m.triangleMaterials.size() != nt)
    throw py::value_error("triangle_materials: expected one per triangle");
  for (int32_t id : m.triangleMaterials)
    if (id < -1 || id >= int32_t(s.materials.size()))
      throw py::value_error("triangle_materials: material index out of range");
  if (grooveSurface < -1 || grooveSurface >= int(s.grooveSurfaces.size()))
    throw py::value_error("groove_surface: index out of range");
  s.meshes.push_back(std::move(m));
}

}  // namespace

void bindScene(py::module_& m) {
  py::class_<PreviewSurface>(m, "PreviewSurface")
      .def(py::init<>())
      .def_property("diffuse_color", [](const PreviewSurface& p) { return std::vector<float>{p.diffuseColor.x, p.diffuseColor.y, p.diffuseColor.z}; },
                    [](PreviewSurface& p, const std::vector<double>& v) { p.diffuseColor = rgb(v, "diffuse_color"); })
      .def_property("specular_color", [](const PreviewSurface& p) { return std::vector<float>{p.specularColor.x, p.specularColor.y, p.specularColor.z}; },
                    [](PreviewSurface& p, const std::vector<double>& v) { p.specularColor = rgb(v, "specular_color"); })
      .def_property("emissive_color", [](const PreviewSurface& p) { return std::vector<float>{p.emissiveColor.x, p.emissiveColor.y, p.emissiveColor.z}; },
                    [](PreviewSurface& p, const std::vector<double>& v) { p.emissiveColor = rgb(v, "emissive_color"); })
      .def_readwrite("roughness", &PreviewSurface::roughness)
      .def_readwrite("metallic", &PreviewSurface::metallic)
      .def_readwrite("ior", &PreviewSurface::ior)
      .def_readwrite("opacity", &PreviewSurface::opacity)
      .def_readwrite("use_specular_workflow", &PreviewSurface::useSpecularWorkflow)
      .def("evaluate",
           [](const PreviewSurface& p, const std::vector<double>& n, const std::vector<double>& e,
              const std::vector<double>& l) {
             const BrdfTerms b = evalPreviewSurface(p, normalize(vec3(n, "n")),
                                                    normalize(vec3(e, "e")),
                                                    normalize(vec3(l, "l")));
             return py::make_tuple(std::vector<float>{b.diffuse.x, b.diffuse.y, b.diffuse.z},
                                   std::vector<float>{b.specular.x, b.specular.y, b.specular.z});
           },
           "(diffuse, specular) reflected radiance per unit irradiance, cosine included");

  py::class_<Scene>(m, "Scene")
      .def(py::init<>())
      .def("add_mesh", &addMesh, py::arg("points"), py::arg("indices"), py::arg("normals"),
           py::arg("uvs"), py::arg("material") = -1, py::arg("groove_surface") = -1,
           py::arg("triangle_materials") = py::array_t<int32_t>(0),
           "points (N,3) world; indices (T,3); normals (T,3,3) corner normals or empty; "
           "uvs (T,3,2) corner UVs or empty; triangle_materials (T,) or empty")
      .def("add_material", [](Scene& s, const PreviewSurface& p) {
             s.materials.push_back(p);
             return int(s.materials.size()) - 1;
           })
      .def("add_distant_light",
           [](Scene& s, const std::vector<double>& toLight, const std::vector<double>& irradiance,
              float diffuse, float specular) {
             const Vec3d dir = vec3(toLight, "to_light");
             const Rgb e = rgb(irradiance, "irradiance");
             if (const char* err = lightError(dir, e, diffuse, specular)) throw py::value_error(err);
             if (!(length(dir) > 0)) throw py::value_error("to_light: zero direction");
             s.distantLights.push_back({normalize(dir), e, diffuse, specular});
           },
           py::arg("to_light"), py::arg("irradiance"), py::arg("diffuse") = 1.0f,
           py::arg("specular") = 1.0f)
      .def("add_point_light",
           [](Scene& s, const std::vector<double>& position, const std::vector<double>& intensity,
              float diffuse, float specular) {
             const Vec3d p = vec3(position, "position");
             const Rgb e = rgb(intensity, "intensity");
             if (const char* err = lightError(p, e, diffuse, specular)) throw py::value_error(err);
             s.pointLights.push_back({p, e, diffuse, specular});
           },
           py::arg("position"), py::arg("intensity"), py::arg("diffuse") = 1.0f,
           py::arg("specular") = 1.0f)
      .def("set_camera",
           [](Scene& s, const std::vector<std::vector<double>>& camToWorld, bool ortho,
              const std::vector<double>& window, double clipNear, double clipFar) {
             if (camToWorld.size() != 4 || window.size() != 4)
               throw py::value_error("set_camera: expected a 4x4 matrix and 4 window values");
             Camera c;
             for (int i = 0; i < 4; ++i) {
               if (camToWorld[size_t(i)].size() != 4) throw py::value_error("set_camera: 4x4");
               for (int j = 0; j < 4; ++j) c.camToWorld.m[i][j] = camToWorld[size_t(i)][size_t(j)];
             }
             c.orthographic = ortho;
             c.left = window[0]; c.right = window[1]; c.bottom = window[2]; c.top = window[3];
             c.clipNear = clipNear;
             c.clipFar = clipFar;
             if (const char* err = cameraError(c)) throw py::value_error(err);
             s.camera = c;
           },
           py::arg("cam_to_world"), py::arg("orthographic"), py::arg("window"),
           py::arg("near"), py::arg("far"),
           "cam_to_world: USD row-vector matrix; window (left, right, bottom, top) on z=-1 "
           "(perspective) or in scene units (orthographic)")
      .def("camera_ray",
           [](const Scene& s, double sx, double sy) {
             const Ray r = s.camera.generate(sx, sy);
             return py::make_tuple(std::vector<double>{r.org.x, r.org.y, r.org.z},
                                   std::vector<double>{r.dir.x, r.dir.y, r.dir.z}, r.tnear, r.tfar);
           },
           "(origin, direction, tnear, tfar) of the ray through screen (sx, sy) in [0,1]^2, "
           "(0,0) = top-left")
      .def_property_readonly("mesh_count", [](const Scene& s) { return s.meshes.size(); });
}

}  // namespace furrow
