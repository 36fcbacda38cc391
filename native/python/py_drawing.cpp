// SPDX-License-Identifier: GPL-3.0-or-later
// Documents to canvases. Long calls release the GIL; progress and cancel go
// through a Progress object that another Python thread can poll.
#include <pybind11/stl.h>

#include "core/document.h"
#include "core/drawing.h"
#include "core/paper_params.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace pencilvox::python {

namespace {
ProgressSink& sink_of(PolledProgress* p) { return p ? static_cast<ProgressSink&>(*p) : null_progress(); }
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
