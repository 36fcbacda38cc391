// SPDX-License-Identifier: GPL-3.0-or-later
// Canvas arrays as numpy views without copies: each array's base is the
// Python object that owns the canvas, so the memory lives as long as any view.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/canvas.h"
#include "core/composition.h"
#include "core/drawing.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace pencilvox::python {

namespace {

/// Views are read-only: the height field and the files must stay in step
/// with the voxels, so changes go through the solver's operations.
py::array read_only(py::array a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}

/// A view of one dense paper array indexed [x, y, z].
/// The canvas packs its paper (core/packed_paper.h): these are float copies.
py::array paper_copy(const Canvas& c, bool pulp) {
  py::array_t<float> out({py::ssize_t(c.size_x()), py::ssize_t(c.size_y()), py::ssize_t(c.paper_depth())});
  float* at = out.mutable_data();
  {
    py::gil_scoped_release unlocked;
    for (std::size_t n = 0; n < c.paper_voxel_count(); ++n) {
      float p, t;
      c.paper_voxel(n, p, t);
      at[n] = pulp ? p : t;
    }
  }
  return read_only(out);
}

/// Which pigment channel a copy holds.
enum Channel { kAmount, kK, kS, kSoluble, kBinder };

/// Pigment lives in sparse tiles (ARCHITECTURE 2, memory): these are dense copies.
py::array_t<float> pigment_copy(const Canvas& c, Channel channel) {
  const bool rgb = channel == kK || channel == kS;
  std::vector<py::ssize_t> shape = {c.size_x(), c.size_y(), c.size_z()};
  if (rgb) shape.push_back(3);
  py::array_t<float> out(shape);
  auto* p = out.mutable_data();
  std::fill(p, p + out.size(), 0.f);
  const std::size_t stride = rgb ? 3 : 1;
  c.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) {
    float* at = p + ((std::size_t(i) * c.size_y() + j) * c.size_z() + k) * stride;
    if (channel == kAmount) *at = v.amount;
    if (channel == kSoluble) *at = v.soluble;
    if (channel == kBinder) *at = v.binder;
    const Rgb& src = channel == kK ? v.k : v.s;
    if (rgb) at[0] = src.r, at[1] = src.g, at[2] = src.b;
  });
  return out;
}

}  // namespace

void bind_canvas(py::module_& m) {
  py::class_<Drawing>(m, "Canvas",
                      "A drawing's voxel state and the document that made it. Index [x, y, z] everywhere.")
      .def_property_readonly("size", [](const Drawing& d) {
        return py::make_tuple(d.canvas.size_x(), d.canvas.size_y(), d.canvas.size_z());
      }, "(size_x, size_y, size_z) in voxels")
      .def_property_readonly("paper_depth", [](const Drawing& d) { return d.canvas.paper_depth(); })
      .def_property_readonly("voxel_size_mm", [](const Drawing& d) { return d.canvas.shape().voxel_size_mm; })
      .def_property_readonly("solid_threshold", [](const Drawing& d) { return d.canvas.solid_threshold(); })
      .def_property_readonly("applied_operations", [](const Drawing& d) { return d.applied_operations; })
      .def_property_readonly("document", [](const Drawing& d) { return d.document.dump(); },
                             "the drawing document (JSON text) that reproduces this canvas")
      .def_property_readonly("pulp", [](py::object self) {
        const Drawing& d = self.cast<const Drawing&>();
        return paper_copy(d.canvas, true);
      }, "pulp density, a read-only float32 copy [x, y, z] over the paper layers")
      .def_property_readonly("talc", [](py::object self) {
        const Drawing& d = self.cast<const Drawing&>();
        return paper_copy(d.canvas, false);
      }, "talc density, a read-only float32 copy [x, y, z] over the paper layers")
      .def_property_readonly("height", [](py::object self) {
        const Drawing& d = self.cast<const Drawing&>();
        const auto s = static_cast<py::ssize_t>(sizeof(std::uint16_t));
        return read_only(py::array(py::dtype::of<std::uint16_t>(),
                                   {py::ssize_t(d.canvas.size_x()), py::ssize_t(d.canvas.size_y())},
                                   {s, s * d.canvas.size_x()}, d.canvas.height_data(), self));
      }, "height field h(x, y) = 1 + highest solid z, read-only uint16 view [x, y] (no copy)")
      .def("pigment", [](const Drawing& d) { return pigment_copy(d.canvas, kAmount); },
           "pigment amount, float32 [x, y, z] (a dense copy: pigment is stored sparsely)")
      .def("pigment_k", [](const Drawing& d) { return pigment_copy(d.canvas, kK); }, "sum of amount x K, [x, y, z, 3] (copy)")
      .def("pigment_s", [](const Drawing& d) { return pigment_copy(d.canvas, kS); }, "sum of amount x S, [x, y, z, 3] (copy)")
      .def("pigment_soluble", [](const Drawing& d) { return pigment_copy(d.canvas, kSoluble); },
           "sum of amount x the pencils' water solubility, [x, y, z] (copy)")
      .def("pigment_binder", [](const Drawing& d) { return pigment_copy(d.canvas, kBinder); },
           "sum of amount x the pencils' binder, [x, y, z] (copy)")
      .def("total_pigment", [](const Drawing& d) { return d.canvas.total_pigment(); })
      .def("composition", [](const Drawing& d) {
        const Composition c = measure_composition(d.canvas);
        py::dict out;
        out["pulp"] = c.pulp_share, out["talc"] = c.talc_share, out["air"] = c.air_share;
        out["pigment_total"] = c.pigment_total, out["pigment_voxels"] = c.pigment_voxels;
        out["height_mean"] = c.height_mean, out["height_stddev"] = c.height_stddev;
        out["height_min"] = c.height_min, out["height_max"] = c.height_max;
        return out;
      }, "volume shares of pulp, talc and air in the paper layers, pigment and height statistics")
      .def("__repr__", [](const Drawing& d) {
        return "<pencilvox.Canvas " + std::to_string(d.canvas.size_x()) + " x " + std::to_string(d.canvas.size_y()) +
               " x " + std::to_string(d.canvas.size_z()) + ">";
      });
}

}  // namespace pencilvox::python
