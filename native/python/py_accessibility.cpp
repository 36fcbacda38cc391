// SPDX-License-Identifier: GPL-3.0-or-later
// Offset distance accessibility for Python: [x, y] arrays like Canvas.height.
#include <pybind11/numpy.h>

#include <cmath>
#include <vector>

#include "core/accessibility.h"
#include "core/drawing.h"
#include "core/error.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace pencilvox::python {

namespace {

py::array_t<float> oda_array(const std::uint16_t* heights, int nx, int ny, float radius) {
  if (!(radius > 0.f) || !std::isfinite(radius)) throw InputError("radius: must be > 0");
  OdaField field;
  {
    py::gil_scoped_release release;
    field = compute_oda({heights, nx, ny}, {0, 0, nx, ny}, radius);
  }
  // Field rows are y; hand it out indexed [x, y] like the height view.
  py::array_t<float> out({py::ssize_t(nx), py::ssize_t(ny)});
  auto o = out.mutable_unchecked<2>();
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) o(x, y) = field.oda[std::size_t(y) * nx + x];
  return out;
}

}  // namespace

void bind_accessibility(py::module_& m) {
  m.def("oda", [](const Drawing& d, float radius) {
        return oda_array(d.canvas.height_data(), d.canvas.size_x(), d.canvas.size_y(), radius);
      }, py::arg("canvas"), py::arg("radius"),
      "Offset distance accessibility of a canvas' height field for a probe of this radius, float32 [x, y].");
  m.def("oda_of_heights", [](py::array_t<std::uint16_t, py::array::forcecast> heights, float radius) {
        if (heights.ndim() != 2) throw InputError("heights: must be a 2-D array indexed [x, y]");
        const int nx = static_cast<int>(heights.shape(0)), ny = static_cast<int>(heights.shape(1));
        std::vector<std::uint16_t> rows(std::size_t(nx) * ny);
        auto h = heights.unchecked<2>();
        for (int x = 0; x < nx; ++x)
          for (int y = 0; y < ny; ++y) rows[std::size_t(y) * nx + x] = h(x, y);
        return oda_array(rows.data(), nx, ny, radius);
      }, py::arg("heights"), py::arg("radius"),
      "ODA of any integer height field indexed [x, y] (positions outside it do not exist).");
}

}  // namespace pencilvox::python
