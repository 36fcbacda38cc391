# SPDX-License-Identifier: GPL-3.0-or-later
"""Small helpers shared by the Blender tests."""
import os

import bpy
import numpy as np


def ensure_openvdb():
    """Let ``import pyopenvdb`` work in every Blender the tests run in.

    PyPI's bpy 4.5 / 5.0 ship OpenVDB's module as ``openvdb`` in a folder that
    is not on sys.path; pencilvox.volumes.ensure_openvdb_module adds it and
    registers it as ``pyopenvdb`` (what the add-on and the stand-in import).
    """
    from pencilvox import volumes
    volumes.ensure_openvdb_module()


ensure_openvdb()       # at import: the stand-in canvas fixtures need it before any test runs


def luminance(rgb):
    """Rec. 709 luma of (..., 3) sRGB-encoded values."""
    return rgb[..., 0] * 0.2126 + rgb[..., 1] * 0.7152 + rgb[..., 2] * 0.0722


def load_image_rgb(path):
    """(height, width, 3) float array of an image file, via Blender (row 0 = bottom)."""
    img = bpy.data.images.load(path, check_existing=False)
    try:
        w, h = img.size
        px = np.empty(w * h * 4, np.float32)
        img.pixels.foreach_get(px)
        return px.reshape(h, w, 4)[..., :3].copy()
    finally:
        bpy.data.images.remove(img)


def render_to(path, scene=None):
    scene = scene or bpy.context.scene
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_mode = 'RGB'
    scene.render.use_file_extension = False
    scene.render.filepath = path
    result = bpy.ops.render.render(write_still=True)
    assert "FINISHED" in result and os.path.isfile(path), result
    return path
