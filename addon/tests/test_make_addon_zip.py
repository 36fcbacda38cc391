# SPDX-License-Identifier: GPL-3.0-or-later
import importlib.util
import os
import subprocess
import sys
import zipfile

import pytest

from conftest import ADDON_PARENT, REPO

SCRIPT = os.path.join(REPO, "scripts", "make_addon_zip.py")


@pytest.fixture
def mz():
    spec = importlib.util.spec_from_file_location("make_addon_zip", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_zip_layout(tmp_path):
    so = tmp_path / "_pencilvox.cpython-311-x86_64-linux-gnu.so"
    so.write_bytes(b"\x7fELF fake")
    out = tmp_path / "pencilvox-addon.zip"
    p = subprocess.run([sys.executable, SCRIPT, "--addon", os.path.join(ADDON_PARENT, "pencilvox"),
                        "--module", str(so), "-o", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    names = zipfile.ZipFile(out).namelist()
    assert "pencilvox/__init__.py" in names
    assert "pencilvox/core/framing.py" in names
    assert "pencilvox/batch_render.py" in names
    assert "pencilvox/" + so.name in names
    assert all(n.startswith("pencilvox/") for n in names)
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)
    assert not any(".tmp-" in f for f in os.listdir(tmp_path))


def test_zip_is_reproducible(tmp_path, mz):
    a, b = tmp_path / "a.zip", tmp_path / "b.zip"
    mz.make_zip(os.path.join(ADDON_PARENT, "pencilvox"), [], str(a))
    mz.make_zip(os.path.join(ADDON_PARENT, "pencilvox"), [], str(b))
    assert a.read_bytes() == b.read_bytes()


def test_zip_errors(tmp_path, mz):
    with pytest.raises(ValueError, match="no such native module"):
        mz.make_zip(os.path.join(ADDON_PARENT, "pencilvox"), [str(tmp_path / "nope.so")],
                    str(tmp_path / "z.zip"))
    other = tmp_path / "libfoo.so"
    other.write_bytes(b"x")
    with pytest.raises(ValueError, match="_pencilvox"):
        mz.make_zip(os.path.join(ADDON_PARENT, "pencilvox"), [str(other)], str(tmp_path / "z.zip"))
    with pytest.raises(ValueError, match="not a package"):
        mz.make_zip(str(tmp_path), [], str(tmp_path / "z.zip"))
    p = subprocess.run([sys.executable, SCRIPT, "--addon", str(tmp_path), "-o",
                        str(tmp_path / "z.zip")], capture_output=True, text=True)
    assert p.returncode == 2 and "error" in p.stderr
    assert not (tmp_path / "z.zip").exists()


# -- the Blender 4.2+ extension zip ---------------------------------------------

TEMPLATE = os.path.join(ADDON_PARENT, "blender_manifest.toml.in")
WHEEL = "pencilvox_native-0.1.0-cp311-cp311-manylinux_2_35_x86_64.whl"


def _fake_wheel(tmp_path, name=WHEEL):
    w = tmp_path / name
    with zipfile.ZipFile(w, "w") as z:
        z.writestr("_pencilvox.cpython-311-x86_64-linux-gnu.so", b"\x7fELF fake")
    return w


def test_extension_zip_layout(tmp_path):
    import tomllib
    w = _fake_wheel(tmp_path)
    out = tmp_path / "pencilvox-extension.zip"
    p = subprocess.run([sys.executable, SCRIPT, "--extension", "--addon", os.path.join(ADDON_PARENT, "pencilvox"),
                        "--manifest", TEMPLATE, "--version", "0.1.0", "--wheel", str(w), "-o", str(out)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    z = zipfile.ZipFile(out)
    names = z.namelist()
    # Blender's extension layout: everything at the root, the wheel in wheels/.
    assert "blender_manifest.toml" in names and "__init__.py" in names and "core/framing.py" in names
    assert "wheels/" + WHEEL in names
    assert not any(n.startswith("pencilvox/") for n in names)
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)
    assert z.getinfo("wheels/" + WHEEL).compress_type == zipfile.ZIP_STORED   # a zip already
    assert z.read("wheels/" + WHEEL) == w.read_bytes()
    text = z.read("blender_manifest.toml").decode("utf-8")
    assert "@" not in text.replace("SPDX", "")
    m = tomllib.loads(text)
    assert m["version"] == "0.1.0" and m["wheels"] == ["./wheels/" + WHEEL]
    assert m["id"] == "pencilvox" and m["blender_version_min"] == "4.2.0"
    assert not any(".tmp-" in f for f in os.listdir(tmp_path))


def test_extension_zip_is_reproducible(tmp_path, mz):
    w = _fake_wheel(tmp_path)
    a, b = tmp_path / "a.zip", tmp_path / "b.zip"
    for out in (a, b):
        mz.make_extension_zip(os.path.join(ADDON_PARENT, "pencilvox"), TEMPLATE, "0.1.0", [str(w)], str(out))
    assert a.read_bytes() == b.read_bytes()


def test_extension_zip_errors(tmp_path, mz):
    pkg = os.path.join(ADDON_PARENT, "pencilvox")
    w = _fake_wheel(tmp_path)
    out = str(tmp_path / "z.zip")
    with pytest.raises(ValueError, match="version 0.1.0, the manifest says 0.2.0"):
        mz.make_extension_zip(pkg, TEMPLATE, "0.2.0", [str(w)], out)
    with pytest.raises(ValueError, match="release number"):
        mz.render_manifest("version = \"@PENCILVOX_VERSION@\"", "0.1.0-dev", [str(w)])
    with pytest.raises(ValueError, match="unknown placeholders: @OTHER@"):
        mz.render_manifest("@PENCILVOX_VERSION@ @OTHER@", "0.1.0", [str(w)])
    with pytest.raises(ValueError, match="no such wheel"):
        mz.make_extension_zip(pkg, TEMPLATE, "0.1.0", [str(tmp_path / WHEEL.replace("0.1.0", "9"))], out)
    bad = _fake_wheel(tmp_path, "pencilvox.whl")
    with pytest.raises(ValueError, match="not a wheel file name"):
        mz.make_extension_zip(pkg, TEMPLATE, "0.1.0", [str(bad)], out)
    base = [sys.executable, SCRIPT, "--addon", pkg, "-o", out]
    for extra in (["--extension", "--manifest", TEMPLATE, "--version", "0.1.0"],          # no --wheel
                  ["--extension", "--manifest", TEMPLATE, "--version", "0.1.0", "--wheel", str(w),
                   "--module", str(w)],                                                   # module outside the wheel
                  ["--version", "0.1.0"]):                                                # without --extension
        p = subprocess.run(base + extra, capture_output=True, text=True)
        assert p.returncode == 2 and "error" in p.stderr, (extra, p.stderr)
    assert not os.path.exists(out)
