// SPDX-License-Identifier: GPL-3.0-or-later
// Canvases to and from .vdb files.
#include <pybind11/stl.h>

#include "io/canvas_file.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace pencilvox::python {

void bind_files(py::module_& m) {
  m.def("write_vdb", [](const Drawing& d, const std::string& path) {
        py::gil_scoped_release release;
        write_drawing_vdb(d, path);
      }, py::arg("canvas"), py::arg("path"), "Writes all grids and metadata to a .vdb, atomically.");
  m.def("write_pigment_vdb", [](const Drawing& d, const std::string& path) {
        py::gil_scoped_release release;
        write_pigment_vdb(d, path);
      }, py::arg("canvas"), py::arg("path"), "Writes only the pigment grids (small; rewritten after each stroke).");
  py::class_<PigmentFileWriter>(m, "PigmentFileWriter",
                                 "write_pigment_vdb for a session that rewrites the file after every stroke: it keeps "
                                 "what it made of each pigment tile and makes again only the tiles that changed "
                                 "(memory: about the file's size). One per canvas.")
      .def(py::init<>())
      .def("write", [](PigmentFileWriter& w, const Drawing& d, const std::string& path) {
             py::gil_scoped_release release;
             w.write(d, path);
           }, py::arg("canvas"), py::arg("path"), "Writes the pigment grids, as write_pigment_vdb does.");
  m.def("read_vdb", [](const std::string& path, double max_memory_gib, bool exact, PolledProgress* progress) {
        const auto limit = static_cast<std::size_t>(max_memory_gib * double(1ull << 30));
        py::gil_scoped_release release;
        return new Drawing(read_drawing_vdb(path, limit, exact ? CanvasPrecision::Exact : CanvasPrecision::Render,
                                            sink_of(progress)));
      }, py::arg("path"), py::arg("max_memory_gib") = 16.0, py::arg("exact") = true, py::arg("progress") = nullptr,
      py::return_value_policy::take_ownership,
      "Reads a canvas back; refuses one needing more than max_memory_gib. exact: the canvas as drawn, to continue "
      "it (a pencilvox.vdb/3 file's document is drawn again, followed by progress); else the stored grids, as a "
      "renderer sees them (previews).");
  m.def("read_vdb_document", [](const std::string& path) { return read_drawing_document(path).document.dump(); },
        py::arg("path"), "The drawing document (JSON text) of a canvas file, from its metadata: no voxels read.");
  m.def("list_grids", [](const std::string& path) {
        py::list out;
        for (const auto& g : list_grids(path)) {
          py::dict d;
          d["name"] = g.name, d["type"] = g.type, d["active_voxels"] = g.active_voxels;
          out.append(d);
        }
        return out;
      }, py::arg("path"), "The grids of a .vdb file: name, type, active voxel count.");
}

}  // namespace pencilvox::python
