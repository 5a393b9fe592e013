// furrow._core.kernel: test entry points of the per-footprint groove kernel
// (grooves/section_kernel.h). Not used by the renderer; the tests compare
// them against independent numpy references.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings/bindings.h"
#include "grooves/section_kernel.h"

namespace py = pybind11;

namespace furrow {

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<Vec2d> toPoints(const DoubleArray& a, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw py::value_error(std::string(name) + ": expected an (N, 2) array");
  const size_t n = size_t(a.shape(0));
  std::vector<Vec2d> pts(n);
  const double* d = a.data();
  for (size_t i = 0; i < n; ++i) pts[i] = {d[2 * i], d[2 * i + 1]};
  return pts;
}

UnifiedSection sectionFrom(const DoubleArray& points) {
  UnifiedSection s;
  s.points = toPoints(points, "points");
  if (s.points.size() < 2) throw py::value_error("points: at least 2 points required");
  s.sources.assign(s.points.size() - 1, FacetSource{});
  return s;
}

Vec3d toVec3(const DoubleArray& a, const char* name) {
  if (a.size() != 3) throw py::value_error(std::string(name) + ": expected 3 values");
  return {a.data()[0], a.data()[1], a.data()[2]};
}

Vec2d toVec2(const DoubleArray& a, const char* name) {
  if (a.size() != 2) throw py::value_error(std::string(name) + ": expected 2 values");
  return {a.data()[0], a.data()[1]};
}

py::array_t<double> intervalsArray(const std::vector<FacetInterval>& iv) {
  py::array_t<double> out({py::ssize_t(iv.size()), py::ssize_t(2)});
  double* o = out.mutable_data();
  for (size_t i = 0; i < iv.size(); ++i) o[2 * i] = iv[i].u0, o[2 * i + 1] = iv[i].u1;
  return out;
}

// r_view (masking only) and r_lit[k] (masking and shadowing by light k) for
// a view slope and light slopes.
py::tuple ratiosForSlopes(const UnifiedSection& s, double tView, const std::vector<double>& tLights,
                          double s0, double s1) {
  const int n = s.facetCount();
  std::vector<FacetInterval> vis(n), lit(n);
  visibleIntervals(s, tView, vis.data());
  py::array_t<double> rView(n);
  facetRatios(s, tView, vis.data(), nullptr, s0, s1, rView.mutable_data());
  py::array_t<double> rLit({py::ssize_t(tLights.size()), py::ssize_t(n)});
  for (size_t k = 0; k < tLights.size(); ++k) {
    visibleIntervals(s, tLights[k], lit.data());
    facetRatios(s, tView, vis.data(), lit.data(), s0, s1, rLit.mutable_data() + k * n);
  }
  return py::make_tuple(rView, rLit);
}

}  // namespace

