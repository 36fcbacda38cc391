# SPDX-License-Identifier: GPL-3.0-or-later
"""Run the tests that need Blender, inside Blender:

    blender -b --factory-startup --python-exit-code 1 --python blender_tests/run.py -- \\
        [--cli PATH_TO_pencilvox] [--module-dir DIR_WITH__pencilvox_so] [-k EXPR] [-x] [-v]

--cli: the solver CLI; the test canvas is then made with
       ``pencilvox paper --preset small --seed 3``.  Without it a stand-in
       canvas written with pyopenvdb (blender_tests/standin_canvas.py) is used;
       the report header says which.
--module-dir: folder holding the native _pencilvox*.so, shipped in the zip
       by the install test and imported through the installed add-on.
Exits with pytest's code; "no tests collected" counts as a failure.
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def main():
    # blender -b --python run.py -- ARGS, or PYTHON run.py ARGS where PYTHON has
    # the bpy module (scripts/setup-blenders.sh).
    if "--" in sys.argv:
        argv = sys.argv[sys.argv.index("--") + 1:]
    else:
        argv = sys.argv[1:] if sys.argv and sys.argv[0].endswith(".py") else []
    ap = argparse.ArgumentParser(prog="blender_tests/run.py")
    ap.add_argument("--cli", default=None, help="path to the pencilvox CLI")
    ap.add_argument("--module-dir", default=None, help="folder with _pencilvox*.so")
    ap.add_argument("-k", dest="keyword", default=None, help="pytest -k expression")
    ap.add_argument("-x", action="store_true", help="stop at the first failure")
    ap.add_argument("-v", action="store_true", help="verbose pytest output")
    a, extra = ap.parse_known_args(argv)

    sys.dont_write_bytecode = True      # no __pycache__ in the source tree
    for p in (HERE, os.path.join(REPO, "addon")):
        if p not in sys.path:
            sys.path.insert(0, p)
    import pytest

    args = [HERE, "-p", "no:cacheprovider", "-rfEs", "-v" if a.v else "-q",
            "--rootdir", HERE]
    if a.cli:
        args += ["--pencilvox-cli", os.path.abspath(a.cli)]
    if a.module_dir:
        args += ["--pencilvox-module-dir", os.path.abspath(a.module_dir)]
    if a.keyword:
        args += ["-k", a.keyword]
    if a.x:
        args.append("-x")
    args += extra
    code = int(pytest.main(args))
    if code == int(pytest.ExitCode.NO_TESTS_COLLECTED):
        print("blender_tests: no tests collected: failing", file=sys.stderr, flush=True)
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)


main()
