#include <pybind11/stl.h>

#include "bindings/bindings.h"
#include "io/image_output.h"
#include "render/renderer.h"

namespace py = pybind11;

namespace furrow {

namespace {

py::dict countersDict(const RenderResult& r) {
  const GrooveCounters& g = r.grooveCounters;
  const double withGrooves = double(g.footprintsWithGrooves);
  py::dict c;
  c["primary_rays"] = r.counters.primaryRays;
  c["hits"] = r.counters.hits;
  c["shadow_rays"] = r.counters.shadowRays;
  c["refined_pixels"] = r.counters.refinedPixels;
  c["edge_pixels"] = r.counters.edgePixels;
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

}  // namespace

void bindRender(py::module_& m) {
  m.def(
      "render",
      [](const Scene& scene, int width, int height, int spp, uint64_t seed, int threads,
         bool progress, bool adaptive, double adaptiveContrast, bool jitter, int edgeSpp) {
        if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
          throw py::value_error("resolution must be between 1 and 65536 pixels per side");
        if (spp <= 0 || spp > 65536) throw py::value_error("spp must be between 1 and 65536");
        if (edgeSpp <= 0 || edgeSpp > 65536)
          throw py::value_error("edge spp must be between 1 and 65536");
        RenderSettings s;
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
        RenderResult r;
        {
          py::gil_scoped_release release;
          r = render(scene, s);
        }
        py::array_t<float> img({height, width, 4});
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
        return py::make_tuple(img, stats);
      },
      py::arg("scene"), py::arg("width"), py::arg("height"), py::arg("spp") = 1,
      py::arg("seed") = 0, py::arg("threads") = 0, py::arg("progress") = false,
      py::arg("adaptive") = false, py::arg("adaptive_contrast") = 0.05,
      py::arg("jitter") = false, py::arg("edge_spp") = 16,
      "Render; returns (rgba float32 array of shape (H, W, 4), stats dict). jitter: jitter "
      "samples within their strata (for point-sampled geometry; the groove kernel integrates "
      "each stratum and samples its centre). edge_spp: at spp 1, pixels on a coverage edge "
      "(their centre ray meets other geometry than a neighbour's) get this many strata; 1 = off");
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
      "Write .exr (float RGBA) or .png (sRGB 8-bit) atomically");
}

}  // namespace furrow
