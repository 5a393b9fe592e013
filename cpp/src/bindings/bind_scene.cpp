#include <pybind11/stl.h>

#include <algorithm>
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

using IntArray = py::array_t<int32_t, py::array::c_style | py::array::forcecast>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

Xform xform(const std::vector<std::vector<double>>& m, const char* name) {
  if (m.size() != 4) throw py::value_error(std::string(name) + ": expected a 4x4 matrix");
  Xform x;
  for (int i = 0; i < 4; ++i) {
    if (m[size_t(i)].size() != 4) throw py::value_error(std::string(name) + ": expected 4x4");
    for (int j = 0; j < 4; ++j) x.m[i][j] = m[size_t(i)][size_t(j)];
  }
  return x;
}

void checkIndices(const std::vector<uint32_t>& idx, size_t n, const char* name) {
  for (uint32_t i : idx)
    if (i >= n) throw py::value_error(std::string(name) + ": index out of range");
}

int addMesh(Scene& s, const FloatArray& points, const UIntArray& indices,
            const FloatArray& normals, const FloatArray& uvs, int material, int grooveSurface,
            const IntArray& triMaterials, const FloatArray& colors, int prototype,
            const UIntArray& faceCounts, const UIntArray& uvIndices, const UIntArray& creaseEdges,
            const FloatArray& creaseWeights, const UIntArray& cornerVertices,
            const FloatArray& cornerWeights, const UIntArray& holes, int boundaryMode) {
  Mesh m;
  m.points = toVector<float>(points, 3, "points");
  m.faceCounts = toVector<uint32_t>(faceCounts, 1, "face_counts");
  m.indices = toVector<uint32_t>(indices, m.subdivision() ? 1 : 3, "indices");
  m.normals = toVector<float>(normals, 9, "normals");
  m.uvs = toVector<float>(uvs, m.subdivision() ? 2 : 6, "uvs");
  m.colors = toVector<float>(colors, 3, "colors");
  const size_t nv = m.points.size() / 3;
  checkIndices(m.indices, nv, "indices");
  if (m.subdivision()) {
    size_t total = 0;
    for (uint32_t c : m.faceCounts) total += c;
    if (total != m.indices.size())
      throw py::value_error("face_counts: do not add up to the number of indices");
    m.uvIndices = toVector<uint32_t>(uvIndices, 1, "uv_indices");
    if (!m.uvIndices.empty() && m.uvIndices.size() != m.indices.size())
      throw py::value_error("uv_indices: expected one per face vertex");
    checkIndices(m.uvIndices, m.uvs.size() / 2, "uv_indices");
    m.creaseEdges = toVector<uint32_t>(creaseEdges, 2, "crease_edges");
    m.creaseWeights = toVector<float>(creaseWeights, 1, "crease_weights");
    m.cornerVertices = toVector<uint32_t>(cornerVertices, 1, "corner_vertices");
    m.cornerWeights = toVector<float>(cornerWeights, 1, "corner_weights");
    m.holes = toVector<uint32_t>(holes, 1, "holes");
    if (m.creaseWeights.size() * 2 != m.creaseEdges.size() ||
        m.cornerWeights.size() != m.cornerVertices.size())
      throw py::value_error("creases and corners need one weight each");
    checkIndices(m.creaseEdges, nv, "crease_edges");
    checkIndices(m.cornerVertices, nv, "corner_vertices");
    checkIndices(m.holes, m.faceCounts.size(), "holes");
    if (boundaryMode < RTC_SUBDIVISION_MODE_NO_BOUNDARY || boundaryMode > RTC_SUBDIVISION_MODE_PIN_ALL)
      throw py::value_error("boundary_mode: not an Embree subdivision mode");
    m.boundaryMode = boundaryMode;
    if (grooveSurface >= 0) throw py::value_error("groove_surface: needs a triangle mesh");
  } else {
    const size_t nt = m.triangleCount();
    if (!m.normals.empty() && m.normals.size() != nt * 9)
      throw py::value_error("normals: expected 9 floats per triangle");
    if (!m.uvs.empty() && m.uvs.size() != nt * 6)
      throw py::value_error("uvs: expected 6 floats per triangle");
  }
  const size_t np = m.primitiveCount();
  if (!m.colors.empty() && m.colors.size() != 3 && m.colors.size() != np * 3 &&
      (m.subdivision() || m.colors.size() != np * 9))
    throw py::value_error("colors: expected 3, 3 per primitive or 9 per triangle");
  for (float f : m.points)
    if (!std::isfinite(f)) throw py::value_error("points: non-finite coordinate");
  m.material = material;
  m.grooveSurface = grooveSurface;
  m.triangleMaterials = toVector<int32_t>(triMaterials, 1, "triangle_materials");
  if (!m.triangleMaterials.empty() && m.triangleMaterials.size() != np)
    throw py::value_error("triangle_materials: expected one per primitive");
  for (int32_t id : m.triangleMaterials)
    if (id < -1 || id >= int32_t(s.materials.size()))
      throw py::value_error("triangle_materials: material index out of range");
  if (grooveSurface < -1 || grooveSurface >= int(s.grooveSurfaces.size()))
    throw py::value_error("groove_surface: index out of range");
  if (prototype < -1 || prototype >= int(s.prototypes.size()))
    throw py::value_error("prototype: index out of range");
  const int id = int(s.meshes.size());
  s.meshes.push_back(std::move(m));
  (prototype < 0 ? s.worldMeshes : s.prototypes[size_t(prototype)].meshes).push_back(id);
  return id;
}

