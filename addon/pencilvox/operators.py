# SPDX-License-Identifier: GPL-3.0-or-later
"""The operators of the canvas: import a .vdb, reload it, bake the drawing
(modal, Esc cancels), cancel the bake, rebuild the canvas, preview, set up
the render and render.

Where operators live: an operator is a thin bpy.types.Operator that reads
its properties, calls the module holding the work (bake, volumes, preview,
scene_setup, drawing) and reports; those modules define no operator.  The
operators of the canvas (the baked or imported volumes, their preview and
render) are here; those of the Grease Pencil drawing and its .json document
in drawing_ops.py.  addon/tests/test_module_boundaries.py checks that no
other module defines one.  Failures are reported through reporting.py
(``@reports_failure`` and ``with fail_on(...)``).
"""
import json
import threading

import bpy
from bpy_extras.io_utils import ImportHelper

from . import bake, drawing, preview, scene_setup, volumes
from .core.canvas_info import CanvasFileError
from .reporting import OperatorFailure, fail_on, reports_failure


class PENCILVOX_OT_import_vdb(bpy.types.Operator, ImportHelper):
    """Import a Pencilvox canvas (.vdb) as a volume object with its Cycles material"""
    bl_idname = "pencilvox.import_vdb"
    bl_label = "Import Pencilvox Canvas"
    bl_options = {'REGISTER', 'UNDO'}

    filename_ext = ".vdb"
    filter_glob: bpy.props.StringProperty(default="*.vdb", options={'HIDDEN'})
    setup_render: bpy.props.BoolProperty(
        name="Set up render", default=True,
        description="Camera, light and Cycles settings of the scene's Pencilvox preset")

    @reports_failure
    def execute(self, context):
        settings = context.scene.pencilvox
        with fail_on(CanvasFileError, ValueError):
            ob, info = volumes.import_canvas(
                self.filepath, collection=context.collection, paper=settings.paper,
                paper_density=settings.paper_density,
                pigment_strength=settings.pigment_strength)
        for other in context.view_layer.objects:
            other.select_set(False)
        ob.select_set(True)
        context.view_layer.objects.active = ob
        if self.setup_render:
            try:
                _apply(context.scene, ob, settings)
            except (CanvasFileError, ValueError) as exc:
                self.report({'WARNING'}, "Imported, but the render set-up failed: %s" % exc)
        self.report({'INFO'}, "Imported %s: %s" % (ob.name, info.describe()))
        return {'FINISHED'}


def _apply(scene, ob, settings):
    return scene_setup.apply_settings(scene, volumes.canvas_info_of(ob))


class PENCILVOX_OT_reload_vdb(bpy.types.Operator):
    """Reload the active canvas's .vdb from disk (after the solver rewrote it)"""
    bl_idname = "pencilvox.reload_vdb"
    bl_label = "Reload Canvas"
    bl_options = {'REGISTER'}

    @classmethod
    def poll(cls, context):
        return volumes.is_canvas(context.active_object)

    @reports_failure
    def execute(self, context):
        with fail_on(CanvasFileError):
            info = volumes.reload_canvas(context.active_object, context.view_layer)
        self.report({'INFO'}, "Reloaded: " + info.describe())
        return {'FINISHED'}


class PENCILVOX_OT_setup_render(bpy.types.Operator):
    """Set up camera, light and Cycles for the canvas with the chosen preset"""
    bl_idname = "pencilvox.setup_render"
    bl_label = "Set Up Render"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return volumes.find_canvas(context.scene) is not None

    @reports_failure
    def execute(self, context):
        ob = volumes.find_canvas(context.scene)
        with fail_on(CanvasFileError, ValueError):
            _apply(context.scene, ob, context.scene.pencilvox)
        return {'FINISHED'}


# -- the bake --------------------------------------------------------------------

def _redraw(context):
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type in ('VIEW_3D', 'STATUSBAR', 'IMAGE_EDITOR'):
                area.tag_redraw()


# The thread of a preview the panel asked for: no bake may change the canvas
# it reads until it is done.
_PREVIEW = {"thread": None}


def preview_running():
    t = _PREVIEW["thread"]
    return t is not None and t.is_alive()


class PENCILVOX_OT_bake(bpy.types.Operator):
    """Apply the new strokes to the canvas in the background (Esc cancels and keeps the previous result)"""
    bl_idname = "pencilvox.bake"
    bl_label = "Bake"
    bl_options = {'REGISTER'}

    _timer = None

    @classmethod
    def poll(cls, context):
        return bake.running_job() is None and not preview_running() and context.scene is not None

    def _prepare(self, context):
        """The job of the next bake; a BakeError fails the operator, its message
        also in the panel."""
        try:
            self.job, self.ledger = bake.prepare(context)
        except bake.BakeError as exc:
            context.scene.pencilvox.bake.status = str(exc)
            raise OperatorFailure(str(exc)) from exc

    @reports_failure
    def execute(self, context):
        self._prepare(context)
        self.job.run()
        level, msg = bake.finish(context, self.job, self.ledger)
        self.report({level}, msg)
        return {'FINISHED'} if level != 'ERROR' else {'CANCELLED'}

    @reports_failure
    def invoke(self, context, event):
        self._prepare(context)
        if self.job.plan.kind == "none":
            self.job.run()
            level, msg = bake.finish(context, self.job, self.ledger)
            self.report({level}, msg)
            return {'FINISHED'}
        s = context.scene.pencilvox
        s.bake.is_baking = True
        s.bake.progress = 0.0
        s.bake.status = "Baking (%s)" % self.job.plan.reason
        bake.set_running(self.job)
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
        bake.set_running(None)
        if context.workspace is not None:
            context.workspace.status_text_set(None)
        level, msg = bake.finish(context, self.job, self.ledger)
        self.report({level}, msg)
        _redraw(context)
        return {'FINISHED'} if level == 'INFO' else {'CANCELLED'}

    def cancel(self, context):   # Blender closes the window / loads a file
        self.job.cancel()
        self.job.wait()
        if self._timer is not None:
            context.window_manager.event_timer_remove(self._timer)
        bake.set_running(None)
        context.scene.pencilvox.bake.is_baking = False


