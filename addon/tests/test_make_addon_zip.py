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
