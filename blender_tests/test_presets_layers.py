# SPDX-License-Identifier: GPL-3.0-or-later
"""The "desk" preset, relighting the raking preset, and the compositing layers
(scene_setup.setup_desk_camera / setup_layers, batch_render --layers)."""
import os
import subprocess

import bpy
import numpy as np
import pytest

from conftest import ADDON_PARENT, python_in_blender_command
from helpers import load_image_rgb, luminance, render_to

SCRIPT = os.path.join(ADDON_PARENT, "pencilvox", "batch_render.py")


def _import(path, **kw):
    from pencilvox import volumes
    return volumes.import_canvas(path, **kw)


def test_desk_preset_builds_a_small_scene(standin, tmp_path):
    from pencilvox import scene_setup
    from pencilvox.core import framing
    ob, info = _import(standin.path)
    scene = bpy.context.scene
    scene_setup.apply_preset(scene, ob, preset="desk", samples=2, resolution=(64, 48),
                             volume_bounces=4)
    cam = scene.camera
    assert cam.data.type == 'PERSP' and cam.data.lens == pytest.approx(framing.DESK_LENS_MM)
    desk = bpy.data.objects[scene_setup.DESK_NAME]
    assert desk.location.z < 0 and desk.scale.x > info.sheet_size_m[0]
    assert scene["pencilvox_preset"] == "desk"
    # The camera looks at the sheet: the centre of the image is paper (bright,
    # grey), the bottom corners the darker, brown desk.  Measured (stand-in,
    # 2 samples): centre 0.69, corners 0.56 luminance.
    rgb = load_image_rgb(render_to(str(tmp_path / "desk.png")))
    lum = luminance(rgb)
    centre = lum[20:28, 26:38].mean()
    corners = np.concatenate([rgb[:4, :6].reshape(-1, 3), rgb[:4, -6:].reshape(-1, 3)])
    corner = luminance(corners).mean()
    print("desk: centre %.3f, corners %.3f, corner rgb %s" % (centre, corner, corners.mean(axis=0)))
    assert centre > corner + 0.08
    r, g, b = corners.mean(axis=0)
    assert r > g > b                                # wood


def test_raking_relights_with_the_sun_parameters(standin):
    from pencilvox import scene_setup
    ob, _ = _import(standin.path)
    scene = bpy.context.scene
    scene_setup.apply_preset(scene, ob, preset="raking", samples=1, sun_elevation_deg=7,
                             sun_azimuth_deg=30)
    sun = bpy.data.objects[scene_setup.SUN_NAME]
    assert sun["pencilvox_sun_elevation"] == pytest.approx(7)
    assert sun["pencilvox_sun_azimuth"] == pytest.approx(30)
    assert tuple(sun.rotation_euler)[1:] == pytest.approx((np.radians(83), np.radians(30)))