class PENCILVOX_OT_bake_cancel(bpy.types.Operator):
    """Stop the running bake; the previous result is kept"""
    bl_idname = "pencilvox.bake_cancel"
    bl_label = "Cancel Bake"

    @classmethod
    def poll(cls, context):
        return bake.running_job() is not None

    def execute(self, context):
        bake.running_job().cancel()
        return {'FINISHED'}


class PENCILVOX_OT_restore_canvas(bpy.types.Operator):
    """Rebuild the canvas from the document of the last bake (same voxels) when its cache is missing"""
    bl_idname = "pencilvox.restore_canvas"
    bl_label = "Rebuild Canvas"
    bl_options = {'REGISTER'}

    @classmethod
    def poll(cls, context):
        return bake.running_job() is None and bool(context.scene.pencilvox.bake.baked_document)

    @reports_failure
    def execute(self, context):
        s = context.scene.pencilvox
        with fail_on(bake.BakeError, ValueError):
            job, _ledger = bake.prepare(context, json.loads(s.bake.baked_document))
        if job.plan.kind == "none":    # the canvas is there: just (re)load the volumes
            with fail_on(CanvasFileError, ValueError):
                volumes.update_volumes(context, job.cache_dir, True)
            s.bake.status = "Canvas loaded from %s" % job.cache_dir
            self.report({'INFO'}, s.bake.status)
            return {'FINISHED'}
        job.run()
        level, msg = bake.finish(context, job, None)
        self.report({level}, msg)
        return {'FINISHED'} if level == 'INFO' else {'CANCELLED'}


# -- preview and render ----------------------------------------------------------

class PENCILVOX_OT_preview(bpy.types.Operator):
    """Native top-down preview of the baked canvas, shown in an Image Editor"""
    bl_idname = "pencilvox.preview"
    bl_label = "Preview"

    @classmethod
    def poll(cls, context):
        return bake.running_job() is None and not preview_running()

    _timer = None

    @reports_failure
    def execute(self, context):
        with fail_on(bake.BakeError, ValueError, RuntimeError):
            img = bake.preview_image(context)
        return self._show(context, img)

    def _show(self, context, img):
        preview.show_in_image_editor(context, img)
        self.report({'INFO'}, "Preview %d x %d" % tuple(img.size))
        return {'FINISHED'}

    @reports_failure
    def invoke(self, context, event):
        # From the panel, on a thread: an A4 sheet's preview takes seconds,
        # and the interface keeps drawing meanwhile.
        with fail_on(bake.BakeError, ValueError, RuntimeError):
            make = bake.preview_job(context)
        self._result = {}

        def run():
            try:
                self._result["rgb"] = make()
            except Exception as exc:   # reported on the main thread
                self._result["error"] = exc
        self._thread = threading.Thread(target=run, name="pencilvox-preview", daemon=True)
        _PREVIEW["thread"] = self._thread
        self._thread.start()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        if context.workspace is not None:
            context.workspace.status_text_set("Pencilvox: making the preview...")
        return {'RUNNING_MODAL'}

    @reports_failure
    def modal(self, context, event):
        if event.type != 'TIMER' or self._thread.is_alive():
            return {'PASS_THROUGH'}
        self._stop(context)
        if "error" in self._result:   # raised on the thread: reported as execute() would
            with fail_on(bake.BakeError, ValueError, RuntimeError):
                raise self._result["error"]
        return self._show(context, preview.set_preview_image(self._result["rgb"]))

    def _stop(self, context):
        context.window_manager.event_timer_remove(self._timer)
        self._timer = None
        if context.workspace is not None:
            context.workspace.status_text_set(None)

    def cancel(self, context):   # Blender closes the window / loads a file
        self._thread.join()
        if self._timer is not None:
            self._stop(context)


class PENCILVOX_OT_render(bpy.types.Operator):
    """Set up camera, light and Cycles for the canvas (render preset) and render it"""
    bl_idname = "pencilvox.render"
    bl_label = "Render"

    @classmethod
    def poll(cls, context):
        s = context.scene.pencilvox
        return bake.running_job() is None and s.paper_object is not None

    @reports_failure
    def execute(self, context):
        s = context.scene.pencilvox
        with fail_on(CanvasFileError, ValueError):
            ob = drawing.find_drawing(context.scene)
            if ob is not None:      # a drawing of an older file gets its layout here
                scene_setup.drawing_layout(context.scene, ob, context.view_layer)
            _apply(context.scene, s.paper_object, s)
        if not bpy.app.background:
            bpy.ops.render.render('INVOKE_DEFAULT')
        self.report({'INFO'}, "Rendering %d samples, %s" % (
            context.scene.cycles.samples,
            "denoised (OpenImageDenoise)" if context.scene.cycles.use_denoising else "not denoised"))
        return {'FINISHED'}


CLASSES = [PENCILVOX_OT_import_vdb, PENCILVOX_OT_reload_vdb, PENCILVOX_OT_setup_render,
           PENCILVOX_OT_bake, PENCILVOX_OT_bake_cancel, PENCILVOX_OT_restore_canvas,
           PENCILVOX_OT_preview, PENCILVOX_OT_render]


def menu_func_import(self, context):
    self.layout.operator(PENCILVOX_OT_import_vdb.bl_idname, text="Pencilvox canvas (.vdb)")