void bindKernel(py::module_& m) {
  py::module_ k = m.def_submodule("kernel", "Test entry points of the groove section kernel");
  k.attr("MAX_SLOPE") = kMaxSlope;

  k.def(
      "unify_section",
      [](const std::vector<DoubleArray>& profiles, const std::vector<bool>& mirrored,
         double bMin, double bMax, const std::vector<int>& grooves) {
        const size_t n = profiles.size();
        if (!mirrored.empty() && mirrored.size() != n)
          throw py::value_error("mirrored: one flag per profile (or empty)");
        if (!grooves.empty() && grooves.size() != n)
          throw py::value_error("grooves: one index per profile (or empty)");
        std::vector<std::vector<Vec2d>> pts(n);
        std::vector<PlacedProfile> placed(n);
        for (size_t i = 0; i < n; ++i) {
          pts[i] = toPoints(profiles[i], "profiles[i]");
          placed[i].points = pts[i].data();
          placed[i].count = int(pts[i].size());
          placed[i].groove = grooves.empty() ? int32_t(i) : int32_t(grooves[i]);
          placed[i].mirrored = mirrored.empty() ? false : bool(mirrored[i]);
        }
        UnifiedSection s;
        unifySection(placed.data(), int(n), bMin, bMax, s);
        const py::ssize_t np_ = py::ssize_t(s.points.size());
        py::array_t<double> p({np_, py::ssize_t(2)});
        py::array_t<int32_t> src({np_ > 0 ? np_ - 1 : 0, py::ssize_t(2)});
        for (py::ssize_t i = 0; i < np_; ++i) {
          p.mutable_data()[2 * i] = s.points[i].x;
          p.mutable_data()[2 * i + 1] = s.points[i].y;
        }
        for (size_t i = 0; i < s.sources.size(); ++i) {
          src.mutable_data()[2 * i] = s.sources[i].groove;
          src.mutable_data()[2 * i + 1] = s.sources[i].facet;
        }
        return py::make_tuple(p, src);
      },
      py::arg("profiles"), py::arg("mirrored") = std::vector<bool>{}, py::arg("b_min"),
      py::arg("b_max"), py::arg("grooves") = std::vector<int>{},
      "unifySection: profiles = list of placed (N, 2) arrays (b, w); returns (points (M, 2), "
      "sources (M-1, 2) int32 of (groove, original-profile facet), (-1, -1) = ground)");

  k.def(
      "projection_slope",
      [](const DoubleArray& B, const DoubleArray& d) {
        return projectionSlope(toVec2(B, "B"), toVec3(d, "d"));
      },
      py::arg("B"), py::arg("d"), "t = (B . d_uv) / d_w, clamped to |t| <= MAX_SLOPE");

  k.def(
      "visible_intervals",
      [](const DoubleArray& points, double t) {
        UnifiedSection s = sectionFrom(points);
        std::vector<FacetInterval> iv(s.facetCount());
        visibleIntervals(s, t, iv.data());
        return intervalsArray(iv);
      },
      py::arg("points"), py::arg("t"), "Visible parameter interval (u0, u1) per facet from slope t");

  k.def(
      "can_occlude",
      [](const DoubleArray& points, double t) { return canOcclude(sectionFrom(points), t); },
      py::arg("points"), py::arg("t"));

  k.def(
      "facet_ratios",
      [](const DoubleArray& points, const DoubleArray& direction, const DoubleArray& B,
         const DoubleArray& lights, double s0, double s1) {
        UnifiedSection s = sectionFrom(points);
        const Vec2d b = toVec2(B, "B");
        const double tView = projectionSlope(b, toVec3(direction, "direction"));
        if (lights.size() % 3 != 0) throw py::value_error("lights: expected a (K, 3) array");
        std::vector<double> tl;
        for (py::ssize_t i = 0; i < lights.size() / 3; ++i)
          tl.push_back(projectionSlope(
              b, {lights.data()[3 * i], lights.data()[3 * i + 1], lights.data()[3 * i + 2]}));
        return ratiosForSlopes(s, tView, tl, s0, s1);
      },
      py::arg("points"), py::arg("direction"), py::arg("B"), py::arg("lights"), py::arg("s0"),
      py::arg("s1"),
      "Returns (r_view (M-1,), r_lit (K, M-1)): masking only, and masking + shadowing by "
      "light k; directions unit, in texture space, pointing away from the surface");

  k.def(
      "periodic_measure",
      [](double x0, double x1, double period, long count, double s0, double s1, double a,
         double b, bool trapezoid) {
        const FootprintWeight w{a, b};
        return periodicMeasure({x0, x1}, period, count, s0, s1, trapezoid ? &w : nullptr);
      },
      py::arg("x0"), py::arg("x1"), py::arg("period"), py::arg("count"), py::arg("s0"),
      py::arg("s1"), py::arg("a") = 0.0, py::arg("b") = 0.0, py::arg("trapezoid") = false,
      "Sum over i < count of the footprint weight of [x0, x1] + i period: uniform on "
      "S = [s0, s1], or (trapezoid) the projected box filter of half-axes a, b");

  k.def(
      "facet_ratios_slopes",
      [](const DoubleArray& points, double tView, const std::vector<double>& tLights, double s0,
         double s1) { return ratiosForSlopes(sectionFrom(points), tView, tLights, s0, s1); },
      py::arg("points"), py::arg("t_view"), py::arg("t_lights"), py::arg("s0"), py::arg("s1"),
      "facet_ratios with the slopes given directly");
}

}  // namespace furrow
