// SPDX-License-Identifier: GPL-3.0-or-later
// The native preview (core/preview.h) for Python and the add-on's Preview
// button, and the worker-thread limit the add-on's preferences set.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <memory>

#include "core/drawing.h"
#include "core/error.h"
#include "core/preview.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace pencilvox::python {

namespace {
std::unique_ptr<tbb::global_control>& thread_limit() {
  static std::unique_ptr<tbb::global_control> limit;
  return limit;
}
}  // namespace

void bind_preview(py::module_& m) {
  // The defaults are PreviewOptions', which are data/render_options.json's scan
  // preset: the add-on's Preview shows what `pencilvox preview` and a scan render show.
  const PreviewOptions defaults;
  m.def("preview", [](const Drawing& d, int width, int height, const std::string& paper, float elevation_deg,
                      float azimuth_deg) {
        PreviewOptions o;
        o.width = width, o.height = height, o.paper = paper;
        o.light_elevation_deg = elevation_deg, o.light_azimuth_deg = azimuth_deg;
        PreviewImage img;
        {
          py::gil_scoped_release release;
          img = render_preview(d.canvas, o);
        }
        py::array_t<float> out({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(3)});
        std::copy(img.rgb.begin(), img.rgb.end(), out.mutable_data());
        return out;
      }, py::arg("canvas"), py::arg("width") = 0, py::arg("height") = 0, py::arg("paper") = defaults.paper,
      py::arg("sun_elevation_deg") = defaults.light_elevation_deg, py::arg("sun_azimuth_deg") = defaults.light_azimuth_deg,
      "The native top-down preview: linear RGB float32 [row, column, 3], row 0 = the far edge (y = max), "
      "like `pencilvox preview`. width/height 0: one pixel per column.");
  m.def("paper_looks", [] { return paper_look_names(); }, "Paper colours the preview knows.");
  m.def("set_threads", [](int n) {
        if (n < 0) throw InputError("threads: must be >= 0 (0: all cores)");
        thread_limit().reset();
        if (n > 0) thread_limit() = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, n);
      }, py::arg("threads"),
      "Limits the solver's worker threads (0: all cores). Results do not depend on it.");
  m.def("max_threads", [] {
        return static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
      }, "The solver's current worker-thread limit.");
}

}  // namespace pencilvox::python
