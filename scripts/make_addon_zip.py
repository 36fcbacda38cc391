#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Zip the Blender add-on: the legacy add-on zip (Blender 3.4, bl_info) or
the Blender 4.2+ extension zip (blender_manifest.toml, bundled wheel).

    python3 scripts/make_addon_zip.py --addon addon/pencilvox \\
        [--module build/native/python/_pencilvox.cpython-311-x86_64-linux-gnu.so ...] \\
        -o pencilvox-addon.zip

The legacy zip's top folder is ``pencilvox/`` (the package, without
__pycache__ and *.pyc, with the repository's data/*.json in pencilvox/data/);
each --module (the native _pencilvox extension,
optional) is copied inside the package, so ``from . import _pencilvox`` finds
it once installed (Edit > Preferences > Add-ons > Install).

    python3 scripts/make_addon_zip.py --extension --addon addon/pencilvox \\
        --manifest addon/blender_manifest.toml.in --version 0.1.0 \\
        --wheel build/wheelhouse/pencilvox_native-0.1.0-cp311-cp311-manylinux_2_35_x86_64.whl \\
        -o pencilvox-extension.zip

The extension zip (Install from Disk, or ``blender --command extension
install-file``) has the package's files at its root, beside
blender_manifest.toml (the --manifest template with @PENCILVOX_VERSION@ and
@PENCILVOX_WHEEL@ filled in) and wheels/<each --wheel>; Blender installs the
wheels into its extension site-packages, so ``import _pencilvox`` finds the
module. scripts/build-extension.sh passes the CMake project version.

