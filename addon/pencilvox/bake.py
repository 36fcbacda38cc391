# SPDX-License-Identifier: GPL-3.0-or-later
"""The bake: a scene's drawing applied to its canvas by the solver.

``prepare`` makes a core/bake_job.BakeJob for the scene's next bake (the
cache folder, the plan: nothing, the new strokes or all of them); the job
runs on a worker thread (the solver releases the GIL in C++) or in the
calling one; ``finish`` then, on the main thread, loads the result into the
scene (volumes.update_volumes: the volumes are created or reloaded,
TOOLCHAIN: filepath "", update, set back, grids.load) and says how it went.
A cancelled or failed bake keeps the previous result: the files are only
written when a bake succeeds.  One bake runs at a time (``running_job``).
The operators that start, cancel and restore bakes are in operators.py.
"""
import json
import os
import tempfile

import bpy

from . import drawing, native, preview, volumes
from .core import bake_job, drawing_doc as dd
from .core import gp_strokes as gs
from .core import canvas_info as ci

_RUNNING = {"job": None}   # one bake at a time


def running_job():
    job = _RUNNING["job"]
    return job if job is not None and not job.finished else None


def set_running(job):
    """The bake running in the background (the modal Bake operator's), or None."""
    _RUNNING["job"] = job


def cancel_running():
    job = running_job()
    if job is not None:
        job.cancel()
        job.wait(30)
    _RUNNING["job"] = None


def _prefs(context=None):
    context = context or bpy.context
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon is not None else None


def _safe(name):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name) or "scene"


def default_cache_dir(scene, context=None, blend=None):
    """<cache folder>/<blend>/<scene>, else beside the .blend: <blend>_pencilvox/<scene>;
    an unsaved file bakes into the temporary folder.  ``blend``: for this .blend
    path instead of the open one ("": as if unsaved)."""
    prefs = _prefs(context)
    blend = bpy.data.filepath if blend is None else blend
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


def adopt_unsaved_caches(blend, context=None):
    """At the first save of the .blend ``blend``: each scene's cache that is still
    in the temporary folder (baked while the file was unsaved) moves to the
    scene's cache folder for ``blend`` (beside it: <blend>_pencilvox/<scene>),
    and the paths to it (the scene's cache_dir, the paper and pigment volumes)
    follow it.  Returns [(old, new)].  Call it after flushing the canvases."""
    import shutil
    moved = []
    for scene in bpy.data.scenes:
        s = getattr(scene, "pencilvox", None)
        if s is None or not s.bake.cache_dir:
            continue
        old = os.path.normpath(bpy.path.abspath(s.bake.cache_dir))
        if old != os.path.normpath(default_cache_dir(scene, context, blend="")) or not os.path.isdir(old):
            continue
        new = os.path.normpath(default_cache_dir(scene, context, blend=blend))
        if os.path.normpath(old) == new:
            continue
        if os.path.isdir(new):       # a cache of the file this save overwrites
            shutil.rmtree(new)
        os.makedirs(os.path.dirname(new), exist_ok=True)
        shutil.move(old, new)
        try:   # the unsaved file's folder (pencilvox-unsaved-<pid>), once its last scene moved out
            os.rmdir(os.path.dirname(old))
        except OSError:
            pass
        bake_job.move_canvas(bake_job.canvas_paths(old)[0], bake_job.canvas_paths(new)[0])
        s.bake.cache_dir = volumes.relative_to(new, blend)
        view_layer = scene.view_layers[0] if scene.view_layers else None
        for ob, name in ((s.paper_object, bake_job.CANVAS_FILE), (s.pigment_object, bake_job.PIGMENT_FILE)):
            if ob is None or ob.type != 'VOLUME':
                continue
            target = os.path.join(new, name)
            if os.path.isfile(target):
                volumes.reload_canvas(ob, view_layer, filepath=target)
                volumes.make_source_relative(ob.data, blend)
        moved.append((old, new))
    return moved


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
    max_gib = float(prefs.max_memory_gib) if prefs is not None else 0.0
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
            volumes.update_volumes(context, job.cache_dir, True)
        return 'INFO', s.bake.status
    try:
        volumes.update_volumes(context, job.cache_dir, job.paper_rewritten)
    except (ci.CanvasFileError, ValueError) as exc:
        s.bake.status = "Baked, but Blender could not load the canvas: %s" % exc
        return 'ERROR', s.bake.status
    s.bake.cache_dir = volumes.path_for_blend(job.cache_dir)
    s.bake.baked_document = job.document
    if ledger is not None:
        s.bake.ledger = json.dumps(ledger, separators=(",", ":"))
    s.bake.baked_operations = job.plan.total_operations
    s.bake.baked_strokes = gs.ledger_stroke_count(json.loads(s.bake.ledger)) if s.bake.ledger else 0
    if job.preview is not None:
        preview.update_sheet(context, preview.set_preview_image(job.preview))
    # Strokes as the panel counts them; operations too where hatched fills
    # make them differ.
    ops = "" if s.bake.baked_strokes == job.plan.total_operations else " (%d operations)" % job.plan.total_operations
    how = "all %d strokes%s" % (s.bake.baked_strokes, ops) if job.plan.kind == "full" \
        else "%d new stroke%s" % (job.plan.new_operations, "" if job.plan.new_operations == 1 else "s")
    s.bake.status = "Baked %s in %.1f s (%s)" % (how, job.seconds, job.plan.reason)
    return 'INFO', s.bake.status


def canvas_missing(scene):
    s = scene.pencilvox
    if not s.bake.baked_document:
        return False
    return not os.path.isfile(os.path.join(cache_dir(scene), bake_job.CANVAS_FILE))


def preview_job(context):
    """A function that makes the preview array of the scene's baked canvas
    without bpy (so it may run on a thread: the module releases the GIL in
    its long calls); BakeError now if nothing was baked."""
    pv = _solver()
    scene = context.scene
    canvas_path, _ = bake_job.canvas_paths(cache_dir(scene, context))
    cached = bake_job.cached_canvas(canvas_path)
    if cached is None and not os.path.isfile(canvas_path):
        raise BakeError("Nothing baked yet: press Bake first")
    paper = scene.pencilvox.paper

    def make():
        return bake_job.sheet_preview(pv, cached if cached is not None else pv.read_vdb(canvas_path, exact=False),
                                       paper)
    return make


def preview_image(context):
    """The preview of the scene's baked canvas as the image "Pencilvox Preview"."""
    return preview.set_preview_image(preview_job(context)())
