# SPDX-License-Identifier: GPL-3.0-or-later
"""The Blender 4.2+ extension as built (scripts/build-extension.sh):
one version everywhere, the zip's layout and manifest, and the bundled
wheel's module loading no shared library from outside the wheel except
those the manylinux policy leaves to the system (ldd).

The zip: PENCILVOX_EXTENSION_ZIP, else build/pencilvox-extension.zip; the
tests that need it fail when it is missing (scripts/build.sh makes it).
"""
import ast
import os
import re
import subprocess
import sys
import tomllib
import zipfile

import pytest

from conftest import ADDON_PARENT, REPO

PACKAGE = os.path.join(ADDON_PARENT, "pencilvox")
TEMPLATE = os.path.join(ADDON_PARENT, "blender_manifest.toml.in")

# What the module may load from outside the wheel, by soname.
# glibc's own libraries:
GLIBC = {"linux-vdso.so.1", "ld-linux-x86-64.so.2", "libc.so.6", "libm.so.6", "libpthread.so.0",
         "libdl.so.2", "librt.so.1", "libresolv.so.2", "libutil.so.1", "libmvec.so.1", "libanl.so.1",
         "libnsl.so.1"}
# the rest of auditwheel's manylinux policy list (lib_whitelist of
# manylinux_2_35 in auditwheel 6.8.2), which it never bundles: GCC's runtime
# (libstdc++, libgcc_s), zlib, expat, GLib, X11 (Blender itself links X11,
# Xext, Xrender, GL, SM, ICE), libatomic:
POLICY = {"libstdc++.so.6", "libgcc_s.so.1", "libz.so.1", "libexpat.so.1", "libglib-2.0.so.0",
          "libgobject-2.0.so.0", "libgthread-2.0.so.0", "libX11.so.6", "libXext.so.6",
          "libXrender.so.1", "libGL.so.1", "libSM.so.6", "libICE.so.6", "libatomic.so.1"}
# and what those policy libraries need themselves on Debian 12 (auditwheel
# leaves a policy library's own dependencies to the system too): GLib's
# libffi and libpcre2-8, X11's libxcb, libXau, libXdmcp, libbsd, libmd
# (the last five are also Blender's own dependencies).
POLICY_DEPS = {"libffi.so.8", "libpcre2-8.so.0", "libxcb.so.1", "libXau.so.6", "libXdmcp.so.6",
               "libbsd.so.0", "libmd.so.0"}
OUTSIDE_ALLOWED = GLIBC | POLICY | POLICY_DEPS


def cmake_project_version():
    """The version in the top-level CMakeLists.txt project(), the one source."""
    with open(os.path.join(REPO, "CMakeLists.txt"), encoding="utf-8") as fh:
        m = re.search(r"^project\(pencilvox\s+VERSION\s+([0-9.]+)", fh.read(), re.M)
    assert m, "no project(pencilvox VERSION ...) in CMakeLists.txt"
    return m.group(1)


def bl_info_version():
    with open(os.path.join(PACKAGE, "__init__.py"), encoding="utf-8") as fh:
        tree = ast.parse(fh.read())
    for node in tree.body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "bl_info":
            return ".".join(str(v) for v in ast.literal_eval(node.value)["version"])
    raise AssertionError("no bl_info in the add-on's __init__.py")


def extension_zip():
    path = os.environ.get("PENCILVOX_EXTENSION_ZIP") or os.path.join(REPO, "build", "pencilvox-extension.zip")
    if not os.path.isfile(path):
        pytest.fail("no extension zip at %s: build it with `bash scripts/build-extension.sh`" % path)
    return path


def test_bl_info_is_the_cmake_version():
    # bl_info must stay a literal (Blender 3.4 reads it without running the
    # module), so it is a copy: this test keeps it equal to the CMake one.
    assert bl_info_version() == cmake_project_version()


def test_build_dirs_agree_with_cmakelists():
    for cache in ("build/CMakeCache.txt", "build/wheel/CMakeCache.txt"):
        path = os.path.join(REPO, cache)
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as fh:
                m = re.search(r"^CMAKE_PROJECT_VERSION:STATIC=(.*)$", fh.read(), re.M)
            assert m and m.group(1) == cmake_project_version(), cache


def test_template_has_no_version_of_its_own():
    with open(TEMPLATE, encoding="utf-8") as fh:
        text = fh.read()
    assert 'version = "@PENCILVOX_VERSION@"' in text
    assert "./wheels/@PENCILVOX_WHEEL@" in text


