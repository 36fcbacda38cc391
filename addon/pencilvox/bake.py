# SPDX-License-Identifier: GPL-3.0-or-later
"""Bake, restore, preview and render: the sidebar's buttons.

A bake runs core/bake_job.BakeJob on a worker thread (the solver releases
the GIL in C++); the modal operator polls it on a 0.1 s timer, shows the
progress in the status bar and the panel, and cancels it on Esc (the
previous result stays: the files are only written when a bake succeeds).
bpy is touched on the main thread only: the volumes are created or
reloaded (TOOLCHAIN: filepath "", update, set back, grids.load) when the
job is done.  In ``blender -b`` modal operators run ``execute()``, which
bakes in the calling thread.
"""
import json
import os
import tempfile

import bpy

from . import drawing, native, volumes
from .core import bake_job, drawing_doc as dd
from .core import canvas_info as ci
from .core import cycles_workaround

PAPER_OBJECT = "Pencilvox Paper"
PIGMENT_OBJECT = "Pencilvox Pigment"
PREVIEW_IMAGE = "Pencilvox Preview"

_RUNNING = {"job": None}   # one bake at a time


def running_job():
    job = _RUNNING["job"]
    return job if job is not None and not job.finished else None


def _prefs(context=None):
    context = context or bpy.context
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon is not None else None


def _safe(name):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name) or "scene"


def default_cache_dir(scene, context=None):
    """<cache folder>/<blend>/<scene>, else beside the .blend: <blend>_pencilvox/<scene>;
    an unsaved file bakes into the temporary folder."""
    prefs = _prefs(context)
    blend = bpy.data.filepath
    stem = os.path.splitext(os.path.basename(blend))[0] if blend else "unsaved-%d" % os.getpid()
    if prefs is not None and prefs.cache_folder:
        root = os.path.join(bpy.path.abspath(prefs.cache_folder), _safe(stem))
    elif blend:
        root = os.path.join(os.path.dirname(blend), _safe(stem) + "_pencilvox")
    else:
        root = os.path.join(tempfile.gettempdir(), "pencilvox-" + _safe(stem))
    return os.path.join(root, _safe(scene.name))


def cache_dir(scene, context=None):
    """The folder of the last bake if its canvas is there, else the default one."""
    stored = scene.pencilvox.bake.cache_dir
    if stored:
        path = bpy.path.abspath(stored)
        if os.path.isfile(os.path.join(path, bake_job.CANVAS_FILE)):
            return os.path.normpath(path)
    return default_cache_dir(scene, context)


def _path_for_blend(path):
    """A //relative path when the .blend is saved (the cache moves with it)."""
    if bpy.data.filepath:
        try:
            return bpy.path.relpath(path)
        except ValueError:   # another drive
            return path
    return path


# -- volumes ---------------------------------------------------------------------

def pigment_material(name, voxel_size_m, strength=1.0):
    """Pigment-only volume material (the paper is its own object)."""
    from . import shading
    from .core import optics
    mat = bpy.data.materials.new(name + " Pencilvox Pigment")
    mat["pencilvox_material"] = 1
    if bpy.app.version < (5, 0, 0):     # always on from 5.0 (use_nodes deprecated)
        mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    out.target = 'CYCLES'
    out.location = (500, 0)
    v_inv = nodes.new("ShaderNodeValue")
    v_inv.name = shading.NODE_PREFIX + "inv_voxel_size"
    v_inv.outputs[0].default_value = optics.per_voxel_to_density(1.0, voxel_size_m)
    v_inv.location = (-400, 200)
    a_k = shading._attribute(nodes, "pigment_k", (-600, 0))
    a_s = shading._attribute(nodes, "pigment_s", (-600, -200))
    g = shading._group_node(nodes, shading.pigment_group(), shading.PIGMENT_NODE, (-100, 0))
    links.new(a_k.outputs["Vector"], g.inputs["K"])
    links.new(a_s.outputs["Vector"], g.inputs["S"])
    g.inputs["Strength"].default_value = float(strength)
    links.new(v_inv.outputs[0], g.inputs["Inverse Voxel Size"])
    links.new(g.outputs["Volume"], out.inputs["Volume"])
    return mat