Both: entries are sorted and time-stamped 1980-01-01 so the zip is
reproducible; written to a temporary name and renamed.
"""
import argparse
import os
import re
import sys
import zipfile

EXCLUDE_DIRS = {"__pycache__", ".pytest_cache", ".mypy_cache"}
EXCLUDE_SUFFIXES = (".pyc", ".pyo", ".orig", ".rej", "~", ".swp")
FIXED_TIME = (1980, 1, 1, 0, 0, 0)
MANIFEST = "blender_manifest.toml"
# PEP 440 release numbers only: what CMake's project(VERSION) allows.
VERSION_RE = re.compile(r"^[0-9]+(\.[0-9]+){0,3}$")


def package_files(addon_dir, prefix=None):
    """(path on disk, path in the zip) of every file of the package, sorted.
    Paths in the zip start with ``prefix`` (default: the package's folder name
    and a slash; "" puts the package's files at the zip's root)."""
    if prefix is None:
        prefix = os.path.basename(os.path.normpath(addon_dir)) + "/"
    out = []
    for root, dirs, files in os.walk(addon_dir):
        dirs[:] = sorted(d for d in dirs if d not in EXCLUDE_DIRS and not d.startswith("."))
        for f in sorted(files):
            if f.endswith(EXCLUDE_SUFFIXES) or f.startswith("."):
                continue
            # A native module lying in the source package (a developer's copy)
            # is not shipped unless given with --module.
            if f.startswith("_pencilvox") and (f.endswith(".so") or f.endswith(".pyd")):
                continue
            full = os.path.join(root, f)
            rel = os.path.relpath(full, addon_dir).replace(os.sep, "/")
            out.append((full, prefix + rel))
    return out


# The facts the add-on shares with the C++ core (data/*.json): the package
# reads them from its data/ folder once installed (core/facts.py).
DEFAULT_DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data")


def data_files(data_dir, prefix):
    """(path on disk, path in the zip) of every data/*.json, under ``prefix``data/."""
    if not os.path.isdir(data_dir):
        raise ValueError("no data folder %s (the repository's data/)" % data_dir)
    names = sorted(f for f in os.listdir(data_dir) if f.endswith(".json"))
    if not names:
        raise ValueError("no .json files in %s" % data_dir)
    return [(os.path.join(data_dir, f), prefix + "data/" + f) for f in names]


def _add(zf, src, arcname, compress=True):
    """One entry: ``src`` is a file's path (its permission bits are kept) or
    the entry's bytes (mode 0644)."""
    info = zipfile.ZipInfo(arcname, FIXED_TIME)
    info.compress_type = zipfile.ZIP_DEFLATED if compress else zipfile.ZIP_STORED
    if isinstance(src, bytes):
        data, st_mode = src, 0o644
    else:
        st_mode = os.stat(src).st_mode
        with open(src, "rb") as fh:
            data = fh.read()
    info.external_attr = (st_mode & 0o777 | 0o100000) << 16
    zf.writestr(info, data)


def _check_package(addon_dir):
    addon_dir = os.path.abspath(addon_dir)
    if not os.path.isfile(os.path.join(addon_dir, "__init__.py")):
        raise ValueError("%s is not a package (no __init__.py)" % addon_dir)
    return addon_dir


def _write_zip(entries, output, stored=()):
    """Write (source, arcname) entries sorted by name, atomically. Names in
    ``stored`` are not deflated again (wheels are zips already)."""
    names = [a for _, a in entries]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError("files given twice: %s" % ", ".join(sorted(dup)))
    output = os.path.abspath(output)
    tmp = "%s.tmp-%d" % (output, os.getpid())
    try:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
            for src, arc in sorted(entries, key=lambda e: e[1]):
                _add(zf, src, arc, compress=arc not in stored)
        os.replace(tmp, output)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return names


def make_zip(addon_dir, modules, output, data_dir=DEFAULT_DATA):
    """The legacy add-on zip (bl_info; Blender 3.4's Install)."""
    addon_dir = _check_package(addon_dir)
    init = os.path.join(addon_dir, "__init__.py")
    with open(init, encoding="utf-8") as fh:
        if "bl_info" not in fh.read():
            raise ValueError("%s has no bl_info: not a Blender add-on" % init)
    top = os.path.basename(addon_dir)
    entries = package_files(addon_dir) + data_files(data_dir, top + "/")
    for m in modules:
        base = os.path.basename(m)
        if not os.path.isfile(m):
            raise ValueError("no such native module: %s" % m)
        if not (base.startswith("_pencilvox") and (base.endswith(".so") or base.endswith(".pyd"))):
            raise ValueError("--module must be a _pencilvox*.so / .pyd file, got %s" % base)
        entries.append((os.path.abspath(m), top + "/" + base))
    return _write_zip(entries, output)


def wheel_version(wheel):
    """The version field of a wheel's file name
    (``{name}-{version}(-{build})?-{python}-{abi}-{platform}.whl``)."""
    base = os.path.basename(wheel)
    parts = base[:-len(".whl")].split("-") if base.endswith(".whl") else []
    if not 5 <= len(parts) <= 6:
        raise ValueError("not a wheel file name ({name}-{version}-{python}-{abi}-{platform}.whl): %s" % base)
    return parts[1]


def render_manifest(template, version, wheels):
    """The manifest text: ``template`` with @PENCILVOX_VERSION@ and
    @PENCILVOX_WHEEL@ (the one wheel's file name) filled in."""
    if not VERSION_RE.match(version or ""):
        raise ValueError("--version must be a release number like 0.1.0, got %r" % version)
    if len(wheels) != 1:
        raise ValueError("the manifest template names one wheel; got %d" % len(wheels))
    text = template.replace("@PENCILVOX_VERSION@", version)
    text = text.replace("@PENCILVOX_WHEEL@", os.path.basename(wheels[0]))
    left = sorted(set(re.findall(r"@[A-Z_]+@", text)))
    if left:
        raise ValueError("manifest template has unknown placeholders: %s" % ", ".join(left))
    return text


def make_extension_zip(addon_dir, manifest_template, version, wheels, output, data_dir=DEFAULT_DATA):
    """The Blender 4.2+ extension zip: the package's files and the filled-in
    blender_manifest.toml at the root, each wheel in wheels/."""
    addon_dir = _check_package(addon_dir)
    if not os.path.isfile(manifest_template):
        raise ValueError("no such manifest template: %s" % manifest_template)
    for w in wheels:
        if not os.path.isfile(w):
            raise ValueError("no such wheel: %s" % w)
        if wheel_version(w) != version:
            raise ValueError("wheel %s is version %s, the manifest says %s: rebuild the wheel"
                             % (os.path.basename(w), wheel_version(w), version))
    with open(manifest_template, encoding="utf-8") as fh:
        manifest = render_manifest(fh.read(), version, wheels)
    entries = package_files(addon_dir, prefix="") + data_files(data_dir, "")
    if any(a == MANIFEST for _, a in entries):
        raise ValueError("%s has a %s of its own: the manifest is generated" % (addon_dir, MANIFEST))
    entries.append((manifest.encode("utf-8"), MANIFEST))
    stored = set()
    for w in wheels:
        arc = "wheels/" + os.path.basename(w)
        entries.append((os.path.abspath(w), arc))
        stored.add(arc)
    return _write_zip(entries, output, stored)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Build the Pencilvox add-on zip or extension zip.")
    ap.add_argument("--addon", default="addon/pencilvox", help="the add-on package folder")
    ap.add_argument("--module", action="append", default=[],
                    help="legacy zip: native _pencilvox*.so to ship inside the package (repeatable)")
    ap.add_argument("--extension", action="store_true",
                    help="make the Blender 4.2+ extension zip (needs --manifest, --version, --wheel)")
    ap.add_argument("--manifest", help="extension: the blender_manifest.toml template")
    ap.add_argument("--version", help="extension: the version (the CMake project version)")
    ap.add_argument("--wheel", action="append", default=[],
                    help="extension: a wheel to bundle in wheels/ (repeatable)")
    ap.add_argument("--data", default=DEFAULT_DATA,
                    help="the shared facts to ship in the package's data/ (default: the repository's data/)")
    ap.add_argument("-o", "--output", required=True, help="zip to write")
    a = ap.parse_args(argv)
    try:
        if a.extension:
            if a.module:
                raise ValueError("--module is for the legacy zip: the extension's module comes in --wheel")
            if not (a.manifest and a.version and a.wheel):
                raise ValueError("--extension needs --manifest, --version and --wheel")
            names = make_extension_zip(a.addon, a.manifest, a.version, a.wheel, a.output, a.data)
        else:
            if a.manifest or a.version or a.wheel:
                raise ValueError("--manifest, --version and --wheel need --extension")
            names = make_zip(a.addon, a.module, a.output, a.data)
    except (ValueError, OSError) as exc:
        print("make_addon_zip: error: %s" % exc, file=sys.stderr)
        return 2
    if a.extension:
        print("wrote %s (%d files, version %s, wheels: %s)"
              % (a.output, len(names), a.version, ", ".join(os.path.basename(w) for w in a.wheel)))
    else:
        print("wrote %s (%d files%s)" % (a.output, len(names),
                                         ", native: " + ", ".join(os.path.basename(m) for m in a.module)
                                         if a.module else ", no native module"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
