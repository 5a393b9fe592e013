#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "core/pixel_filter.h"
#include "grooves/build_groove_surface.h"

namespace furrow {

void bindScene(pybind11::module_& m);
void bindRender(pybind11::module_& m);
void bindGrooves(pybind11::module_& m);
void bindGeometry(pybind11::module_& m);  // bind_geometry.cpp: the geometry method's builder
void bindFilter(pybind11::module_& m);    // bind_filter.cpp: after bindKernel (its submodule)

// The pixel filter `name` of `width` pixels (0: the filter's default);
// ValueError for an unknown name or a width outside (0, kMaxFilterWidth].
constexpr double kMaxFilterWidth = 16.0;
PixelFilter pixelFilterArg(const std::string& name, double width);

using FloatArray = pybind11::array_t<float, pybind11::array::c_style | pybind11::array::forcecast>;
using UIntArray = pybind11::array_t<uint32_t, pybind11::array::c_style | pybind11::array::forcecast>;

// Copies a numpy array into a vector after checking its total size is a
// multiple of `group` (e.g. 3 floats per point); throws ValueError naming it.
template <class T, class A>
std::vector<T> toVector(const A& a, size_t group, const char* name) {
  const size_t n = size_t(a.size());
  if (n % group != 0)
    throw pybind11::value_error(std::string(name) + ": size " + std::to_string(n) +
                                " is not a multiple of " + std::to_string(group));
  return std::vector<T>(a.data(), a.data() + n);
}

using DoubleArray = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;
using IntArray = pybind11::array_t<int32_t, pybind11::array::c_style | pybind11::array::forcecast>;

// (n, 2) arrays as points.
std::vector<Vec2d> toPointList(const DoubleArray& a, const char* name);
// The flat arrays of a GrooveSurfaceData (groove_adapter.py); grid unset.
GrooveSurfaceInput grooveSurfaceInput(const DoubleArray& profilePoints,
                                      const IntArray& profileCounts, const IntArray& facetMaterials,
                                      const DoubleArray& pathPoints, const IntArray& pathCounts,
                                      const IntArray& pathProfiles, const DoubleArray& pathScales,
                                      const IntArray& pathCubic, const IntArray& pathPeriodic,
                                      bool repeat, int surfaceMaterial);

}  // namespace furrow

namespace furrow {
void bindKernel(pybind11::module_& m);  // bind_kernel.cpp: test entry points of the groove kernel
}
