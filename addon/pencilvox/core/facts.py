# SPDX-License-Identifier: GPL-3.0-or-later
"""The facts the add-on shares with the C++ core: data/*.json, read here. No bpy.

Each fact that crosses languages (the paper looks, the paper's fields and
presets, the named pigments, the render options and presets) is stated once,
in a JSON file of the repository's data/ folder; the core compiles the same
files in (native/core/CMakeLists.txt) and tests pin the values on both
sides.  Installed, the add-on carries a copy in pencilvox/data/
(scripts/make_addon_zip.py puts it there); run from the source tree it reads
<repository>/data/ itself.
"""
import functools
import json
import os

_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))   # .../pencilvox
# Installed (zip or extension) first, then the source tree's data/ folder.
SEARCH_PATH = (os.path.join(_PACKAGE, "data"),
               os.path.join(os.path.dirname(os.path.dirname(_PACKAGE)), "data"))
NAMES = ("paper_looks", "paper_presets", "pigments", "render_options")


def data_dir():
    """The folder holding the data files: the installed copy or the source tree's."""
    for d in SEARCH_PATH:
        if os.path.isfile(os.path.join(d, "paper_looks.json")):
            return d
    raise FileNotFoundError("Pencilvox's data files are missing (looked in %s): reinstall the add-on"
                            % " and ".join(SEARCH_PATH))


def path(name):
    """The file of one fact, e.g. path("pigments") -> .../data/pigments.json."""
    if name not in NAMES:
        raise KeyError("no data file %r (one of %s)" % (name, ", ".join(NAMES)))
    return os.path.join(data_dir(), name + ".json")


@functools.lru_cache(maxsize=None)
def load(name):
    """The parsed file, checked to be of its format (``pencilvox.<name>/1``)."""
    p = path(name)
    with open(p, encoding="utf-8") as fh:
        data = json.load(fh)
    expected = "pencilvox.%s/1" % name
    if data.get("format") != expected:
        raise ValueError("%s: format %r, expected %r" % (p, data.get("format"), expected))
    return data
