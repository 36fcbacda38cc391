# SPDX-License-Identifier: GPL-3.0-or-later
"""The artist's workflow inside Blender (-b), with the real solver module:

    blender -b --factory-startup -noaudio --python-exit-code 1 \\
        --python blender_tests/workflow/run.py -- --module-dir DIR [--cli PATH] [-k EXPR] [-v]

Its own Blender process: the _pencilvox module can be loaded only once per
process (pybind11 registers its types globally), and test_install_zip.py
loads the copy inside the installed zip.  blender_tests/test_workflow.py
runs this script, so the `blender_tests` ctest covers it.
Exits with pytest's code; "no tests collected" counts as a failure.
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def main():
    # blender -b --python run.py -- ARGS, or PYTHON run.py ARGS where PYTHON has
    # the bpy module (scripts/setup-blenders.sh).
    if "--" in sys.argv:
        argv = sys.argv[sys.argv.index("--") + 1:]
    else:
        argv = sys.argv[1:] if sys.argv and sys.argv[0].endswith(".py") else []
    ap = argparse.ArgumentParser(prog="blender_tests/workflow/run.py")
    ap.add_argument("--module-dir", required=True, help="folder with _pencilvox*.so")
    ap.add_argument("--cli", default=None, help="path to the pencilvox CLI")
    ap.add_argument("-k", dest="keyword", default=None)
    ap.add_argument("-x", action="store_true")
    ap.add_argument("-v", action="store_true")
    a, extra = ap.parse_known_args(argv)
    sys.dont_write_bytecode = True
    for p in (HERE, os.path.join(REPO, "addon")):
        if p not in sys.path:
            sys.path.insert(0, p)
    import pytest
    args = [HERE, "-p", "no:cacheprovider", "-rfEs", "-v" if a.v else "-q", "--rootdir", HERE,
            "--confcutdir", HERE, "--pencilvox-module-dir", os.path.abspath(a.module_dir)]
    if a.cli:
        args += ["--pencilvox-cli", os.path.abspath(a.cli)]
    if a.keyword:
        args += ["-k", a.keyword]
    if a.x:
        args.append("-x")
    code = int(pytest.main(args + extra))
    if code == int(pytest.ExitCode.NO_TESTS_COLLECTED):
        print("workflow tests: no tests collected: failing", file=sys.stderr, flush=True)
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)


main()
