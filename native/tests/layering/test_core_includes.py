# SPDX-License-Identifier: GPL-3.0-or-later
"""The core's layering, read off its #include lines (what
addon/tests/test_no_bpy.py is for the add-on's core).

native/core knows nothing of the layers above it: no I/O layer (io/), CLI
(cli/) or Python module (python/), and none of their libraries (OpenVDB,
OpenImageIO, pybind11, Python.h). Inside the core, only the document layer
reads JSON: the sub-model headers (every core header but the document
layer's) include neither json_reader.h nor nlohmann, nor a document-layer
header that would bring them in. ctest runs this as `core_layering`.
"""
import os
import re

CORE = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "core"))

# The headers that read or write the document's JSON. A header that joins
# the document layer is added here, on purpose, not by accident.
DOCUMENT_LAYER = {"json_reader.h", "document.h", "drawing.h", "tools.h", "tool_parsers.h"}

# Directories of the layers above the core, and the libraries only they use.
UPPER_LAYERS = ("io", "cli", "python")
UPPER_LIBRARIES = ("openvdb", "nanovdb", "OpenImageIO", "pybind11")

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def includes(path):
    """(line number, included path) of each #include of a file."""
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m:
                yield number, m.group(1)


def sources(core_dir):
    return sorted(n for n in os.listdir(core_dir) if n.endswith((".h", ".cpp")))


def is_upper_layer(target):
    parts = os.path.normpath(target).split(os.sep)
    return (any(p in UPPER_LAYERS for p in parts[:-1]) or parts[0] in UPPER_LIBRARIES
            or parts[-1] == "Python.h")


def is_json(target):
    return target.startswith("nlohmann/") or os.path.basename(target) == "json_reader.h"


def is_document_layer(target):
    # The core's headers are included as "core/x.h" (the include root is native/).
    return target.startswith("core/") and os.path.basename(target) in DOCUMENT_LAYER


def upper_layer_problems(core_dir):
    return [f"{name}:{line}: includes {target}, from a layer above the core"
            for name in sources(core_dir)
            for line, target in includes(os.path.join(core_dir, name)) if is_upper_layer(target)]


def sub_model_problems(core_dir):
    return [f"{name}:{line}: a sub-model header includes {target}; JSON belongs to the document layer"
            for name in sources(core_dir) if name.endswith(".h") and name not in DOCUMENT_LAYER
            for line, target in includes(os.path.join(core_dir, name))
            if is_json(target) or is_document_layer(target)]


def test_core_includes_nothing_from_the_layers_above():
    assert upper_layer_problems(CORE) == []


def test_sub_model_headers_know_no_json():
    assert sub_model_problems(CORE) == []


def test_the_scan_sees_the_core():
    # A wrong path or a renamed document-layer header must not pass quietly.
    names = sources(CORE)
    assert len(names) > 20, names
    assert DOCUMENT_LAYER <= set(names), DOCUMENT_LAYER - set(names)
    assert ("core/json_reader.h" in {t for _, t in includes(os.path.join(CORE, "document.h"))})


def test_the_checks_fail_on_bad_includes(tmp_path):
    bad = {
        "canvas.cpp": "#include <openvdb/openvdb.h>\n",
        "paper.cpp": '#include "io/canvas_file.h"\n',
        "preview.h": "#include <OpenImageIO/imageio.h>\n",
        "pencil.cpp": '  #  include "python/py_canvas.h"\n',
        "fixing.h": "#include <pybind11/pybind11.h>\n",
        "rng.h": '#include "cli/commands.h"\n',
        "optics.cpp": "#include <Python.h>\n",
        "eraser.h": '#include "core/json_reader.h"\n',
        "watering.h": "#include <nlohmann/json.hpp>\n",
        "pencil.h": '#include "core/tools.h"\n',
    }
    good = {
        "document.h": '#include "core/json_reader.h"\n#include "core/tools.h"\n',
        "tools.h": '#include "core/json_reader.h"\n#include "core/eraser.h"\n',
        "json_reader.h": "#include <nlohmann/json.hpp>\n",
        "json_reader.cpp": '#include "core/json_reader.h"\n',
        "canvas.h": '#include <vector>\n#include "core/large_buffer.h"\n// #include <openvdb/openvdb.h> (a comment)\n',
        "stroke_lanes.cpp": '#include "core/io_lanes.h"\n#include <tbb/parallel_for.h>\n',
    }
    for name, text in {**bad, **good}.items():
        (tmp_path / name).write_text("// SPDX-License-Identifier: GPL-3.0-or-later\n" + text)
    problems = upper_layer_problems(str(tmp_path)) + sub_model_problems(str(tmp_path))
    flagged = {p.split(":")[0] for p in problems}
    assert flagged == set(bad), problems
    assert len(problems) == len(bad), problems