def _reload(ob, path, view_layer):
    """Show the rewritten ``path`` in ``ob`` (volumes.reload_canvas: in 4.2+
    through a fresh alias, since Blender caches a .vdb by its path)."""
    vol = ob.data
    vol.pop(volumes.SOURCE_KEY, None)
    vol.filepath = _path_for_blend(path)
    volumes.reload_canvas(ob, view_layer)


def _volume_object(scene, name, path, info, material):
    vol = bpy.data.volumes.new(volumes.volume_data_name(name, info))
    vol.filepath = _path_for_blend(path)
    vol.render.precision = 'FULL'
    vol.render.space = 'OBJECT'
    vol.materials.append(material)
    ob = bpy.data.objects.new(name, vol)
    scene.collection.objects.link(ob)
    return ob


def update_volumes(context, cache, paper_rewritten=True):
    """Create or reload the paper and pigment volume objects of the scene."""
    from . import shading
    scene, s = context.scene, context.scene.pencilvox
    canvas_path, pigment_path = bake_job.canvas_paths(cache)
    info = ci.read_canvas_info(canvas_path)
    vs = info.voxel_size_m
    view_layer = context.view_layer
    paper = s.paper_object if s.paper_object is not None and s.paper_object.name in scene.objects else None
    if paper is None:
        mat = shading.build_canvas_material(PAPER_OBJECT, vs, paper=s.paper, paper_density=s.paper_density,
                                            solid_threshold=info.solid_threshold, has_pigment=False)
        paper = _volume_object(scene, PAPER_OBJECT, canvas_path, info, mat)
        paper["pencilvox_canvas"] = True
        s.paper_object = paper
        volumes._load_grids(paper.data, canvas_path)
    elif paper_rewritten or volumes.source_path(paper.data) != os.path.abspath(canvas_path):
        _reload(paper, canvas_path, view_layer)
        for mat in paper.data.materials:
            if mat is not None and mat.node_tree is not None:
                node = mat.node_tree.nodes.get(shading.NODE_PREFIX + "inv_voxel_size")
                if node is not None:
                    node.outputs[0].default_value = 1.0 / vs
    volumes.store_info(paper.data, info)
    pig = s.pigment_object if s.pigment_object is not None and s.pigment_object.name in scene.objects else None
    if pig is None:
        pig = _volume_object(scene, PIGMENT_OBJECT, pigment_path, info,
                             pigment_material(PIGMENT_OBJECT, vs, s.pigment_strength))
        pig["pencilvox_pigment"] = True
        s.pigment_object = pig
        volumes._load_grids(pig.data, pigment_path)
    else:
        _reload(pig, pigment_path, view_layer)
    view_layer.update()
    return paper, pig


# -- bake ----------------------------------------------------------------------------

class BakeError(Exception):
    pass


def _solver():
    pv = native()
    if pv is None:
        raise BakeError("The Pencilvox solver (_pencilvox) is not installed with the add-on: "
                        "install the zip that `ninja addon_zip` builds")
    return pv


def prepare(context, document=None):
    """(job, ledger) for the scene's next bake; ``document``: bake this document instead
    of the scene's (restore)."""
    pv = _solver()
    prefs = _prefs(context)
    pv.set_threads(int(prefs.threads) if prefs is not None else 0)
    scene = context.scene
    ledger = None
    if document is None:
        try:
            document, ledger = drawing.build_document(scene)
        except ValueError as exc:
            raise BakeError(str(exc))
    try:
        pv.validate_document(dd.dumps(document))
    except ValueError as exc:
        raise BakeError("The drawing cannot be baked: %s" % exc)
    cache = cache_dir(scene, context)
    plan = dd.plan_bake(bake_job.baked_document(pv, cache), document)
    max_gib = float(prefs.max_memory_gib) if prefs is not None else 16.0
    return bake_job.BakeJob(pv, plan, cache, max_gib, preview_paper=scene.pencilvox.paper), ledger


