# SPDX-License-Identifier: GPL-3.0-or-later
"""The Blender 4.2+ extension (build/pencilvox-extension.zip, made by
scripts/build-extension.sh): Install from Disk into a fresh user profile,
enable, the native module from the bundled wheel, a Grease Pencil v3 drawing
baked.  Each case runs in a Blender of its own (extension_child.py) whose
user folders all point into a temporary profile, so nothing of this
process's (or the user's) profile is touched.

The zip: PENCILVOX_EXTENSION_ZIP, else build/pencilvox-extension.zip; a
missing zip fails.  Blender before 4.2 (Debian's 3.4) has no extension
system: skipped there, with the version in the reason.
"""
import json
import os
import subprocess
import sys

import bpy
import pytest

from conftest import REPO, python_in_blender_command

HERE = os.path.dirname(os.path.abspath(__file__))
CHILD = os.path.join(HERE, "extension_child.py")

pytestmark = pytest.mark.skipif(
    bpy.app.version < (4, 2, 0),
    reason="Blender %s has no extension system (extensions arrived in Blender 4.2); "
           "the legacy add-on zip is tested by test_install_zip.py" % bpy.app.version_string)


def extension_zip():
    path = os.environ.get("PENCILVOX_EXTENSION_ZIP") or os.path.join(REPO, "build", "pencilvox-extension.zip")
    if not os.path.isfile(path):
        pytest.fail("no extension zip at %s: build it with `bash scripts/build-extension.sh` "
                    "(scripts/build.sh runs it)" % path)
    return path


def profile_env(profile):
    """The environment of a Blender whose user profile is ``profile``:
    BLENDER_USER_RESOURCES moves all user folders; each one is also set on
    its own, and HOME, so no other variable or default reaches ~/.config."""
    env = dict(os.environ)
    env.update({
        "BLENDER_USER_RESOURCES": profile,
        "BLENDER_USER_CONFIG": os.path.join(profile, "config"),
        "BLENDER_USER_SCRIPTS": os.path.join(profile, "scripts"),
        "BLENDER_USER_EXTENSIONS": os.path.join(profile, "extensions"),
        "BLENDER_USER_DATAFILES": os.path.join(profile, "datafiles"),
        "HOME": profile,
    })
    # Nothing of the source tree or the build may be found by the child.
    env.pop("PYTHONPATH", None)
    env.pop("PENCILVOX_MODULE_DIR", None)
    return env


def run_child(tmp_path, phase, timeout=600):
    zip_path = extension_zip()
    profile = tmp_path / "profile"
    work = tmp_path / "work"
    profile.mkdir()
    work.mkdir()
    out = tmp_path / "result.json"
    cmd = python_in_blender_command() + [CHILD, "--", zip_path, str(profile), str(work), phase, str(out)]
    proc = subprocess.run(cmd, env=profile_env(str(profile)), cwd=str(work), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=timeout)
    result = json.loads(out.read_text()) if out.exists() else {}
    print(proc.stdout[-4000:])
    print(json.dumps(result, indent=1))
    assert proc.returncode == 0, "child failed (%d): %s\n%s" % (
        proc.returncode, result.get("error"), proc.stdout[-6000:])
    assert result.get("ok"), result
    return result, str(profile)


def test_manifest_passes_blenders_validator():
    """Blender's own extension tool (bl_pkg's blender_ext.py validate) accepts the zip."""
    tool = os.path.join(bpy.utils.system_resource('SCRIPTS'), "addons_core", "bl_pkg", "cli", "blender_ext.py")
    assert os.path.isfile(tool), tool
    proc = subprocess.run([sys.executable, tool, "validate", extension_zip()],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    assert proc.returncode == 0 and "Success" in proc.stdout, proc.stdout


def test_install_enable_imports_the_wheels_module(tmp_path):
    result, profile = run_child(tmp_path, "install")
    native = os.path.realpath(result["native_file"])
    assert native.startswith(os.path.realpath(profile) + os.sep), native
    assert not native.startswith(os.path.realpath(os.path.join(REPO, "build")) + os.sep), native
    assert "/extensions/.local/lib/python3.11/site-packages/" in native, native
    assert result["native_version"] == result["manifest_version"]
    assert result["libs_from_wheel"] > 0 and result["system_solver_libs"] == []


def test_new_drawing_gpv3_strokes_bake(tmp_path):
    result, _profile = run_child(tmp_path, "bake")
    assert result["new_drawing"] == ["FINISHED"] and result["bake"] == ["FINISHED"]
    assert result["strokes"] == 4
    assert result["pigment_sum"] > 0 and result["pigment_voxels"] > 0, result
    assert result["pigment_file_grids"]["pigment_k"] > 0
