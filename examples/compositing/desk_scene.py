# SPDX-License-Identifier: GPL-3.0-or-later
"""The pumpkin sheet on a desk beside a 3D pencil, rendered in compositing layers.

    blender -b --factory-startup --python examples/compositing/desk_scene.py -- \\
        pumpkin.vdb OUT_DIR [--samples 8] [--resolution 800x500]

Writes OUT_DIR/desk_layers.exr (multilayer EXR: view layers Scene, Paper and
Pigment, each with Combined and the volume direct / indirect passes; film
transparent) and OUT_DIR/desk_composite.png (the compositor's Pigment over
Paper over Scene).  The scene is the add-on's "desk" preset
(scene_setup.apply_preset) plus a colored pencil lying beside the sheet.
"""
import argparse
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "addon"))

import bmesh  # noqa: E402
import bpy  # noqa: E402

from pencilvox import scene_setup, volumes  # noqa: E402
from pencilvox.core import framing  # noqa: E402


def material(name, rgb, roughness=0.45):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    return mat


def add_pencil(scene, x, y, length, radius):
    """A hexagonal colored pencil lying on the desk along +y: body, wood cone, lead tip."""
    parts = [  # (name, radius1, radius2, depth, offset along the axis, color)
        ("Pencil body", radius, radius, length * 0.8, 0.4 * length, (0.80, 0.22, 0.03)),
        ("Pencil wood", radius, radius * 0.3, length * 0.15, 0.875 * length, (0.76, 0.56, 0.34)),
        ("Pencil lead", radius * 0.3, 0.0, length * 0.05, 0.975 * length, (0.60, 0.06, 0.02)),
    ]
    obs = []
    for name, r1, r2, depth, offset, rgb in parts:
        mesh = bpy.data.meshes.new(name)
        bm = bmesh.new()
        bmesh.ops.create_cone(bm, cap_ends=True, cap_tris=False, segments=6,
                              radius1=r1, radius2=r2, depth=depth)
        bm.to_mesh(mesh)
        bm.free()
        mesh.materials.append(material(name, rgb, 0.35 if name == "Pencil body" else 0.7))
        ob = bpy.data.objects.new(name, mesh)
        # The cone's axis is z: lay it along +y, resting on the desk.
        ob.rotation_euler = (-math.pi / 2, 0.0, 0.0)
        ob.location = (x, y + offset - length / 2, radius * math.cos(math.pi / 6))
        scene.collection.objects.link(ob)
        obs.append(ob)
    return obs


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser()
    ap.add_argument("vdb")
    ap.add_argument("out_dir")
    ap.add_argument("--samples", type=int, default=framing.DEFAULT_SAMPLES)
    ap.add_argument("--resolution", default="800x500")
    a = ap.parse_args(argv)
    w, h = framing.parse_resolution(a.resolution)
    t0 = time.time()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    ob, info = volumes.import_canvas(os.path.abspath(a.vdb), collection=scene.collection)
    sheet_w, sheet_h = info.sheet_size_m
    scene_setup.apply_preset(scene, ob, preset="desk", samples=a.samples,
                             resolution=(w, h or int(w * 0.625)), step_rate=2.0)
    add_pencil(scene, x=sheet_w + 0.006, y=sheet_h * 0.45, length=0.06, radius=0.0035)
    scene_setup.setup_layers(scene, ob)
    scene_setup.setup_composite(scene)
    os.makedirs(a.out_dir, exist_ok=True)
    r = scene.render
    r.use_file_extension = False
    r.use_compositing = True
    r.image_settings.file_format = "OPEN_EXR_MULTILAYER"
    r.image_settings.color_depth = "16"
    r.filepath = os.path.join(os.path.abspath(a.out_dir), "desk_layers.exr")
    t1 = time.time()
    bpy.ops.render.render(write_still=True)
    print("desk_scene: rendered in %.1f s (total %.1f s)" % (time.time() - t1, time.time() - t0))
    # The composite, as an sRGB PNG.
    result = bpy.data.images["Render Result"]
    r.image_settings.file_format = "PNG"
    r.image_settings.color_mode = "RGBA"
    r.image_settings.color_depth = "8"
    png = os.path.join(os.path.abspath(a.out_dir), "desk_composite.png")
    result.save_render(png, scene=scene)
    print("desk_scene: wrote %s and %s" % (r.filepath, png))


main()
