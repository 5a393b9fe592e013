// Groove surfaces and settings from Python, and the per-footprint kernel
// as a pure function for tests (furrow._core.grooves).
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bindings/bindings.h"
#include "grooves/build_groove_surface.h"
#include "grooves/effect_plan.h"
#include "grooves/footprint_kernel.h"
#include "render/integrator.h"
#include "render/rates.h"
#include "scene/scene.h"

namespace py = pybind11;

namespace furrow {

std::vector<Vec2d> toPointList(const DoubleArray& a, const char* name) {
  const std::vector<double> flat = toVector<double>(a, 2, name);
  std::vector<Vec2d> out(flat.size() / 2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {flat[2 * i], flat[2 * i + 1]};
  return out;
}

GrooveSurfaceInput grooveSurfaceInput(const DoubleArray& profilePoints,
                                      const IntArray& profileCounts, const IntArray& facetMaterials,
                                      const DoubleArray& pathPoints, const IntArray& pathCounts,
                                      const IntArray& pathProfiles, const DoubleArray& pathScales,
                                      const IntArray& pathCubic, const IntArray& pathPeriodic,
                                      bool repeat, int surfaceMaterial) {
  GrooveSurfaceInput in;
  in.profilePoints = toPointList(profilePoints, "profile_points");
  in.profileCounts = toVector<int32_t>(profileCounts, 1, "profile_counts");
  in.facetMaterials = toVector<int32_t>(facetMaterials, 1, "facet_materials");
  in.pathPoints = toPointList(pathPoints, "path_points");
  in.pathCounts = toVector<int32_t>(pathCounts, 1, "path_counts");
  in.pathProfiles = toVector<int32_t>(pathProfiles, 1, "path_profiles");
  in.pathScales = toVector<double>(pathScales, 1, "path_scales");
  for (int32_t v : toVector<int32_t>(pathCubic, 1, "path_cubic")) in.pathCubic.push_back(v != 0);
  for (int32_t v : toVector<int32_t>(pathPeriodic, 1, "path_periodic"))
    in.pathPeriodic.push_back(v != 0);
  in.repeat = repeat;
  in.surfaceMaterial = surfaceMaterial;
  return in;
}

namespace {

int addGrooveSurface(Scene& s, const DoubleArray& profilePoints, const IntArray& profileCounts,
                     const IntArray& facetMaterials, const DoubleArray& pathPoints,
                     const IntArray& pathCounts, const IntArray& pathProfiles,
                     const DoubleArray& pathScales, const IntArray& pathCubic,
                     const IntArray& pathPeriodic, std::pair<int, int> grid, bool repeat,
                     int surfaceMaterial, const IntArray& arrayTemplates,
                     const IntArray& arrayCounts, const DoubleArray& arrayDirections,
                     const DoubleArray& arrayPitches, const DoubleArray& arrayPhases,
                     const DoubleArray& copyScales, const IntArray& copyProfiles,
                     const IntArray& pathOpenEnds, const DoubleArray& uvBorder) {
  GrooveSurfaceInput in = grooveSurfaceInput(profilePoints, profileCounts, facetMaterials,
                                             pathPoints, pathCounts, pathProfiles, pathScales,
                                             pathCubic, pathPeriodic, repeat, surfaceMaterial);
  in.arrayTemplates = toVector<int32_t>(arrayTemplates, 1, "array_templates");
  in.arrayCounts = toVector<int32_t>(arrayCounts, 1, "array_counts");
  in.arrayDirections = toPointList(arrayDirections, "array_directions");
  in.arrayPitches = toVector<double>(arrayPitches, 1, "array_pitches");
  in.arrayPhases = toVector<double>(arrayPhases, 1, "array_phases");
  in.copyScales = toVector<double>(copyScales, 1, "copy_scales");
  in.copyProfiles = toVector<int32_t>(copyProfiles, 1, "copy_profiles");
  for (int32_t f : toVector<int32_t>(pathOpenEnds, 1, "path_open_ends")) {
    if (f < 0 || f > 3) throw py::value_error("path_open_ends: values are 0-3 (bit 0 start, bit 1 end)");
    in.pathOpenEnds.push_back(uint8_t(f));
  }
  // Border edges (ax, ay, bx, by), the surface on their left: lines closer
  // than 1e-6 of the border's extent (float32 UVs) are one.
  const std::vector<double> border = toVector<double>(uvBorder, 4, "uv_border");
  double extent = 1;
  for (size_t i = 0; i + 3 < border.size(); i += 4) {
    in.borderA.push_back({border[i], border[i + 1]});
    in.borderB.push_back({border[i + 2], border[i + 3]});
    for (size_t k = 0; k < 4; ++k) extent = std::max(extent, std::abs(border[i + k]));
  }
  in.borderTolerance = 1e-6 * extent;
  in.gridU = grid.first;
  in.gridV = grid.second;
  try {
    s.grooveSurfaces.push_back(buildGrooveSurface(in));
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  return int(s.grooveSurfaces.size()) - 1;
}

void setGrooveSettings(Scene& s, const std::vector<std::string>& disabled, double tolerance,
                       int maxOversampling, const std::string& filter, int maxDepth,
                       bool periodicRuns, const std::string& section5Footprint,
                       int glossyDirections) {
  GrooveSettings g;
  for (const std::string& name : disabled) {
    Effect e;
    if (!effectFromName(name, e)) throw py::value_error("unknown effect '" + name + "'");
    g.allowed[size_t(e)] = false;
  }
  if (!(tolerance > 0)) throw py::value_error("oversampling tolerance must be > 0");
  if (maxOversampling < 1 || maxOversampling > 64)
    throw py::value_error("max oversampling must be between 1 and 64");
  if (filter == "largestAxis") g.filter = FootprintFilter::LargestAxis;
  else if (filter == "parallelogram") g.filter = FootprintFilter::Parallelogram;
  else throw py::value_error("footprint filter must be largestAxis or parallelogram");
  if (maxDepth < 0 || maxDepth > kMaxBounceDepth)
    throw py::value_error("max depth must be between 0 and " + std::to_string(kMaxBounceDepth));
  g.oversamplingTolerance = tolerance;
  g.maxOversampling = maxOversampling;
  g.maxDepth = maxDepth;
  if (glossyDirections < 0 || glossyDirections > kMaxGlossyDirections)
    throw py::value_error("glossy directions must be between 0 and " +
                          std::to_string(kMaxGlossyDirections));
  g.glossyDirections = glossyDirections;
  g.periodicRuns = periodicRuns;
  if (section5Footprint == "polygon") g.section5Footprint = Section5Footprint::Polygon;
  else if (section5Footprint == "segments") g.section5Footprint = Section5Footprint::Segments;
  else throw py::value_error("section-5 footprint must be polygon or segments");
  s.grooveSettings = g;
}

Vec2d v2(const std::vector<double>& v, const char* n) {
  if (v.size() != 2) throw py::value_error(std::string(n) + ": expected 2 values");
  return {v[0], v[1]};
}
Vec3d v3(const std::vector<double>& v, const char* n) {
  if (v.size() != 3) throw py::value_error(std::string(n) + ": expected 3 values");
  return normalize(Vec3d{v[0], v[1], v[2]});
}

// The kernel alone on one footprint: returns None when no groove is found,
// else a dict of per-facet arrays (normal, material, ground, r_view, r_lit).
py::object evaluateFootprintPy(const Scene& s, int surface, const std::vector<double>& F,
                               const std::vector<double>& A1, const std::vector<double>& A2,
                               const std::vector<double>& E,
                               const std::vector<std::vector<double>>& lights,
                               const std::string& filter, double filterWidth) {
  if (surface < 0 || size_t(surface) >= s.grooveSurfaces.size())
    throw py::index_error("no such groove surface");
  if (lights.size() > size_t(kMaxKernelLights)) throw py::value_error("too many lights");
  std::vector<Vec3d> L;
  for (const auto& l : lights) L.push_back(v3(l, "light"));
  GrooveQuery q;
  q.F = v2(F, "F");
  q.A1 = v2(A1, "A1");
  q.A2 = v2(A2, "A2");
  q.E = v3(E, "E");
  q.L = L.data();
  q.lightCount = int(L.size());
  const PixelFilter pixelFilter = pixelFilterArg(filter, filterWidth);
  q.filter = pixelFilter.kind == PixelFilterKind::Box ? nullptr : &pixelFilter;
  const GrooveSurface& g = s.grooveSurfaces[size_t(surface)];
  // The scene's materials' optics, as a render has them (section 6).
  GrooveSettings settings = s.grooveSettings;
  settings.optics = materialOptics(s);
  EffectPlan plan = planEffects(s.grooveSurfaces, L.size(), settings);
  planIndirect(plan, s, settings);
  restrictOptics(settings.optics, plan);
  GrooveScratch scratch;
  GrooveCounters counters;
  if (!evaluateFootprint(g, settings, plan, q, scratch, counters)) return py::none();
  const size_t n = scratch.facets.size(), nl = L.size();
  py::array_t<double> normal({n, size_t(3)}), rView(n), rLit({n, nl});
  py::array_t<int32_t> material(n);
  py::array_t<bool> ground(n);
  for (size_t i = 0; i < n; ++i) {
    const FacetContribution& f = scratch.facets[i];
    normal.mutable_at(i, 0) = f.normal.x;
    normal.mutable_at(i, 1) = f.normal.y;
    normal.mutable_at(i, 2) = f.normal.z;
    material.mutable_at(i) = f.material;
    ground.mutable_at(i) = f.ground;
    rView.mutable_at(i) = f.rView;
    for (size_t k = 0; k < nl; ++k) rLit.mutable_at(i, k) = scratch.rLit[size_t(f.litOffset) + k];
  }
  py::dict d;
  d["normal"] = normal;
  d["material"] = material;
  d["ground"] = ground;
  d["r_view"] = rView;
  d["r_lit"] = rLit;
  d["grooves_found"] = counters.grooves;
  d["masking_sweeps"] = counters.maskingSweeps;
  d["shadow_sweeps"] = counters.shadowSweeps;
  d["sub_footprints"] = counters.subFootprints;
  d["section5_footprints"] = counters.section5Footprints;
  d["section5_segment_footprints"] = counters.section5SegmentFootprints;
  // Section 6: the parts that leave the surface (texture-space direction,
  // weight, bounces, and 6.2's strip: centre, unit direction across it,
  // half-width, negative when not recorded) and the counters of the beams.
  py::list escapes;
  for (const BeamEscape& e : scratch.beams.escapes)
    escapes.append(py::make_tuple(py::make_tuple(e.dir.x, e.dir.y, e.dir.z),
                                  py::make_tuple(e.weight.x, e.weight.y, e.weight.z), e.depth,
                                  py::make_tuple(e.at.x, e.at.y),
                                  py::make_tuple(e.across.x, e.across.y), e.halfWidth));
  d["escapes"] = escapes;
  d["beam_hits"] = scratch.beams.hits.size();
  d["beams"] = counters.beams;
  d["sections_widened"] = counters.sectionsWidened;
  d["periodic_runs"] = counters.periodicRuns;
  d["periodic_copies"] = counters.periodicCopies;
  return d;
}

// Benchmark: the kernel on N footprints (rows F.u F.v A1.u A1.v A2.u A2.v)
// seen from E and lit by `lights`; returns (seconds, footprints with
// grooves, grooves found), timed after an untimed pass when warm_up.
py::tuple kernelRate(const Scene& s, int surface, const DoubleArray& footprints,
                     const std::vector<double>& E, const std::vector<std::vector<double>>& lights,
                     int threads, bool warmUp) {
  if (surface < 0 || size_t(surface) >= s.grooveSurfaces.size())
    throw py::index_error("no such groove surface");
  if (lights.size() > size_t(kMaxKernelLights)) throw py::value_error("too many lights");
  const std::vector<double> f = toVector<double>(footprints, 6, "footprints");
  std::vector<Vec3d> L;
  for (const auto& l : lights) L.push_back(v3(l, "light"));
  std::vector<GrooveQuery> queries(f.size() / 6);
  for (size_t i = 0; i < queries.size(); ++i) {
    GrooveQuery& q = queries[i];
    q.F = {f[6 * i], f[6 * i + 1]};
    q.A1 = {f[6 * i + 2], f[6 * i + 3]};
    q.A2 = {f[6 * i + 4], f[6 * i + 5]};
    q.E = v3(E, "E");
    q.L = L.data();
    q.lightCount = int(L.size());
    q.facetHeights = !L.empty();  // as a render asks (grooved_shading.cpp: cast shadows)
  }
  uint64_t with = 0, grooves = 0;
  double seconds;
  {
    py::gil_scoped_release release;
    seconds = evaluateFootprints(s, surface, queries, threads, with, grooves, warmUp);
  }
  return py::make_tuple(seconds, with, grooves);
}

}  // namespace

void bindGrooves(py::module_& m) {
  m.def("kernel_rate", &kernelRate, py::arg("scene"), py::arg("surface"), py::arg("footprints"),
        py::arg("E"), py::arg("lights") = std::vector<std::vector<double>>{},
        py::arg("threads") = 0, py::arg("warm_up") = false,
        "Benchmark the per-footprint kernel: (seconds, with_grooves, grooves_found)");
  m.def(
      "primary_ray_rate",
      [](const Scene& s, int width, int height, int threads) {
        uint64_t hits = 0;
        double seconds;
        {
          py::gil_scoped_release release;
          seconds = tracePrimaryRays(s, width, height, threads, hits);
        }
        return py::make_tuple(seconds, hits);
      },
      py::arg("scene"), py::arg("width"), py::arg("height"), py::arg("threads") = 0,
      "Benchmark raw Embree primary rays, no shading: (seconds, hits)");
  m.def("add_groove_surface", &addGrooveSurface, py::arg("scene"), py::arg("profile_points"),
        py::arg("profile_counts"), py::arg("facet_materials"), py::arg("path_points"),
        py::arg("path_counts"), py::arg("path_profiles"), py::arg("path_scales"),
        py::arg("path_cubic"), py::arg("path_periodic"), py::arg("grid") = std::pair<int, int>{0, 0},
        py::arg("repeat") = false, py::arg("surface_material") = -1,
        py::arg("array_templates") = IntArray(0), py::arg("array_counts") = IntArray(0),
        py::arg("array_directions") = DoubleArray(0), py::arg("array_pitches") = DoubleArray(0),
        py::arg("array_phases") = DoubleArray(0), py::arg("copy_scales") = DoubleArray(0),
        py::arg("copy_profiles") = IntArray(0), py::arg("path_open_ends") = IntArray(0),
        py::arg("uv_border") = DoubleArray(0),
        "Add a grooved surface's data (section 3); returns its index for add_mesh. Path "
        "vertices and scales are stored in float32, the schema's precision. Procedural "
        "arrays: per array its template path index, count, direction (n, 2), pitch and "
        "phase; per copy its scale factor and profile. path_open_ends: per path (or empty), "
        "bit 0 its start, bit 1 its end lies on the base mesh's UV border (no end there; "
        "for a template, every copy's). uv_border: the base mesh's UV border edges (n, 4) as "
        "(a, b), the surface on their left; a convex border bounds where facets exist");
  m.def(
      "groove_surface_bytes",
      [](const Scene& s, int surface) {
        if (surface < 0 || size_t(surface) >= s.grooveSurfaces.size())
          throw py::index_error("no such groove surface");
        return s.grooveSurfaces[size_t(surface)].memoryBytes();
      },
      py::arg("scene"), py::arg("surface"),
      "Bytes of one surface's groove representation (what --stats sums as memory_bytes.grooves)");
  m.def("set_groove_settings", &setGrooveSettings, py::arg("scene"), py::arg("disabled") = std::vector<std::string>{},
        py::arg("oversampling_tolerance") = 0.25, py::arg("max_oversampling") = 4,
        py::arg("footprint_filter") = "parallelogram", py::arg("max_depth") = 8,
        py::arg("periodic_runs") = true, py::arg("section5_footprint") = "polygon",
        py::arg("glossy_directions") = 0,
        "periodic_runs=False: a uniform array's copies copy by copy (the exact reference of "
        "the once-per-period integration); section5_footprint: polygon (areas, the default) "
        "or segments (the paper's two axes with Jones-Perry weighting, 5.6); "
        "glossy_directions: directions sampled per glossy lobe at a chain's first bounce "
        "(section 6.3, 0 = off)");
  m.def("evaluate_footprint", &evaluateFootprintPy, py::arg("scene"), py::arg("surface"),
        py::arg("F"), py::arg("A1"), py::arg("A2"), py::arg("E"),
        py::arg("lights") = std::vector<std::vector<double>>{}, py::arg("filter") = "box",
        py::arg("filter_width") = 0.0,
        "Run the per-footprint groove kernel (section 4) in texture space; filter: the "
        "pixel filter weighing the footprint (A1, A2 span its support; box: uniform)");
}

}  // namespace furrow
