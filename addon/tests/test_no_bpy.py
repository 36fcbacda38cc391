# SPDX-License-Identifier: GPL-3.0-or-later
import ast
import os
import sys

from conftest import ADDON_PARENT

CORE = os.path.join(ADDON_PARENT, "pencilvox", "core")


def test_package_imports_without_bpy():
    assert "bpy" not in sys.modules
    import pencilvox
    import pencilvox.core.canvas_info  # noqa: F401
    import pencilvox.core.framing  # noqa: F401
    assert pencilvox.bpy is None
    assert pencilvox.bl_info["blender"] == (3, 4, 0)
    assert not hasattr(pencilvox, "register")
    assert "bpy" not in sys.modules


def test_core_never_imports_bpy():
    for name in sorted(os.listdir(CORE)):
        if not name.endswith(".py"):
            continue
        tree = ast.parse(open(os.path.join(CORE, name), encoding="utf-8").read())
        for node in ast.walk(tree):
            mods = []
            if isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                mods = [node.module]
            assert not any(m.split(".")[0] in ("bpy", "bpy_extras", "mathutils") for m in mods), \
                (name, mods)


def test_every_source_file_has_spdx_line():
    for root, _dirs, files in os.walk(os.path.join(ADDON_PARENT, "pencilvox")):
        for f in files:
            if f.endswith(".py"):
                first = open(os.path.join(root, f), encoding="utf-8").readline()
                assert first.strip() == "# SPDX-License-Identifier: GPL-3.0-or-later", f


def test_native_is_optional():
    import pencilvox
    assert pencilvox.native() is None or hasattr(pencilvox.native(), "__file__")
