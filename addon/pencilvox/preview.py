# SPDX-License-Identifier: GPL-3.0-or-later
"""The native top-down preview in Blender: the float image "Pencilvox
Preview", the sheet plane textured with it in the 3D view, and showing it in
an Image Editor.  The bake (bake.finish) and the Preview button
(bake.preview_image) make the preview arrays."""
import bpy

from . import volumes

PREVIEW_IMAGE = "Pencilvox Preview"
SHEET_OBJECT = "Pencilvox Sheet"


def set_preview_image(rgb):
    """The float image "Pencilvox Preview" from a preview array (row 0 = far edge)."""
    h, w, _ = rgb.shape
    import numpy as np
    rgba = np.ones((h, w, 4), np.float32)
    rgba[..., :3] = rgb[::-1]        # Blender's row 0 is the bottom; the preview's is the far edge
    img = bpy.data.images.get(PREVIEW_IMAGE)
    if img is not None and (tuple(img.size) != (w, h) or not img.is_float):
        bpy.data.images.remove(img)
        img = None
    if img is None:
        img = bpy.data.images.new(PREVIEW_IMAGE, w, h, alpha=False, float_buffer=True)
    img.pixels.foreach_set(rgba.ravel())
    img.update()
    return img


def pack_preview_image():
    """Pack "Pencilvox Preview" into the .blend (save_pre), so that a reopened
    file shows the baked sheet at once: a generated image is saved without its
    pixels.  Packed as a float OpenEXR; repacked when a bake changed it."""
    img = bpy.data.images.get(PREVIEW_IMAGE)
    if img is None or not img.has_data:
        return None
    if img.packed_file is None or img.is_dirty:
        img.pack()
    return img


def update_sheet(context, img):
    """A plane on the sheet textured with the preview: what the bake made, in
    the 3D view (Solid, Texture color) right under the strokes.  Hidden from
    renders: Cycles renders the volumes."""
    scene = context.scene
    s = scene.pencilvox
    info = volumes.canvas_info_of(s.paper_object) if s.paper_object is not None else None
    if info is None:
        return None
    w, h, vs = info.size_x * info.voxel_size_m, info.size_y * info.voxel_size_m, info.voxel_size_m
    ob = bpy.data.objects.get(SHEET_OBJECT)
    if ob is None or ob.type != 'MESH':
        me = bpy.data.meshes.new(SHEET_OBJECT)
        ob = bpy.data.objects.new(SHEET_OBJECT, me)
        ob["pencilvox_sheet"] = True
        ob.hide_render = True
        ob.hide_select = True
    from . import scene_setup
    scene_setup.link_to_scene(scene, ob)     # the drawing's collection
    me = ob.data
    z = (info.paper_depth or 0) * vs
    verts = [(0, 0, z), (w, 0, z), (w, h, z), (0, h, z)]
    if len(me.vertices) != 4 or tuple(me.vertices[2].co) != tuple(verts[2]):
        me.clear_geometry()
        me.from_pydata(verts, [], [(0, 1, 2, 3)])
        uv = me.uv_layers.new(name="UVMap")
        for loop, co in zip(uv.data, ((0, 0), (1, 0), (1, 1), (0, 1))):
            loop.uv = co
        me.update()
    mat = bpy.data.materials.get(SHEET_OBJECT)
    if mat is None:
        mat = bpy.data.materials.new(SHEET_OBJECT)
        if bpy.app.version < (5, 0, 0):     # always on from 5.0 (use_nodes deprecated)
            mat.use_nodes = True
        nodes = mat.node_tree.nodes
        tex = nodes.new("ShaderNodeTexImage")
        tex.name = "pv_preview"
        tex.interpolation = 'Closest'
        bsdf = nodes.get("Principled BSDF")
        if bsdf is not None:
            mat.node_tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
        nodes.active = tex
    mat.node_tree.nodes["pv_preview"].image = img
    if not me.materials:
        me.materials.append(mat)
    ob.matrix_world = s.paper_object.matrix_world
    return ob


def show_in_image_editor(context, img):
    """Show ``img`` in an Image Editor of the window: an existing one, else the
    3D view is split and its right part becomes one."""
    screen = context.window.screen if context.window else None
    if screen is None:
        return None
    for area in screen.areas:
        if area.type == 'IMAGE_EDITOR':
            area.spaces.active.image = img
            area.tag_redraw()
            return area
    view = max((a for a in screen.areas if a.type == 'VIEW_3D'), key=lambda a: a.width, default=None)
    if view is None:
        return None
    before = set(screen.areas)
    region = next(r for r in view.regions if r.type == 'WINDOW')
    with context.temp_override(area=view, region=region):
        bpy.ops.screen.area_split(direction='VERTICAL', factor=0.6)
    new = [a for a in screen.areas if a not in before]
    area = new[0] if new else None
    if area is None:
        return None
    area.type = 'IMAGE_EDITOR'
    area.spaces.active.image = img
    area.tag_redraw()
    return area
