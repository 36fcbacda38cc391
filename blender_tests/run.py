# SPDX-License-Identifier: GPL-3.0-or-later
"""Run the tests that need Blender, inside Blender:

    blender -b --factory-startup -noaudio --python-exit-code 1 --python blender_tests/run.py -- \\
        [--suite blender|workflow|PATH] [--cli PATH_TO_pencilvox] [--module-dir DIR_WITH__pencilvox_so] \\
        [-k EXPR] [-x] [-v] [PYTEST_ARGS...]

or, with a bpy module (scripts/setup-blenders.sh), ``.venvs/bpy-4.5/bin/python
blender_tests/run.py ARGS`` (``--`` optional).

--suite: ``blender`` (the default): blender_tests, which starts the workflow
       suite in a Blender of its own (test_workflow.py); ``workflow``:
       blender_tests/workflow alone, in this Blender.  The workflow suite needs
       a process of its own: the _pencilvox module can be loaded only once per
       process (pybind11 registers its types globally), and
       test_install_zip.py loads the copy inside the installed zip.  A PATH (a
       test file or folder, e.g. blender_tests/workflow/test_bake.py) runs
       with the settings of the suite it is in.
--cli: the solver CLI; the test canvas is then made with
       ``pencilvox paper --preset small --seed 3``.  Without it a stand-in
       canvas written with pyopenvdb (blender_tests/standin_canvas.py) is used;
       the report header says which.
--module-dir: folder holding the native _pencilvox*.so: shipped in the zip by
       the install test and imported through the installed add-on; the
       workflow suite (which bakes) requires it.
Exits with pytest's code; "no tests collected" counts as a failure.
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
WORKFLOW = os.path.join(HERE, "workflow")
SUITES = {"blender": HERE, "workflow": WORKFLOW}


def suite_of(target):
    """(suite folder, tests to run) for a suite name or a path."""
    if target in SUITES:
        return SUITES[target], SUITES[target]
    path = os.path.abspath(target)
    if not os.path.exists(path):
        raise SystemExit("blender_tests/run.py: --suite %s: neither %s nor an existing path"
                         % (target, " / ".join(SUITES)))
    inside = os.path.commonpath([path, WORKFLOW]) == WORKFLOW
    return (WORKFLOW if inside else HERE), path


def main():
    # blender -b --python run.py -- ARGS, or PYTHON run.py ARGS where PYTHON has
    # the bpy module (scripts/setup-blenders.sh).
    if "--" in sys.argv:
        argv = sys.argv[sys.argv.index("--") + 1:]
    else:
        argv = sys.argv[1:] if sys.argv and sys.argv[0].endswith(".py") else []
    ap = argparse.ArgumentParser(prog="blender_tests/run.py")
    ap.add_argument("--suite", default="blender",
                    help="blender (default), workflow, or a test file / folder")
    ap.add_argument("--cli", default=None, help="path to the pencilvox CLI")
    ap.add_argument("--module-dir", default=None, help="folder with _pencilvox*.so")
    ap.add_argument("-k", dest="keyword", default=None, help="pytest -k expression")
    ap.add_argument("-x", action="store_true", help="stop at the first failure")
    ap.add_argument("-v", action="store_true", help="verbose pytest output")
    a, extra = ap.parse_known_args(argv)
    suite, target = suite_of(a.suite)
    if suite == WORKFLOW and not a.module_dir:
        ap.error("the workflow suite needs --module-dir (it bakes with the solver module)")

    sys.dont_write_bytecode = True      # no __pycache__ in the source tree
    for p in (suite, os.path.join(REPO, "addon")):
        if p not in sys.path:
            sys.path.insert(0, p)
    import pytest

    args = [target, "-p", "no:cacheprovider", "-rfEs", "-v" if a.v else "-q", "--rootdir", suite]
    if suite == WORKFLOW:   # blender_tests/conftest.py is the other suite's
        args += ["--confcutdir", suite]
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
        print("%s: no tests collected: failing" % ("workflow tests" if suite == WORKFLOW else "blender_tests"),
              file=sys.stderr, flush=True)
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)


main()
