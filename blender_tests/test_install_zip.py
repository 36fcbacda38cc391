# SPDX-License-Identifier: GPL-3.0-or-later
"""(b) Install the add-on from the zip into a temporary user scripts folder."""
import glob
import importlib.util
import os
import subprocess
import sys

import addon_utils
import bpy
import pytest

from conftest import ADDON_PARENT, REPO

# 3.4's legacy add-on zip.  From 4.2 add-ons are extensions and the legacy zip
# with a native module is superseded by the extension (its bundled wheel);
# PyPI's bpy module also has no Blender binary for the batch child below.
pytestmark = pytest.mark.skipif(
    bpy.app.version >= (4, 2, 0),
    reason="Blender %s: the legacy add-on zip is superseded by the extension from 4.2 on"
           % bpy.app.version_string)


def _make_zip_module():
    spec = importlib.util.spec_from_file_location(
        "make_addon_zip", os.path.join(REPO, "scripts", "make_addon_zip.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _native_modules(module_dir):
    if not module_dir:
        return []
    found = sorted(glob.glob(os.path.join(module_dir, "_pencilvox*.so")))
    if not found:
        pytest.fail("--module-dir %s holds no _pencilvox*.so" % module_dir)
    return found


@pytest.fixture
def hidden_source_tree():
    """Take the source-tree pencilvox out of sys.modules / sys.path for the test."""
    saved_modules = {k: v for k, v in sys.modules.items()
                     if k == "pencilvox" or k.startswith("pencilvox.")}
    for k in saved_modules:
        del sys.modules[k]
    saved_path = list(sys.path)
    sys.path[:] = [p for p in sys.path if os.path.abspath(p) != ADDON_PARENT]
    try:
        yield
    finally:
        for k in [k for k in sys.modules if k == "pencilvox" or k.startswith("pencilvox.")]:
            del sys.modules[k]
        sys.modules.update(saved_modules)
        sys.path[:] = saved_path


@pytest.fixture
def user_scripts(tmp_path, hidden_source_tree):
    old = os.environ.get("BLENDER_USER_SCRIPTS")
    scripts = tmp_path / "scripts"
    scripts.mkdir()
    os.environ["BLENDER_USER_SCRIPTS"] = str(scripts)
    try:
        yield scripts
    finally:
        try:
            addon_utils.disable("pencilvox", default_set=True)
        except Exception:
            pass
        if old is None:
            del os.environ["BLENDER_USER_SCRIPTS"]
        else:
            os.environ["BLENDER_USER_SCRIPTS"] = old
        sys.path[:] = [p for p in sys.path if not p.startswith(str(scripts))]
        addon_utils.modules_refresh()


def test_install_enable_disable(tmp_path, user_scripts, module_dir, canvas, blender_binary):
    modules = _native_modules(module_dir)
    zip_path = str(tmp_path / "pencilvox-addon.zip")
    names = _make_zip_module().make_zip(os.path.join(ADDON_PARENT, "pencilvox"), modules, zip_path)
    assert all(n.startswith("pencilvox/") for n in names)
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)

    addons_dir = bpy.utils.user_resource('SCRIPTS', path="addons")
    assert addons_dir.startswith(str(user_scripts)), addons_dir
    assert bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True) == {'FINISHED'}
    installed = os.path.join(addons_dir, "pencilvox")
    assert os.path.isfile(os.path.join(installed, "__init__.py"))
    for m in modules:
        assert os.path.isfile(os.path.join(installed, os.path.basename(m)))

    assert bpy.ops.preferences.addon_enable(module="pencilvox") == {'FINISHED'}
    mod = sys.modules["pencilvox"]
    assert os.path.realpath(mod.__file__).startswith(os.path.realpath(installed)), mod.__file__
    assert "pencilvox" in bpy.context.preferences.addons
    assert hasattr(bpy.types, "PENCILVOX_OT_import_vdb")
    if modules:
        native = mod.native()
        assert native is not None, "installed add-on cannot import its native module"
        assert os.path.dirname(native.__file__) == os.path.dirname(mod.__file__)
    else:
        assert mod.native() is None

    # The installed copy imports a canvas.
    assert bpy.ops.pencilvox.import_vdb(filepath=canvas.path, setup_render=True) == {'FINISHED'}
    ob = bpy.context.view_layer.objects.active
    assert ob.type == 'VOLUME' and ob.data.grids.is_loaded

    assert bpy.ops.preferences.addon_disable(module="pencilvox") == {'FINISHED'}
    assert "pencilvox" not in bpy.context.preferences.addons
    assert not hasattr(bpy.types, "PENCILVOX_OT_import_vdb")
    assert "pencilvox" not in bpy.types.Scene.bl_rna.properties.keys()

    # The batch entry point works from the installed copy too.
    out = str(tmp_path / "installed.png")
    proc = subprocess.run(
        [blender_binary, "-b", "--factory-startup", "--python",
         os.path.join(installed, "batch_render.py"), "--",
         "--vdb", canvas.path, "-o", out, "--resolution", "48x36", "--samples", "2",
         "--volume-bounces", "2"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert os.path.isfile(out)
    assert "render time" in proc.stdout
