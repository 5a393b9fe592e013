// pybind11 module furrow._core: the render delegate's entry points. Python
// hands over flat numpy arrays; all per-ray work happens here, GIL released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings/bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "furrow render core (Embree, TBB, OpenImageIO)";
  furrow::bindScene(m);
  furrow::bindRender(m);
  furrow::bindGrooves(m);
  furrow::bindGeometry(m);
  furrow::bindKernel(m);
  furrow::bindFilter(m);
}