def finish(context, job, ledger):
    """Main thread, after the job: volumes, scene state; returns (level, message)."""
    s = context.scene.pencilvox
    s.bake.is_baking = False
    s.bake.progress = 0.0
    if job.error:
        s.bake.status = "Bake failed: " + job.error
        return 'ERROR', job.error
    if job.cancelled:
        s.bake.status = "Bake cancelled: the previous result is kept"
        return 'WARNING', s.bake.status
    if job.plan.kind == "none":
        s.bake.status = "Up to date: %d strokes" % job.plan.total_operations
        if s.paper_object is None and os.path.isfile(job.canvas_path):
            update_volumes(context, job.cache_dir, True)
        return 'INFO', s.bake.status
    try:
        update_volumes(context, job.cache_dir, job.paper_rewritten)
    except (ci.CanvasFileError, ValueError) as exc:
        s.bake.status = "Baked, but Blender could not load the canvas: %s" % exc
        return 'ERROR', s.bake.status
    s.bake.cache_dir = _path_for_blend(job.cache_dir)
    s.bake.baked_document = job.document
    if ledger is not None:
        s.bake.ledger = json.dumps(ledger, separators=(",", ":"))
    s.bake.baked_operations = job.plan.total_operations
    if job.preview is not None:
        update_sheet(context, set_preview_image(job.preview))
    how = "all %d strokes" % job.plan.total_operations if job.plan.kind == "full" \
        else "%d new stroke%s" % (job.plan.new_operations, "" if job.plan.new_operations == 1 else "s")
    s.bake.status = "Baked %s in %.1f s (%s)" % (how, job.seconds, job.plan.reason)
    return 'INFO', s.bake.status


def _redraw(context):
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type in ('VIEW_3D', 'STATUSBAR', 'IMAGE_EDITOR'):
                area.tag_redraw()


class PENCILVOX_OT_bake(bpy.types.Operator):
    """Apply the new strokes to the canvas in the background (Esc cancels and keeps the previous result)"""
    bl_idname = "pencilvox.bake"
    bl_label = "Bake"
    bl_options = {'REGISTER'}

    _timer = None

    @classmethod
    def poll(cls, context):
        return running_job() is None and context.scene is not None

    def _prepare(self, context):
        try:
            self.job, self.ledger = prepare(context)
        except BakeError as exc:
            context.scene.pencilvox.bake.status = str(exc)
            self.report({'ERROR'}, str(exc))
            return False
        return True

    def execute(self, context):
        if not self._prepare(context):
            return {'CANCELLED'}
        self.job.run()
        level, msg = finish(context, self.job, self.ledger)
        self.report({level}, msg)
        return {'FINISHED'} if level != 'ERROR' else {'CANCELLED'}

    def invoke(self, context, event):
        if not self._prepare(context):
            return {'CANCELLED'}
        if self.job.plan.kind == "none":
            self.job.run()
            level, msg = finish(context, self.job, self.ledger)
            self.report({level}, msg)
            return {'FINISHED'}
        s = context.scene.pencilvox
        s.bake.is_baking = True
        s.bake.progress = 0.0
        s.bake.status = "Baking (%s)" % self.job.plan.reason
        _RUNNING["job"] = self.job
        self.job.start()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        self._status(context)
        return {'RUNNING_MODAL'}

    def _status(self, context):
        _stage, fraction, line = self.job.status()
        s = context.scene.pencilvox
        s.bake.progress = 100.0 * fraction
        text = "Pencilvox bake: %s (%d %%)   Esc: cancel" % (line, int(100 * fraction))
        if self.job.progress.cancelled:
            text = "Pencilvox bake: cancelling..."
        s.bake.status = text
        if context.workspace is not None:
            context.workspace.status_text_set(text)
        _redraw(context)

    def modal(self, context, event):
        try:
            if event.type == 'ESC' and event.value == 'PRESS':
                self.job.cancel()
                self._status(context)
                return {'RUNNING_MODAL'}
            if event.type != 'TIMER':
                return {'PASS_THROUGH'}
            if not self.job.finished:
                self._status(context)
                return {'PASS_THROUGH'}
            return self._end(context)
        except Exception as exc:   # never leave a bake running without its operator
            self.job.cancel()
            self.job.error = self.job.error or "%s: %s" % (type(exc).__name__, exc)
            return self._end(context)

    def _end(self, context):
        self.job.wait()
        context.window_manager.event_timer_remove(self._timer)
        self._timer = None
        _RUNNING["job"] = None
        if context.workspace is not None:
            context.workspace.status_text_set(None)
        level, msg = finish(context, self.job, self.ledger)
        self.report({level}, msg)
        _redraw(context)
        return {'FINISHED'} if level == 'INFO' else {'CANCELLED'}

    def cancel(self, context):   # Blender closes the window / loads a file
        self.job.cancel()
        self.job.wait()
        if self._timer is not None:
            context.window_manager.event_timer_remove(self._timer)
        _RUNNING["job"] = None
        context.scene.pencilvox.bake.is_baking = False


