# SPDX-License-Identifier: GPL-3.0-or-later
"""Static checks of how the add-on's modules use each other (ast, no bpy):

* no module uses another module's private names: ``X._name`` where X was
  imported from the package (``from . import X``, ``from .core import X``,
  ``import pencilvox.X``), or ``from .X import _name``.  What is shared gets
  a public name (or moves);
* operators live in operators.py (the canvas) and drawing_ops.py (the
  drawing): the rule in operators.py's docstring;
* operators report failures through reporting.py, not ``report({'ERROR'}, ...)``.
"""
import ast
import os

from conftest import ADDON_PARENT

PACKAGE = os.path.join(ADDON_PARENT, "pencilvox")
OPERATOR_MODULES = {"operators.py", "drawing_ops.py"}


def _sources():
    for root, _dirs, files in os.walk(PACKAGE):
        for f in sorted(files):
            if f.endswith(".py"):
                path = os.path.join(root, f)
                with open(path, encoding="utf-8") as fh:
                    yield os.path.relpath(path, PACKAGE), fh.read()


def _private(name):
    return name.startswith("_") and not name.startswith("__")


def _from_package(node):
    return node.level > 0 or (node.module or "").split(".")[0] == "pencilvox"


def private_uses(source):
    """(line, text) of each use of another package module's private name in ``source``.

    ``from . import _name`` (no module) is a submodule (the native _pencilvox)
    and is allowed.  Imports anywhere in the file count (the add-on imports
    inside functions too)."""
    tree = ast.parse(source)
    imported = set()
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and _from_package(node):
            for alias in node.names:
                imported.add(alias.asname or alias.name)
                if node.module is not None and _private(alias.name):
                    found.append((node.lineno, "from %s%s import %s"
                                  % ("." * node.level, node.module, alias.name)))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "pencilvox":
                    imported.add(alias.asname or "pencilvox")
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            root = node.value
            while isinstance(root, ast.Attribute):
                root = root.value
            if isinstance(root, ast.Name) and root.id in imported:
                found.append((node.lineno, ast.unparse(node)))
    return sorted(found)


def test_the_check_finds_private_uses():
    source = '''
from . import volumes, shading as sh
from .core import bake_job
from .operators import _apply
import pencilvox.drawing
from . import _pencilvox

def f(self, ob, _local):
    volumes._load_grids(ob.data, "x")
    sh._attribute(None, "k", (0, 0))
    bake_job._RUNNING["job"] = None
    pencilvox.drawing._gp_material("m", (1, 1, 1, 1))
    self._timer = _local._x          # not modules of the package
    volumes.__name__, volumes.load_grids   # dunder and public names are fine
    _pencilvox.version()
'''
    assert [text for _line, text in private_uses(source)] == [
        "from .operators import _apply",
        "volumes._load_grids",
        "sh._attribute",
        "bake_job._RUNNING",
        "pencilvox.drawing._gp_material",
    ]


def test_no_module_uses_another_modules_private_names():
    bad = ["%s:%d: %s" % (name, line, text)
           for name, source in _sources() for line, text in private_uses(source)]
    assert bad == [], "private names used across modules:\n" + "\n".join(bad)


def _operator_classes(source):
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ClassDef):
            for base in node.bases:
                if isinstance(base, ast.Attribute) and base.attr == "Operator":
                    yield node.name


def test_operators_live_in_operators_and_drawing_ops():
    assert list(_operator_classes("import bpy\nclass OT(bpy.types.Operator):\n    pass\n")) == ["OT"]
    misplaced = ["%s: %s" % (name, cls) for name, source in _sources()
                 if name not in OPERATOR_MODULES for cls in _operator_classes(source)]
    assert misplaced == []
    found = {name for name, source in _sources() if any(_operator_classes(source))}
    assert found == OPERATOR_MODULES


def _error_reports(source):
    for node in ast.walk(ast.parse(source)):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                and node.func.attr == "report" and node.args and isinstance(node.args[0], ast.Set)
                and any(isinstance(e, ast.Constant) and e.value == 'ERROR' for e in node.args[0].elts)):
            yield node.lineno


def test_errors_are_reported_through_reporting():
    assert list(_error_reports("def f(self):\n    self.report({'ERROR'}, 'x')\n")) == [2]
    bad = ["%s:%d" % (name, line) for name, source in _sources()
           if name != "reporting.py" for line in _error_reports(source)]
    assert bad == []