double linearDeterminant(const Xform& x) {
  const double(&m)[4][4] = x.m;
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

// The inverse transpose of a row-vector matrix's linear part, for normals.
void normalMatrix(const Xform& x, double out[3][3]) {
  const double(&m)[4][4] = x.m;
  const double det = linearDeterminant(x);
  if (!(std::abs(det) > 1e-300)) throw py::value_error("instance transform is singular");
  // n' = n L^-T in the row-vector convention = cofactor(L) n / det.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      out[j][i] = (m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]) / det;
    }
}

// Returns the instances placed: a zero scale hides an instance (pipelines
// scale instances to 0 to cull them, and Storm draws nothing there), so a
// singular matrix is skipped, not refused.
int addInstances(Scene& s, int prototype, const DoubleArray& matrices) {
  if (prototype < 0 || prototype >= int(s.prototypes.size()))
    throw py::value_error("prototype: index out of range");
  if (matrices.size() % 16 != 0) throw py::value_error("matrices: expected (N, 4, 4)");
  const double* d = matrices.data();
  int placed = 0;
  for (size_t k = 0; k < size_t(matrices.size()) / 16; ++k) {
    Instance inst;
    inst.prototype = prototype;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        inst.toWorld.m[i][j] = d[k * 16 + size_t(i) * 4 + size_t(j)];
        if (!std::isfinite(inst.toWorld.m[i][j]))
          throw py::value_error("matrices: non-finite value");
      }
    if (!(std::abs(linearDeterminant(inst.toWorld)) > 1e-300)) continue;
    normalMatrix(inst.toWorld, inst.normalToWorld);
    s.instances.push_back(inst);
    ++placed;
  }
  return placed;
}

// Placement, radiance, lobes and ShapingAPI shared by the area lights.
LightBase lightBase(const std::vector<std::vector<double>>& toWorld,
                    const std::vector<double>& radiance, float diffuse, float specular,
                    double coneAngle, double coneSoftness, double focus) {
  LightBase b;
  b.toWorld = xform(toWorld, "to_world");
  b.radiance = rgb(radiance, "radiance");
  b.diffuse = diffuse;
  b.specular = specular;
  b.shaping.axis = normalize(b.toWorld.vector({0, 0, -1}));
  if (coneAngle < 180) {
    const double outer = coneAngle * kPi / 180;
    b.shaping.cosOuter = std::cos(outer);
    b.shaping.cosInner = std::cos(outer * (1 - std::clamp(coneSoftness, 0.0, 1.0)));
    if (!(b.shaping.cosInner > b.shaping.cosOuter)) b.shaping.cosInner = b.shaping.cosOuter + 1e-9;
  }
  b.shaping.focus = std::max(0.0, focus);
  return b;
}

#define FURROW_LIGHT_ARGS                                                                 \
  py::arg("to_world"), py::arg("radiance"), py::arg("diffuse") = 1.0f,                  \
      py::arg("specular") = 1.0f, py::arg("cone_angle") = 180.0,                        \
      py::arg("cone_softness") = 0.0, py::arg("focus") = 0.0