def test_built_zip_layout_and_manifest():
    z = zipfile.ZipFile(extension_zip())
    names = z.namelist()
    version = cmake_project_version()
    # Blender's extension layout: manifest and package files at the root.
    assert "blender_manifest.toml" in names and "__init__.py" in names
    assert "core/framing.py" in names and "batch_render.py" in names
    assert not any(n.startswith("pencilvox/") for n in names)
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names)
    wheels = [n for n in names if n.startswith("wheels/")]
    assert len(wheels) == 1 and wheels[0].endswith(".whl"), wheels
    # the module travels in the wheel only
    assert not any(os.path.basename(n).startswith("_pencilvox") for n in names)
    m = tomllib.loads(z.read("blender_manifest.toml").decode("utf-8"))
    assert m["schema_version"] == "1.0.0"
    assert m["id"] == "pencilvox" and m["type"] == "add-on"
    assert m["version"] == version == bl_info_version()
    assert m["blender_version_min"] == "4.2.0"
    assert m["license"] == ["SPDX:GPL-3.0-or-later"]
    assert m["platforms"] == ["linux-x64"]
    assert m["wheels"] == ["./" + wheels[0]]
    assert set(m["permissions"]) == {"files"}
    for reason in [m["tagline"]] + list(m["permissions"].values()):
        assert len(reason) <= 64 and reason[-1].isalnum(), reason   # Blender's rule for short texts
    # the wheel: this version, CPython 3.11, manylinux x86-64
    name = os.path.basename(wheels[0])
    dist, wversion, py, abi, plat = name[:-4].split("-")
    assert dist == "pencilvox_native" and wversion == version
    assert (py, abi) == ("cp311", "cp311")
    assert re.fullmatch(r"manylinux_2_(\d+)_x86_64", plat), plat


def _ldd_lines(so):
    proc = subprocess.run(["ldd", so], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert proc.returncode == 0, proc.stdout
    return [l.strip() for l in proc.stdout.splitlines() if l.strip()]


def _unpacked_wheel(tmp_path, folder):
    """The extension zip's wheel, unpacked into tmp_path / folder."""
    with zipfile.ZipFile(extension_zip()) as z:
        wheel = [n for n in z.namelist() if n.startswith("wheels/")][0]
        z.extract(wheel, tmp_path)
    with zipfile.ZipFile(tmp_path / wheel) as w:
        w.extractall(tmp_path / folder)
    return tmp_path / folder


def test_wheel_module_needs_nothing_outside_the_wheel_but_the_policys(tmp_path):
    unpacked = _unpacked_wheel(tmp_path, "unpacked")
    mods = [f for f in os.listdir(unpacked) if f.startswith("_pencilvox") and f.endswith(".so")]
    assert len(mods) == 1, os.listdir(unpacked)
    libs = unpacked / "pencilvox_native.libs"
    assert libs.is_dir()
    bundled = set(os.listdir(libs))
    for stem in ("libopenvdb", "libtbb", "libblosc", "libOpenImageIO", "libboost_iostreams",
                 "libImath", "libfmt"):
        assert any(b.startswith(stem + "-") for b in bundled), (stem, sorted(bundled)[:40])

    lines = _ldd_lines(str(unpacked / mods[0]))
    inside, outside, missing = [], [], []
    for line in lines:
        if "not found" in line:
            missing.append(line)
            continue
        soname = os.path.basename(line.split()[0])      # /lib64/ld-linux-x86-64.so.2 has no "=>"
        target = line.split("=>")[1].split("(")[0].strip() if "=>" in line else soname
        if os.path.realpath(target).startswith(os.path.realpath(str(libs)) + os.sep):
            inside.append(soname)
        else:
            outside.append((soname, target))
    print("ldd %s: %d libraries inside the wheel, outside: %s" % (mods[0], len(inside), outside))
    assert not missing, missing
    assert len(inside) > 50
    assert {s for s, _ in outside} <= OUTSIDE_ALLOWED, \
        sorted(s for s, _ in outside if s not in OUTSIDE_ALLOWED)
    # Not OpenVDB, TBB, Blosc, Boost, OIIO from the system: they are all inside.
    assert not any(s.startswith(("libopenvdb", "libtbb", "libblosc", "libboost", "libOpenImageIO"))
                   for s, _ in outside), outside


def test_wheel_module_imports_from_the_wheel(tmp_path):
    """The unpacked wheel's module imports in a plain /usr/bin/python3 and
    reports the CMake version, with its libraries from pencilvox_native.libs."""
    site = _unpacked_wheel(tmp_path, "site")
    code = ("import _pencilvox, sys; print(_pencilvox.__file__); print(_pencilvox.__version__); "
            "print('\\n'.join(sorted({l.split()[-1] for l in open('/proc/self/maps') if '.so' in l})))")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_LIBRARY_PATH")}
    env["PYTHONPATH"] = str(site)
    proc = subprocess.run([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, env=env, cwd=str(tmp_path))
    assert proc.returncode == 0, proc.stdout
    out = proc.stdout.splitlines()
    assert out[0].startswith(str(site)) and out[1] == cmake_project_version(), out[:2]
    maps = out[2:]
    assert any("/pencilvox_native.libs/libopenvdb-" in p for p in maps)
    assert not any(os.path.basename(p).startswith(("libopenvdb", "libOpenImageIO", "libtbb.so"))
                   and p.startswith(("/usr/lib", "/lib")) for p in maps), maps


def test_built_module_and_cli_report_the_cmake_version():
    build = os.path.join(REPO, "build")
    cli = os.path.join(build, "native", "cli", "pencilvox")
    if not os.access(cli, os.X_OK):
        pytest.skip("build/ not built (scripts/build.sh)")
    out = subprocess.run([cli, "--version"], stdout=subprocess.PIPE, text=True).stdout.strip()
    assert out == "pencilvox " + cmake_project_version()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = os.path.join(build, "native", "python")
    proc = subprocess.run([sys.executable, "-c", "import _pencilvox; print(_pencilvox.__version__)"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    assert proc.returncode == 0 and proc.stdout.strip() == cmake_project_version(), proc.stdout
