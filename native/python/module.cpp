// SPDX-License-Identifier: GPL-3.0-or-later
// The _pencilvox module: the solver for Python and for the Blender add-on.
// It only translates: arguments become C++ values, the GIL is released for
// the long calls, and C++ errors become Python exceptions (InputError ->
// ValueError, Cancelled -> pencilvox.Cancelled, anything else RuntimeError).
#include <pybind11/pybind11.h>

#include "core/error.h"
#include "python/bindings.h"

namespace py = pybind11;

// The version is the CMake project's (top-level CMakeLists.txt project()).
#ifndef PENCILVOX_VERSION
#error "PENCILVOX_VERSION is not defined: build with the project's CMake"
#endif

PYBIND11_MODULE(_pencilvox, m) {
  m.doc() = "Pencilvox: colored pencil drawing on a voxel model of paper";
  m.attr("__version__") = PENCILVOX_VERSION;
  static py::exception<pencilvox::Cancelled> cancelled(m, "Cancelled");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pencilvox::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const pencilvox::Cancelled& e) {
      PyErr_SetString(cancelled.ptr(), e.what());
    }
  });
  pencilvox::python::bind_accessibility(m);
  pencilvox::python::bind_canvas(m);
  pencilvox::python::bind_drawing(m);
  pencilvox::python::bind_files(m);
  pencilvox::python::bind_preview(m);
}