TextureInput textureInput(Scene& s, const std::string& source, const std::string& file,
                          int firstChannel, int channels, const std::vector<double>& scale,
                          const std::vector<double>& bias, const std::vector<double>& fallback,
                          int wrapS, int wrapT, bool srgb, const std::vector<double>& xf) {
  TextureInput in;
  if (source == "displayColor") {
    in.source = InputSource::DisplayColor;  // evaluateInput reads it without the cache
  } else if (source == "texture") {
    if (!s.textures) s.textures = std::make_shared<TextureCache>();
    in.texture = s.textures->add(file);
  } else {
    throw py::value_error("source: 'texture' or 'displayColor'");
  }
  if (firstChannel < 0 || channels < 1 || firstChannel + channels > 4 || channels == 2)
    throw py::value_error("channels: 1 or 3 of r, g, b, a");
  in.firstChannel = firstChannel;
  in.channels = channels;
  if (scale.size() != 4 || bias.size() != 4 || fallback.size() != 4 || xf.size() != 6)
    throw py::value_error("scale, bias, fallback: 4 values; transform: 6");
  for (int i = 0; i < 4; ++i) {
    in.scale[i] = float(scale[size_t(i)]);
    in.bias[i] = float(bias[size_t(i)]);
    in.fallback[i] = float(fallback[size_t(i)]);
  }
  for (int i = 0; i < 6; ++i) in.xf[i] = xf[size_t(i)];
  in.wrapS = wrapS;
  in.wrapT = wrapT;
  in.srgb = srgb;
  return in;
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
           py::arg("colors") = py::array_t<float>(0), py::arg("prototype") = -1,
           py::arg("face_counts") = py::array_t<uint32_t>(0),
           py::arg("uv_indices") = py::array_t<uint32_t>(0),
           py::arg("crease_edges") = py::array_t<uint32_t>(0),
           py::arg("crease_weights") = py::array_t<float>(0),
           py::arg("corner_vertices") = py::array_t<uint32_t>(0),
           py::arg("corner_weights") = py::array_t<float>(0),
           py::arg("holes") = py::array_t<uint32_t>(0), py::arg("boundary_mode") = 2,
           "Triangle mesh: points (N,3); indices (T,3); normals (T,3,3) corner normals or "
           "empty; uvs (T,3,2) corner UVs or empty; triangle_materials (T,) or empty; colors "
           "(displayColor) 3, 3 per triangle or (T,3,3). With face_counts: a Catmull-Clark "
           "subdivision cage (indices: face vertices; uvs (K,2) with uv_indices per face "
           "vertex; creases, corners, holes; boundary_mode an RTCSubdivisionMode). "
           "prototype: the Prototype it belongs to (points in its space), -1 = the world. "
           "Returns the mesh index.")
      .def("add_prototype", [](Scene& s) {
             s.prototypes.emplace_back();
             return int(s.prototypes.size()) - 1;
           }, "A new, empty prototype; meshes join it with add_mesh(prototype=...)")
      .def("add_instances", &addInstances, py::arg("prototype"), py::arg("matrices"),
           "Place a prototype N times: matrices (N,4,4), USD row-vector convention; "
           "singular ones (a zero scale) are skipped. Returns the instances placed")
      .def_property_readonly("instance_count", [](const Scene& s) { return s.instances.size(); })
      .def("add_texture_input",
           [](Scene& s, const std::string& source, const std::string& file, int firstChannel,
              int channels, const std::vector<double>& scale, const std::vector<double>& bias,
              const std::vector<double>& fallback, int wrapS, int wrapT, bool srgb,
              const std::vector<double>& xf) {
             s.textureInputs.push_back(textureInput(s, source, file, firstChannel, channels,
                                                    scale, bias, fallback, wrapS, wrapT, srgb, xf));
             return int(s.textureInputs.size()) - 1;
           },
           py::arg("source"), py::arg("file") = "", py::arg("first_channel") = 0,
           py::arg("channels") = 3, py::arg("scale") = std::vector<double>{1, 1, 1, 1},
           py::arg("bias") = std::vector<double>{0, 0, 0, 0},
           py::arg("fallback") = std::vector<double>{0, 0, 0, 1}, py::arg("wrap_s") = 3,
           py::arg("wrap_t") = 3, py::arg("srgb") = false,
           py::arg("transform") = std::vector<double>{1, 0, 0, 1, 0, 0},
           "A connected input: source 'texture' (file through OpenImageIO's TextureSystem; "
           "wrap as OIIO::TextureOpt::Wrap; transform (a, b, c, d, e, f): st' = (a b; c d) st + "
           "(e f)) or 'displayColor' (the mesh's primvar, else fallback). Returns its index.")
      .def("set_material_inputs",
           [](Scene& s, int material, const py::dict& inputs, float opacityThreshold) {
             if (material < 0 || material >= int(s.materials.size()))
               throw py::value_error("material: index out of range");
             MaterialInputs mi;
             mi.opacityThreshold = opacityThreshold;
             for (auto item : inputs) {
               const std::string name = py::str(item.first);
               const int idx = item.second.cast<int>();
               if (idx < 0 || idx >= int(s.textureInputs.size()))
                 throw py::value_error("set_material_inputs: input index out of range");
               int* slot = name == "diffuseColor"    ? &mi.diffuseColor
                           : name == "emissiveColor" ? &mi.emissiveColor
                           : name == "specularColor" ? &mi.specularColor
                           : name == "roughness"     ? &mi.roughness
                           : name == "metallic"      ? &mi.metallic
                           : name == "opacity"       ? &mi.opacity
                           : name == "normal"        ? &mi.normal
                                                     : nullptr;
               if (!slot) throw py::value_error("set_material_inputs: unknown input " + name);
               *slot = idx;
             }
             s.materialInputs.resize(s.materials.size());
             s.materialInputs[size_t(material)] = mi;
           },
           py::arg("material"), py::arg("inputs"), py::arg("opacity_threshold") = 0.0f,
           "inputs: UsdPreviewSurface input name -> add_texture_input index")
      .def("add_material", [](Scene& s, const PreviewSurface& p) {
             s.materials.push_back(p);
             return int(s.materials.size()) - 1;
           })
      .def("set_material",
           [](Scene& s, int id, const PreviewSurface& p) {
             if (id < 0 || id >= int(s.materials.size()))
               throw py::value_error("material: index out of range");
             s.materials[size_t(id)] = p;
           })
      .def("add_distant_light",
           [](Scene& s, const std::vector<double>& toLight, const std::vector<double>& irradiance,
              float diffuse, float specular, double angle) {
             const Vec3d dir = vec3(toLight, "to_light");
             const Rgb e = rgb(irradiance, "irradiance");
             if (const char* err = lightError(dir, e, diffuse, specular)) throw py::value_error(err);
             if (!(length(dir) > 0)) throw py::value_error("to_light: zero direction");
             if (!(angle >= 0 && angle <= 180)) throw py::value_error("angle: 0 to 180 degrees");
             DistantLight l{normalize(dir), e, diffuse, specular};
             l.cosHalfAngle = std::cos(angle * kPi / 360.0);
             s.distantLights.push_back(l);
           },
           py::arg("to_light"), py::arg("irradiance"), py::arg("diffuse") = 1.0f,
           py::arg("specular") = 1.0f, py::arg("angle") = 0.0,
           "angle: the disc's angular diameter in degrees (soft shadows); 0 = sharp")
      .def("add_point_light",
           [](Scene& s, const std::vector<double>& position, const std::vector<double>& intensity,
              float diffuse, float specular, const std::vector<std::vector<double>>& toWorld,
              double coneAngle, double coneSoftness, double focus) {
             const Vec3d p = vec3(position, "position");
             const Rgb e = rgb(intensity, "intensity");
             if (const char* err = lightError(p, e, diffuse, specular)) throw py::value_error(err);
             PointLight l{p, e, diffuse, specular, {}};
             if (!toWorld.empty())
               l.shaping = lightBase(toWorld, {0, 0, 0}, 1, 1, coneAngle, coneSoftness, focus).shaping;
             s.pointLights.push_back(l);
           },
           py::arg("position"), py::arg("intensity"), py::arg("diffuse") = 1.0f,
           py::arg("specular") = 1.0f,
           py::arg("to_world") = std::vector<std::vector<double>>{},
           py::arg("cone_angle") = 180.0, py::arg("cone_softness") = 0.0, py::arg("focus") = 0.0)
      .def("add_sphere_light",
           [](Scene& s, const std::vector<std::vector<double>>& toWorld, const std::vector<double>& L,
              float kd, float ks, double cone, double soft, double focus, double radius) {
             SphereLight l;
             static_cast<LightBase&>(l) = lightBase(toWorld, L, kd, ks, cone, soft, focus);
             l.centre = l.toWorld.point({0, 0, 0});
             l.radius = radius;
             s.sphereLights.push_back(l);
           },
           FURROW_LIGHT_ARGS, py::arg("radius"), "radius: world units")
      .def("add_rect_light",
           [](Scene& s, const std::vector<std::vector<double>>& toWorld, const std::vector<double>& L,
              float kd, float ks, double cone, double soft, double focus, double w, double h) {
             RectLight l;
             static_cast<LightBase&>(l) = lightBase(toWorld, L, kd, ks, cone, soft, focus);
             l.width = w;
             l.height = h;
             s.rectLights.push_back(l);
           },
           FURROW_LIGHT_ARGS, py::arg("width"), py::arg("height"))
      .def("add_disk_light",
           [](Scene& s, const std::vector<std::vector<double>>& toWorld, const std::vector<double>& L,
              float kd, float ks, double cone, double soft, double focus, double radius) {
             DiskLight l;
             static_cast<LightBase&>(l) = lightBase(toWorld, L, kd, ks, cone, soft, focus);
             l.radius = radius;
             s.diskLights.push_back(l);
           },
           FURROW_LIGHT_ARGS, py::arg("radius"))
      .def("add_cylinder_light",
           [](Scene& s, const std::vector<std::vector<double>>& toWorld, const std::vector<double>& L,
              float kd, float ks, double cone, double soft, double focus, double radius,
              double length) {
             CylinderLight l;
             static_cast<LightBase&>(l) = lightBase(toWorld, L, kd, ks, cone, soft, focus);
             l.radius = radius;
             l.length = length;
             s.cylinderLights.push_back(l);
           },
           FURROW_LIGHT_ARGS, py::arg("radius"), py::arg("length"))
      .def("add_dome_light",
           [](Scene& s, const std::vector<std::vector<double>>& toWorld, const std::vector<double>& L,
              float kd, float ks, const std::string& texture, bool visible) {
             DomeLight d;
             d.toWorld = xform(toWorld, "to_world");
             double inv[3][3];
             normalMatrix(d.toWorld, inv);  // the inverse of the linear part
             for (int i = 0; i < 3; ++i)
               for (int j = 0; j < 3; ++j) d.toLocal.m[i][j] = inv[i][j];
             d.radiance = rgb(L, "radiance");
             d.diffuse = kd;
             d.specular = ks;
             d.visible = visible;
             if (!texture.empty()) {
               py::gil_scoped_release release;
               d.loadTexture(texture);
             }
             s.domeLights.push_back(std::move(d));
           },
           py::arg("to_world"), py::arg("radiance"), py::arg("diffuse") = 1.0f,
           py::arg("specular") = 1.0f, py::arg("texture") = "", py::arg("visible") = true,
           "texture: a lat-long image (linear), scaled by radiance; visible: seen as the "
           "background")
      .def("set_camera",
           [](Scene& s, const std::vector<std::vector<double>>& camToWorld, bool ortho,
              const std::vector<double>& window, double clipNear, double clipFar,
              double lensRadius, double focusDistance) {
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
             if (!(lensRadius >= 0) || !(focusDistance > 0))
               throw py::value_error("set_camera: lens radius >= 0 and focus distance > 0");
             c.lensRadius = ortho ? 0.0 : lensRadius;
             c.focusDistance = focusDistance;
             if (const char* err = cameraError(c)) throw py::value_error(err);
             s.camera = c;
           },
           py::arg("cam_to_world"), py::arg("orthographic"), py::arg("window"),
           py::arg("near"), py::arg("far"), py::arg("lens_radius") = 0.0,
           py::arg("focus_distance") = 1.0,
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