def test_layers_split_paper_and_pigment(standin):
    from pencilvox import scene_setup, shading
    ob, _ = _import(standin.path, paper="brown")
    scene = bpy.context.scene
    scene_setup.apply_preset(scene, ob, preset="desk", samples=1)
    layers = scene_setup.setup_layers(scene, ob)
    assert set(layers) == {"Scene", "Paper", "Pigment"}
    assert scene.render.film_transparent
    pig = next(o for o in bpy.data.objects if o.get("pencilvox_pigment_layer"))
    assert pig.data == ob.data                      # one Volume: the grids load once
    groups = lambda o: {n.node_tree.name for n in o.material_slots[0].material.node_tree.nodes
                        if n.bl_idname == "ShaderNodeGroup"}
    paper_mat = ob.material_slots[0].material
    out = next(n for n in paper_mat.node_tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert out.inputs["Volume"].links[0].from_node.name == shading.PAPER_NODE
    pig_mat = pig.material_slots[0].material
    out = next(n for n in pig_mat.node_tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert out.inputs["Volume"].links[0].from_node.name == shading.PIGMENT_NODE
    assert "Pencilvox Paper" in groups(ob) and "Pencilvox Pigment" in groups(pig)
    # The layers keep the canvas's look.
    assert shading.paper_color(paper_mat) == pytest.approx((0.45, 0.30, 0.17))
    for name, vl in layers.items():
        assert vl.cycles.use_pass_volume_direct and vl.cycles.use_pass_volume_indirect
        state = {lc.collection.name: (lc.exclude, lc.holdout)
                 for lc in vl.layer_collection.children}
        if name == "Paper":
            assert state["Pencilvox Paper"] == (False, False) and state["Pencilvox Pigment"][0]
        if name == "Pigment":
            assert state["Pencilvox Pigment"] == (False, False) and state["Pencilvox Paper"][0]
        if name == "Scene":
            assert state["Pencilvox Scene"] == (False, False)
            assert state["Pencilvox Paper"][0] and state["Pencilvox Pigment"][0]
    assert bpy.data.objects[scene_setup.DESK_NAME].users_collection[0].name == "Pencilvox Scene"


def test_batch_layers_write_a_multilayer_exr(blender_binary, standin, tmp_path):
    out = str(tmp_path / "layers.exr")
    p = subprocess.run([*python_in_blender_command(), SCRIPT, "--",
                        "--vdb", standin.path, "-o", out, "--samples", "1", "--resolution", "48",
                        "--preset", "desk", "--layers", "--volume-bounces", "2"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "layers Scene/Paper/Pigment" in p.stdout
    head = open(out, "rb").read(1 << 16)
    # 5.0 names the passes' channels by their full names (measured).
    vdir, vind = (b"Volume Direct", b"Volume Indirect") if bpy.app.version >= (5, 0, 0) \
        else (b"VolumeDir", b"VolumeInd")
    for channel in (b"Paper.Combined.R", b"Pigment.Combined.A", b"Scene.Combined.G",
                    b"Paper." + vdir + b".R", b"Pigment." + vind + b".B", b"Composite.Combined.R"):
        assert channel in head, channel


def test_composite_is_pigment_over_paper_over_scene(standin, tmp_path):
    """The compositor's tree in this Blender's API (5.0: a node group, no Composite node),
    rendered: Pigment over Paper over Scene looks like the scene rendered whole."""
    from pencilvox import scene_setup
    ob, _ = _import(standin.path)
    scene = bpy.context.scene
    scene_setup.apply_preset(scene, ob, preset="desk", samples=4, resolution=(48, 36),
                             volume_bounces=2, denoise=False)
    whole = luminance(load_image_rgb(render_to(str(tmp_path / "whole.png"))))
    scene_setup.setup_layers(scene, ob)
    nt = scene_setup.setup_composite(scene)
    if bpy.app.version >= (5, 0, 0):
        assert scene.compositing_node_group == nt and nt.bl_idname == "CompositorNodeTree"
        final = next(n for n in nt.nodes if n.bl_idname == "NodeGroupOutput").inputs["Image"]
    else:
        assert scene.use_nodes and scene.node_tree == nt
        final = next(n for n in nt.nodes if n.bl_idname == "CompositorNodeComposite").inputs["Image"]
    layers = sorted(n.layer for n in nt.nodes if n.bl_idname == "CompositorNodeRLayers")
    assert layers == ["Paper", "Pigment", "Scene"]
    last = final.links[0].from_node
    assert last.bl_idname == "CompositorNodeAlphaOver"
    fg = [l.from_node for s in last.inputs for l in s.links if l.from_node.bl_idname ==
          "CompositorNodeRLayers"]
    assert [n.layer for n in fg] == ["Pigment"]
    comp = luminance(load_image_rgb(render_to(str(tmp_path / "comp.png"))))
    blocks = lambda a: a.reshape(6, 6, 8, 6).mean(axis=(1, 3)).ravel()   # 8 x 6 blocks of 6 x 6 px
    corr = float(np.corrcoef(blocks(whole), blocks(comp))[0, 1])
    print("composite: mean %.3f vs whole %.3f, block correlation %.3f"
          % (comp.mean(), whole.mean(), corr))
    assert abs(comp.mean() - whole.mean()) < 0.08 and corr > 0.8, (comp.mean(), whole.mean(), corr)
