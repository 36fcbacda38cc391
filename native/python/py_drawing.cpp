// SPDX-License-Identifier: GPL-3.0-or-later
// Documents to canvases. Long calls release the GIL; progress and cancel go
// through a Progress object that another Python thread can poll.
#include <pybind11/stl.h>

#include "core/document.h"
#include "core/drawing.h"
#include "core/memory_estimate.h"
#include "core/paper_params.h"
#include "io/system_memory.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace pencilvox::python {

namespace {
/// The job of a bake: the document's operations on new paper, or on `canvas`.
MemoryEstimate bake_estimate(const std::string& text, const Drawing* canvas, bool export_canvas, bool export_pigment,
                             bool preview) {
  const Document doc = parse_document(text);
  MemoryJob job;
  job.make_paper = canvas == nullptr;
  job.existing = canvas ? &canvas->canvas : nullptr;
  job.export_canvas = export_canvas, job.export_pigment = export_pigment, job.preview = preview;
  // Blender's own memory is not the bake's: the estimate is what it adds.
  return estimate_memory(doc, job, 0);
}

py::dict estimate_dict(const MemoryEstimate& e) {
  py::dict d;
  d["peak"] = e.peak(), d["paper"] = e.paper, d["pigment"] = e.pigment, d["temporaries"] = e.temporaries;
  d["export"] = e.export_bytes, d["preview"] = e.preview, d["tiles"] = e.tiles, d["size_z"] = e.size_z;
  return d;
}
}  // namespace

void bind_drawing(py::module_& m) {
  py::class_<PolledProgress>(m, "Progress",
                             "Progress of a long call; poll .fraction from another thread, .cancel() to stop it.")
      .def(py::init<>())
      .def_property_readonly("fraction", &PolledProgress::fraction)
      .def_property_readonly("cancelled", &PolledProgress::cancelled)
      .def("cancel", &PolledProgress::cancel);

  m.def("validate_document", [](const std::string& text) { parse_document(text); }, py::arg("text"),
        "Raises ValueError naming the JSON path of the first problem in a drawing document.");

  m.def("draw", [](const std::string& text, PolledProgress* progress, double max_memory_gib) {
        const Document doc = parse_document(text);
        const auto limit = static_cast<std::size_t>(max_memory_gib * double(1ull << 30));
        py::gil_scoped_release release;
        return new Drawing(draw_document(doc, sink_of(progress), limit));
      }, py::arg("document"), py::arg("progress") = nullptr, py::arg("max_memory_gib") = 16.0,
      py::return_value_policy::take_ownership,
      "Builds the paper of a drawing document (JSON text) and applies its operations.");

  m.def("estimate_memory", [](const std::string& text, const Drawing* canvas, bool export_canvas, bool export_pigment,
                              bool preview) {
        return estimate_dict(bake_estimate(text, canvas, export_canvas, export_pigment, preview));
      }, py::arg("document"), py::arg("canvas") = nullptr, py::arg("export_canvas") = true,
      py::arg("export_pigment") = true, py::arg("preview") = false,
      "The bytes a bake of this document (on new paper, or continuing `canvas`) adds at its peak, and its parts "
      "(core/memory_estimate.h): peak, paper, pigment, temporaries, export, preview; tiles, size_z.");

  m.def("check_memory", [](const std::string& text, const Drawing* canvas, double max_memory_gib, bool export_canvas,
                           bool export_pigment, bool preview, const std::string& limit_name, const std::string& advice) {
        const MemoryEstimate e = bake_estimate(text, canvas, export_canvas, export_pigment, preview);
        MemoryLimits limits;
        limits.max_bytes = max_memory_gib > 0 ? static_cast<std::size_t>(max_memory_gib * double(1ull << 30)) : 0;
        limits.limit_is_for_job = true;
        limits.available_bytes = available_memory_bytes();
        limits.limit_name = limit_name, limits.advice = advice;
        refuse_over_limits(e, limits);
        return estimate_dict(e);
      }, py::arg("document"), py::arg("canvas") = nullptr, py::arg("max_memory_gib") = 0.0,
      py::arg("export_canvas") = true, py::arg("export_pigment") = true, py::arg("preview") = false,
      py::arg("limit_name") = "--max-memory",
      py::arg("advice") = "use a larger voxel size, a smaller sheet, or raise --max-memory",
      "estimate_memory, then ValueError (one line: the estimate, its parts, the limit passed) when the bake "
      "would add more than max_memory_gib (0: no ceiling of its own) or than the machine has free.");

  m.def("available_memory_gib", [] { return double(available_memory_bytes()) / double(1ull << 30); },
        "Memory the machine has free (MemAvailable), GiB; 0 when the system does not say.");

  m.def("continue_drawing", [](Drawing& drawing, const std::string& text, PolledProgress* progress) {
        const Document doc = parse_document(text);
        py::gil_scoped_release release;
        continue_drawing(drawing, doc, sink_of(progress));
      }, py::arg("canvas"), py::arg("document"), py::arg("progress") = nullptr,
      "Applies the operations of a document to an existing canvas, in place.");

  m.def("paper", [](const std::string& preset, std::optional<std::pair<int, int>> size, std::optional<int> depth,
                    std::uint64_t seed, PolledProgress* progress) {
        Json doc = paper_document(preset, seed);
        if (size) doc["paper"]["size"] = {size->first, size->second};
        if (depth) doc["paper"]["depth"] = *depth;
        const Document parsed = parse_document_json(doc);
        py::gil_scoped_release release;
        return new Drawing(make_paper(parsed, sink_of(progress)));
      }, py::arg("preset") = paper_presets().front().name, py::arg("size") = py::none(), py::arg("depth") = py::none(),
      py::arg("seed") = 1, py::arg("progress") = nullptr, py::return_value_policy::take_ownership,
      "A blank sheet from a paper preset.");

  m.def("paper_presets", [] {
    py::dict out;
    for (const auto& p : paper_presets()) out[py::str(p.name)] = p.description;
    return out;
  }, "The paper presets and what they are.");
}

}  // namespace pencilvox::python
