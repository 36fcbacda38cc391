# SPDX-License-Identifier: GPL-3.0-or-later
"""Fixtures of the workflow tests (run through blender_tests/run.py --suite workflow)."""
import glob
import os
import sys

import bpy
import pytest
from mathutils import Matrix, Vector

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
ADDON_PARENT = os.path.join(REPO, "addon")
if ADDON_PARENT not in sys.path:
    sys.path.insert(0, ADDON_PARENT)


def pytest_addoption(parser):
    parser.addoption("--pencilvox-module-dir", default=None)
    parser.addoption("--pencilvox-cli", default=None)


@pytest.fixture(scope="session")
def pv(request):
    """The solver module from --pencilvox-module-dir (required: these tests bake)."""
    d = request.config.getoption("--pencilvox-module-dir")
    if not d or not glob.glob(os.path.join(d, "_pencilvox*.so")):
        pytest.fail("--module-dir must hold the built _pencilvox*.so (got %r)" % (d,))
    sys.path.insert(0, d)
    import _pencilvox
    assert os.path.dirname(_pencilvox.__file__) == os.path.abspath(d)
    return _pencilvox


@pytest.fixture(scope="session")
def cli(request):
    return request.config.getoption("--pencilvox-cli")


@pytest.fixture(autouse=True)
def fresh_blender():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    yield


@pytest.fixture
def addon(pv):
    import pencilvox
    from pencilvox.core import bake_job
    assert pencilvox.__file__.startswith(ADDON_PARENT), pencilvox.__file__
    pencilvox.register()
    pencilvox.set_native(pv)
    try:
        yield pencilvox
    finally:
        pencilvox.set_native(None)
        pencilvox.unregister()
        bake_job.forget_canvas()


@pytest.fixture
def sheet(addon, tmp_path):
    """A small sheet (96 x 64 x 5, 0.02 mm) with the drawing created and a
    cache folder of its own (the add-on preference's fallback: a .blend path)."""
    scene = bpy.context.scene
    s = scene.pencilvox
    s.sheet.preset = "small"
    s.sheet.size_x, s.sheet.size_y, s.sheet.depth = 96, 64, 5
    s.sheet.seed = 11
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "drawing.blend"))
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    return scene


GPV3 = bpy.app.version >= (4, 3, 0)      # Grease Pencil v3 (layers/frames/drawings)


def _world(scene, x, y):
    from pencilvox import drawing
    vs = scene.pencilvox.sheet.voxel_size_mm / 1000.0
    return Matrix(drawing.sheet_matrix(scene)) @ Vector((x * vs, y * vs, 7 * vs))


def add_stroke(scene, tool, points, pressures=None, line_width=6, material=None, radii=None, layer=None):
    """A Grease Pencil stroke on the drawing's tool layer, at sheet voxel
    coordinates, written through this Blender's own Grease Pencil API (not the
    add-on's adapter); ``layer``: another layer's name (created if missing).  ``line_width``: the width in voxels (v2: line width,
    which the drawing's scale makes one voxel per unit; v3: each point's
    radius is half of it, or ``radii`` (voxels) per point); pressure: v2's
    point pressure, v3's point opacity."""
    from pencilvox import drawing
    from pencilvox.core import gp_strokes as gs
    ob = drawing.find_drawing(scene)
    name = layer or gs.LAYER_NAMES[tool]
    layer = ob.data.layers.get(name)
    if layer is None:
        layer = ob.data.layers.new(name)
        if GPV3:
            layer.frames.new(scene.frame_current)
        else:
            layer.frames.new(scene.frame_current)
    pressures = [0.5] * len(points) if pressures is None else pressures
    if material is not None:
        mat_index = [m for m in ob.data.materials].index(material)
    else:
        mat_index = ob.active_material_index if tool == "pencil" else 0
    if GPV3:
        vs = scene.pencilvox.sheet.voxel_size_mm / 1000.0
        m = ob.matrix_world @ layer.matrix_local
        inv, scale = m.inverted(), m.to_scale()[0]
        d = (layer.current_frame() or layer.frames[0]).drawing
        d.add_strokes([len(points)])
        st = d.strokes[len(d.strokes) - 1]
        for i, (x, y) in enumerate(points):
            pt = st.points[i]
            pt.position = inv @ _world(scene, x, y)
            r = radii[i] if radii is not None else line_width / 2.0
            pt.radius = r * vs / scale
            pt.opacity = pressures[i]
        st.material_index = mat_index
    else:
        frame = layer.active_frame or layer.frames[0]
        st = frame.strokes.new()
        st.points.add(len(points))
        inv = (ob.matrix_world @ layer.matrix_layer).inverted()
        for i, (x, y) in enumerate(points):
            st.points[i].co = inv @ _world(scene, x, y)
            st.points[i].pressure = pressures[i]
        st.line_width = line_width
        st.material_index = mat_index
    ob.data.update_tag()
    bpy.context.view_layer.update()
    return st


def layer_names(ob):
    return [(l.name if GPV3 else l.info) for l in ob.data.layers]


def layer_stroke_count(layer):
    if GPV3:
        return sum(len(f.drawing.strokes) for f in layer.frames)
    return sum(len(f.strokes) for f in layer.frames)


def red_material():
    return bpy.data.materials["PV Red"]


def blue_material():
    return bpy.data.materials["PV Blue"]


def small_render(scene, tmp_path):
    """The Render button's set-up, rendered at 96 x 64 and 4 samples with the
    drawing's guides hidden: (64, 96, 4) float pixels, row 0 at the bottom."""
    import numpy as np
    s = scene.pencilvox
    assert bpy.ops.pencilvox.render() == {'FINISHED'}
    s.drawing.hide_render = True
    scene.cycles.samples = 4
    scene.cycles.volume_bounces = 4
    scene.render.resolution_x, scene.render.resolution_y = 96, 64
    scene.render.image_settings.file_format = 'PNG'
    scene.render.filepath = str(tmp_path / "render.png")
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(scene.render.filepath)
    return np.array(img.pixels[:], np.float32).reshape(64, 96, 4)
