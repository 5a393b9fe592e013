// The pixel filter's setting from Python (render, evaluate_footprint) and
// its test entry points (_core.kernel.filter_*): checked once, here.
#include <cmath>
#include <string>

#include "bindings/bindings.h"
#include "grooves/filtered_measure.h"

namespace furrow {

PixelFilter pixelFilterArg(const std::string& name, double width) {
  PixelFilterKind kind;
  if (!pixelFilterFromName(name.c_str(), kind))
    throw pybind11::value_error("pixel filter '" + name +
                                "' is not one of box, tent, gaussian, blackman-harris");
  if (width == 0) width = defaultFilterWidth(kind);
  if (!(width > 0 && width <= kMaxFilterWidth))
    throw pybind11::value_error("pixel filter width " + std::to_string(width) +
                                " is not in (0, " + std::to_string(int(kMaxFilterWidth)) +
                                "] pixels");
  return PixelFilter(kind, width);
}

void bindFilter(pybind11::module_& m) {
  namespace py = pybind11;
  py::module_ k = m.attr("kernel");
  k.def(
      "filter_profile",
      [](const std::string& name, double width, const DoubleArray& t) {
        const PixelFilter f = pixelFilterArg(name, width);
        py::array_t<double> d(t.size()), c(t.size());
        for (py::ssize_t i = 0; i < t.size(); ++i) {
          d.mutable_at(i) = f.density(t.at(i));
          c.mutable_at(i) = f.cdf(t.at(i));
        }
        return py::make_tuple(d, c);
      },
      py::arg("name"), py::arg("width"), py::arg("t"),
      "(density, cdf) of the filter's 1-D profile at normalised offsets t (offset / radius)");
  k.def(
      "filter_inverse_cdf",
      [](const std::string& name, double width, const DoubleArray& u) {
        const PixelFilter f = pixelFilterArg(name, width);
        py::array_t<double> t(u.size());
        for (py::ssize_t i = 0; i < u.size(); ++i) t.mutable_at(i) = f.inverseCdf(u.at(i));
        return t;
      },
      py::arg("name"), py::arg("width"), py::arg("u"));
  k.def(
      "projected_filter_cdf",
      [](const std::string& name, double width, double a, double b, const DoubleArray& s) {
        const PixelFilter f = pixelFilterArg(name, width);
        py::array_t<double> out(s.size());
        for (py::ssize_t i = 0; i < s.size(); ++i)
          out.mutable_at(i) = projectedFilterCdf(f, a, b, s.at(i));
        return out;
      },
      py::arg("name"), py::arg("width"), py::arg("a"), py::arg("b"), py::arg("s"),
      "P(a X + b Y <= s), X, Y independent with the filter's normalised profile");
}

}  // namespace furrow
