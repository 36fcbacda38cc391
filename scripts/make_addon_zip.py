#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Zip the Blender add-on for Edit > Preferences > Add-ons > Install.

    python3 scripts/make_addon_zip.py --addon addon/pencilvox \\
        [--module build/native/python/_pencilvox.cpython-311-x86_64-linux-gnu.so ...] \\
        -o pencilvox-addon.zip

The zip's top folder is ``pencilvox/`` (the package, without __pycache__ and
*.pyc); each --module (the native _pencilvox extension, optional) is copied
inside the package, so ``from . import _pencilvox`` finds it once installed.
Entries are sorted and time-stamped 1980-01-01 so the zip is reproducible.
Written to a temporary name and renamed.
"""
import argparse
import os
import sys
import zipfile

EXCLUDE_DIRS = {"__pycache__", ".pytest_cache", ".mypy_cache"}
EXCLUDE_SUFFIXES = (".pyc", ".pyo", ".orig", ".rej", "~", ".swp")
FIXED_TIME = (1980, 1, 1, 0, 0, 0)


def package_files(addon_dir):
    """(path on disk, path in the zip) of every file of the package, sorted."""
    top = os.path.basename(os.path.normpath(addon_dir))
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
            out.append((full, top + "/" + rel))
    return out


def _add(zf, src, arcname, mode=None):
    info = zipfile.ZipInfo(arcname, FIXED_TIME)
    info.compress_type = zipfile.ZIP_DEFLATED
    st_mode = os.stat(src).st_mode if mode is None else mode
    info.external_attr = (st_mode & 0o777 | 0o100000) << 16
    with open(src, "rb") as fh:
        zf.writestr(info, fh.read())


def make_zip(addon_dir, modules, output):
    addon_dir = os.path.abspath(addon_dir)
    init = os.path.join(addon_dir, "__init__.py")
    if not os.path.isfile(init):
        raise ValueError("%s is not a package (no __init__.py)" % addon_dir)
    with open(init, encoding="utf-8") as fh:
        if "bl_info" not in fh.read():
            raise ValueError("%s has no bl_info: not a Blender add-on" % init)
    top = os.path.basename(addon_dir)
    entries = package_files(addon_dir)
    for m in modules:
        base = os.path.basename(m)
        if not os.path.isfile(m):
            raise ValueError("no such native module: %s" % m)
        if not (base.startswith("_pencilvox") and (base.endswith(".so") or base.endswith(".pyd"))):
            raise ValueError("--module must be a _pencilvox*.so / .pyd file, got %s" % base)
        entries.append((os.path.abspath(m), top + "/" + base))
    names = [a for _, a in entries]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ValueError("files given twice: %s" % ", ".join(sorted(dup)))
    output = os.path.abspath(output)
    tmp = "%s.tmp-%d" % (output, os.getpid())
    try:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
            for src, arc in sorted(entries, key=lambda e: e[1]):
                _add(zf, src, arc)
        os.replace(tmp, output)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return names


def main(argv=None):
    ap = argparse.ArgumentParser(description="Build the Pencilvox add-on zip.")
    ap.add_argument("--addon", default="addon/pencilvox", help="the add-on package folder")
    ap.add_argument("--module", action="append", default=[],
                    help="native _pencilvox*.so to ship inside the package (repeatable)")
    ap.add_argument("-o", "--output", required=True, help="zip to write")
    a = ap.parse_args(argv)
    try:
        names = make_zip(a.addon, a.module, a.output)
    except (ValueError, OSError) as exc:
        print("make_addon_zip: error: %s" % exc, file=sys.stderr)
        return 2
    print("wrote %s (%d files%s)" % (a.output, len(names),
                                     ", native: " + ", ".join(os.path.basename(m) for m in a.module)
                                     if a.module else ", no native module"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
