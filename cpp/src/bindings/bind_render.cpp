#include <pybind11/stl.h>

#include <array>
#include <atomic>

#include "bindings/bindings.h"
#include "io/image_output.h"
#include "render/renderer.h"

namespace py = pybind11;

namespace furrow {

namespace {

// One render's stop request: Python's signal handling cancels it from the
// main thread while a worker thread renders with the GIL released
// (furrow.interrupts.run_interruptible).
struct CancelToken {
  std::atomic<bool> flag{false};
};

py::dict countersDict(const RenderResult& r) {
  const GrooveCounters& g = r.grooveCounters;
  const double withGrooves = double(g.footprintsWithGrooves);
  py::dict c;
  c["primary_rays"] = r.counters.primaryRays;
  c["hits"] = r.counters.hits;
  c["shadow_rays"] = r.counters.shadowRays;
  c["scene_rays"] = r.counters.sceneRays;
  c["escapes_sampled"] = r.counters.escapesSampled;
  c["refined_pixels"] = r.counters.refinedPixels;
  c["edge_pixels"] = r.counters.edgePixels;
  c["border_pixels"] = r.counters.borderPixels;
  c["notch_hits"] = r.counters.notchHits;
  c["footprints_shaded"] = g.footprints;
  c["footprints_with_grooves"] = g.footprintsWithGrooves;
  c["mean_grooves_per_footprint"] = withGrooves > 0 ? double(g.grooves) / withGrooves : 0.0;
  c["mean_facets_per_footprint"] = withGrooves > 0 ? double(g.facets) / withGrooves : 0.0;
  c["footprints_with_intersection_or_end"] = g.intersectionOrEnd;
  c["masking_sweeps"] = g.maskingSweeps;
  c["shadow_sweeps"] = g.shadowSweeps;
  c["light_samples_below_surface"] = g.lightsBelow;
  c["peak_enlargements"] = g.peakEnlargements;
  c["oversampled_footprints"] = g.oversampledFootprints;
  c["sub_footprints"] = g.subFootprints;
  // Section 5: footprints on the polygon path and the work done there.
  c["section5_footprints"] = g.section5Footprints;
  c["section5_fallbacks"] = g.section5Fallbacks;
  c["border_footprints"] = g.borderFootprints;
  c["border_fallbacks"] = g.borderFallbacks;
  c["off_surface_rays"] = g.offSurfaceRays;
  c["section5_segment_footprints"] = g.section5SegmentFootprints;
  c["crossings"] = g.crossings;
  c["intersected_ends"] = g.intersectedEnds;
  c["isolated_ends"] = g.isolatedEnds;
  c["corners"] = g.corners;
  c["sections_subtracted"] = g.sectionsSubtracted;
  c["polygon_clips"] = g.polygonClips;
  c["line_sections"] = g.lineSections;
  c["wall_faces"] = g.wallFaces;
  c["polygon_maskings"] = g.polygonMaskings;
  c["polygon_shadowings"] = g.polygonShadowings;
  c["face_cache_hits"] = g.faceCacheHits;
  c["face_cache_misses"] = g.faceCacheMisses;
  c["beams"] = g.beams;
  c["glossy_directions"] = g.glossyDirections;
  c["beam_escapes"] = g.beamEscapes;
  c["beams_beyond_section"] = g.beamsBeyondSection;
  c["beams_negligible"] = g.beamsNegligible;
  c["beams_truncated"] = g.beamsTruncated;
  c["beams_approximated"] = g.beamsApproximated;
  c["sections_widened"] = g.sectionsWidened;
  c["periodic_runs"] = g.periodicRuns;
  c["periodic_copies"] = g.periodicCopies;
  c["inside_views"] = g.insideViews;
  c["facet_shadow_rays"] = g.facetShadowRays;  // of shadow_rays
  c["depth_exhausted"] = g.depthExhausted;
  c["depth_reached"] = g.depthReached;
  return c;
}

py::dict effectsDict(const EffectPlan& plan) {
  py::dict d;
  for (int i = 0; i < kEffectCount; ++i) {
    py::dict e;
    e["enabled"] = plan.on[size_t(i)];
    e["reason"] = plan.reason[size_t(i)];
    d[effectName(Effect(i))] = e;
  }
  return d;
}

// An AOV buffer as an (H, W) or (H, W, k) float32 array.
py::array_t<float> aovArray(const std::vector<float>& v, int width, int height) {
  const py::ssize_t k = py::ssize_t(v.size()) / (py::ssize_t(width) * height);
  py::array_t<float> a = k == 1 ? py::array_t<float>({height, width})
                                : py::array_t<float>({py::ssize_t(height), py::ssize_t(width), k});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// Python values -> EXR header attributes: str, int, float, or 16 numbers
// (a 4x4 matrix, rows).
std::vector<ExrAttribute> exrAttributes(const py::dict& attrs) {
  std::vector<ExrAttribute> out;
  for (const auto& item : attrs) {
    ExrAttribute a;
    a.name = py::cast<std::string>(item.first);
    py::handle v = item.second;
    if (py::isinstance<py::str>(v)) {
      a.text = py::cast<std::string>(v);
    } else if (py::isinstance<py::bool_>(v) || py::isinstance<py::int_>(v)) {
      a.kind = ExrAttribute::Kind::Int;
      a.number = double(py::cast<long long>(v));
    } else if (py::isinstance<py::float_>(v)) {
      a.kind = ExrAttribute::Kind::Float;
      a.number = py::cast<double>(v);
    } else {
      const auto m = py::cast<std::vector<double>>(v);
      if (m.size() != 16)
        throw py::value_error("EXR attribute " + a.name + ": a matrix needs 16 numbers");
      a.kind = ExrAttribute::Kind::Matrix;
      for (int i = 0; i < 16; ++i) a.matrix[i] = float(m[size_t(i)]);
    }
    out.push_back(a);
  }
  return out;
}

py::object attributeValue(const ExrAttribute& a) {
  switch (a.kind) {
    case ExrAttribute::Kind::Float: return py::float_(a.number);
    case ExrAttribute::Kind::Int: return py::int_(static_cast<long long>(a.number));
    case ExrAttribute::Kind::Matrix: return py::cast(std::vector<float>(a.matrix, a.matrix + 16));
    default: return py::str(a.text);
  }
}

}  // namespace

void bindRender(py::module_& m) {
  py::class_<CancelToken>(m, "CancelToken")
      .def(py::init<>())
      .def("cancel", [](CancelToken& t) { t.flag = true; },
           "Stop the render using this token (from any thread)")
      .def_property_readonly("cancelled", [](const CancelToken& t) { return t.flag.load(); });
  m.def(
      "render",
      [](const Scene& scene, int width, int height, int spp, uint64_t seed, int threads,
         bool progress, bool adaptive, double adaptiveContrast, bool jitter, int edgeSpp,
         bool aovs, bool alfProgress, std::array<int, 4> region, CancelToken* cancel,
         const std::string& filter, double filterWidth) {
        if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
          throw py::value_error("resolution must be between 1 and 65536 pixels per side");
        if (spp <= 0 || spp > 65536) throw py::value_error("spp must be between 1 and 65536");
        if (edgeSpp <= 0 || edgeSpp > 65536)
          throw py::value_error("edge spp must be between 1 and 65536");
        if (threads < 0 || threads > 4096)
          throw py::value_error("threads must be between 0 (all cores) and 4096");
        const bool whole = region == std::array<int, 4>{0, 0, 0, 0};
        if (!whole && !(0 <= region[0] && region[0] < region[2] && region[2] <= width &&
                        0 <= region[1] && region[1] < region[3] && region[3] <= height))
          throw py::value_error("region must be (x0, y0, x1, y1) with 0 <= x0 < x1 <= width "
                                "and 0 <= y0 < y1 <= height");
        RenderSettings s;
        s.regionX0 = region[0];
        s.regionY0 = region[1];
        s.regionX1 = region[2];
        s.regionY1 = region[3];
        s.width = width;
        s.height = height;
        s.spp = spp;
        s.jitter = jitter;
        s.seed = seed;
        s.threads = threads;
        s.progress = progress;
        s.adaptive = adaptive;
        s.adaptiveContrast = adaptiveContrast;
        s.edgeSpp = edgeSpp;
        s.cancel = cancel ? &cancel->flag : nullptr;
        s.aovs = aovs;
        s.alfProgress = alfProgress;
        s.filter = pixelFilterArg(filter, filterWidth);
        RenderResult r;
        {
          py::gil_scoped_release release;
          r = render(scene, s);
        }
        if (r.cancelled) {
          PyErr_SetString(PyExc_KeyboardInterrupt, "render cancelled");
          throw py::error_already_set();
        }
        py::array_t<float> img({r.height, r.width, 4});
        std::copy(r.rgba.begin(), r.rgba.end(), img.mutable_data());
        py::dict stats;
        stats["render_seconds"] = r.renderSeconds;
        stats["threads"] = r.threads;
        stats["counters"] = countersDict(r);
        stats["effects"] = effectsDict(r.effects);
        py::dict mem;
        mem["grooves"] = r.grooveBytes;
        mem["meshes"] = r.sceneBytes;
        mem["bvh"] = r.bvhBytes;
        mem["texture_cache"] = r.textureBytes;
        stats["memory_bytes"] = mem;
        if (aovs) {
          const AovBuffers& a = r.aovs;
          py::dict d;
          d["depth"] = aovArray(a.depth, r.width, r.height);
          d["normal"] = aovArray(a.normal, r.width, r.height);
          d["st"] = aovArray(a.st, r.width, r.height);
          d["primId"] = aovArray(a.primId, r.width, r.height);
          d["groove:coverage"] = aovArray(a.grooveCoverage, r.width, r.height);
          d["groove:facetId"] = aovArray(a.grooveFacet, r.width, r.height);
          d["groove:id"] = aovArray(a.grooveId, r.width, r.height);
          stats["aovs"] = d;
        }
        return py::make_tuple(img, stats);
      },
      py::arg("scene"), py::arg("width"), py::arg("height"), py::arg("spp") = 1,
      py::arg("seed") = 0, py::arg("threads") = 0, py::arg("progress") = false,
      py::arg("adaptive") = false, py::arg("adaptive_contrast") = 0.05,
      py::arg("jitter") = false, py::arg("edge_spp") = 16, py::arg("aovs") = false,
      py::arg("alf_progress") = false, py::arg("region") = std::array<int, 4>{0, 0, 0, 0},
      py::arg("cancel") = nullptr, py::arg("filter") = "box", py::arg("filter_width") = 0.0,
      "Render; returns (rgba float32 array of shape (H, W, 4), stats dict). jitter: jitter "
      "samples within their strata (for point-sampled geometry; the groove kernel integrates "
      "each stratum and samples its centre). edge_spp: at spp 1, pixels on a coverage edge "
      "(their centre ray meets other geometry than a neighbour's) get this many strata; 1 = off. "
      "aovs: also stats['aovs'], per-pixel arrays from each pixel's centre ray (unfiltered): "
      "depth, normal, st, primId, groove:coverage, groove:facetId, groove:id. region: "
      "(x0, y0, x1, y1), render only those pixels of the width x height image, each "
      "bit-identical to the whole render's; (0, 0, 0, 0) = all. "
      "cancel: a CancelToken; once cancelled, tiles not yet started are skipped and render "
      "raises KeyboardInterrupt. filter: the pixel filter (box, tent, gaussian, "
      "blackman-harris), filter_width its width in pixels (0: its default; "
      "docs/conventions.md): samples are drawn from it, and at spp 1 the groove kernel "
      "weighs the footprint, the filter's support, by it");
  m.def(
      "write_image",
      [](const std::string& path, const FloatArray& rgba) {
        if (rgba.ndim() != 3 || rgba.shape(2) != 4)
          throw py::value_error("write_image: expected an (H, W, 4) array");
        const int h = int(rgba.shape(0)), w = int(rgba.shape(1));
        py::gil_scoped_release release;
        writeImage(path, rgba.data(), w, h);
      },
      py::arg("path"), py::arg("rgba"),
      "Write .exr (float RGBA) or .png (sRGB 8-bit) to exactly this path (a failed write "
      "removes it); furrow.outputs publishes files atomically");
  m.def(
      "write_exr",
      [](const std::string& path, const FloatArray& pixels, const std::vector<std::string>& channels,
         std::pair<int, int> origin, std::pair<int, int> display, const py::dict& attributes,
         const std::string& compression, const std::vector<std::string>& halfChannels) {
        if (pixels.ndim() != 3 || size_t(pixels.shape(2)) != channels.size())
          throw py::value_error("write_exr: expected an (H, W, channels) array");
        ExrImage img;
        img.height = int(pixels.shape(0));
        img.width = int(pixels.shape(1));
        img.x = origin.first;
        img.y = origin.second;
        img.fullWidth = display.first;
        img.fullHeight = display.second;
        img.channels = channels;
        img.pixels.assign(pixels.data(), pixels.data() + pixels.size());
        img.attributes = exrAttributes(attributes);
        img.compression = compression;
        img.halfChannels = halfChannels;
        py::gil_scoped_release release;
        writeExr(path, img);
      },
      py::arg("path"), py::arg("pixels"), py::arg("channels"), py::arg("origin"),
      py::arg("display"), py::arg("attributes"), py::arg("compression") = "zip",
      py::arg("half_channels") = std::vector<std::string>{},
      "Write a multi-channel EXR to exactly this path (furrow.outputs publishes it): pixels (H, W, C) over the data window at "
      "origin (x, y) inside a display window (width, height); attributes: str, int, float or "
      "16-number matrices; compression: an OpenEXR compression (OpenImageIO's name, default "
      "zip); half_channels: the channels stored as 16-bit half (the others float)");
  // OpenEXR's compressions by OpenImageIO's names, the values writeExr takes.
  m.attr("EXR_COMPRESSIONS") = py::tuple(py::cast(exrCompressions()));
  m.def("image_header_error", &imageHeaderError, py::arg("path"),
        py::call_guard<py::gil_scoped_release>(),
        "Why OpenImageIO cannot read the image header of path ('' when it can)");
  m.def(
      "read_image",
      [](const std::string& path) {
        ExrImage img;
        {
          py::gil_scoped_release release;
          img = readExr(path);
        }
        const py::ssize_t nc = py::ssize_t(img.channels.size());
        py::array_t<float> px({py::ssize_t(img.height), py::ssize_t(img.width), nc});
        std::copy(img.pixels.begin(), img.pixels.end(), px.mutable_data());
        py::dict attrs;
        for (const ExrAttribute& a : img.attributes) attrs[py::str(a.name)] = attributeValue(a);
        py::dict d;
        d["pixels"] = px;
        d["channels"] = img.channels;
        d["origin"] = py::make_tuple(img.x, img.y);
        d["display"] = py::make_tuple(img.fullWidth, img.fullHeight);
        d["attributes"] = attrs;
        return d;
      },
      py::arg("path"),
      "Read every channel of an image (any OpenImageIO format) as float: {pixels (H, W, C), channels, origin, display, "
      "attributes}; fails on a truncated file");
}

}  // namespace furrow