class PENCILVOX_OT_bake_cancel(bpy.types.Operator):
    """Stop the running bake; the previous result is kept"""
    bl_idname = "pencilvox.bake_cancel"
    bl_label = "Cancel Bake"

    @classmethod
    def poll(cls, context):
        return running_job() is not None

    def execute(self, context):
        running_job().cancel()
        return {'FINISHED'}


class PENCILVOX_OT_restore_canvas(bpy.types.Operator):
    """Rebuild the canvas from the document of the last bake (same voxels) when its cache is missing"""
    bl_idname = "pencilvox.restore_canvas"
    bl_label = "Rebuild Canvas"
    bl_options = {'REGISTER'}

    @classmethod
    def poll(cls, context):
        return running_job() is None and bool(context.scene.pencilvox.bake.baked_document)

    def execute(self, context):
        s = context.scene.pencilvox
        try:
            job, _ledger = prepare(context, json.loads(s.bake.baked_document))
        except (BakeError, ValueError) as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        if job.plan.kind == "none":    # the canvas is there: just (re)load the volumes
            try:
                update_volumes(context, job.cache_dir, True)
            except (ci.CanvasFileError, ValueError) as exc:
                self.report({'ERROR'}, str(exc))
                return {'CANCELLED'}
            s.bake.status = "Canvas loaded from %s" % job.cache_dir
            self.report({'INFO'}, s.bake.status)
            return {'FINISHED'}
        job.run()
        level, msg = finish(context, job, None)
        self.report({level}, msg)
        return {'FINISHED'} if level == 'INFO' else {'CANCELLED'}


def canvas_missing(scene):
    s = scene.pencilvox
    if not s.bake.baked_document:
        return False
    return not os.path.isfile(os.path.join(cache_dir(scene), bake_job.CANVAS_FILE))


# -- preview and render ------------------------------------------------------------

def preview_image(context):
    pv = _solver()
    scene = context.scene
    canvas_path, _ = bake_job.canvas_paths(cache_dir(scene, context))
    d = bake_job.cached_canvas(canvas_path)
    if d is None:
        if not os.path.isfile(canvas_path):
            raise BakeError("Nothing baked yet: press Bake first")
        d = pv.read_vdb(canvas_path)
    return set_preview_image(pv.preview(d, paper=scene.pencilvox.paper))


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


SHEET_OBJECT = "Pencilvox Sheet"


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
    if ob.name not in scene.collection.objects:
        scene.collection.objects.link(ob)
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


class PENCILVOX_OT_preview(bpy.types.Operator):
    """Native top-down preview of the baked canvas (instant), shown in an Image Editor"""
    bl_idname = "pencilvox.preview"
    bl_label = "Preview"

    @classmethod
    def poll(cls, context):
        return running_job() is None

    def execute(self, context):
        try:
            img = preview_image(context)
        except (BakeError, ValueError, RuntimeError) as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        show_in_image_editor(context, img)
        self.report({'INFO'}, "Preview %d x %d" % tuple(img.size))
        return {'FINISHED'}


class PENCILVOX_OT_render(bpy.types.Operator):
    """Set up camera, light and Cycles for the canvas (render preset) and render it"""
    bl_idname = "pencilvox.render"
    bl_label = "Render"

    @classmethod
    def poll(cls, context):
        s = context.scene.pencilvox
        return running_job() is None and s.paper_object is not None

    def execute(self, context):
        from .operators import _apply
        s = context.scene.pencilvox
        try:
            _apply(context.scene, s.paper_object, s)
        except (ci.CanvasFileError, ValueError) as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        if not bpy.app.background:
            bpy.ops.render.render('INVOKE_DEFAULT')
        self.report({'INFO'}, "Rendering %d samples, %s" % (
            context.scene.cycles.samples,
            "denoised (OpenImageDenoise)" if context.scene.cycles.use_denoising else "not denoised"))
        return {'FINISHED'}


CLASSES = [PENCILVOX_OT_bake, PENCILVOX_OT_bake_cancel, PENCILVOX_OT_restore_canvas,
           PENCILVOX_OT_preview, PENCILVOX_OT_render]


def cancel_running():
    job = running_job()
    if job is not None:
        job.cancel()
        job.wait(30)
    _RUNNING["job"] = None
