# SPDX-License-Identifier: GPL-3.0-or-later
"""A bake as a job a worker thread runs.  No bpy.

The solver calls (draw, continue_drawing, write_vdb, PigmentFileWriter.write)
release the GIL in C++, so Blender's main thread stays free while a job runs;
the modal operator polls ``status()`` on a timer and calls ``cancel()`` on
Esc.  Nothing here touches bpy: the operator reloads the volumes on the main
thread when the job is done.

Files (ARCHITECTURE 7), all in one cache folder and written only when a bake
succeeds (each atomically, by the solver):
* ``canvas.vdb``: the whole canvas (paper and pigment grids, the document in
  its metadata).  The paper volume object shows it.  It is written by full
  bakes and flushed when the .blend is saved (``flush_canvases``), not by
  every incremental bake: the paper grids never change after the paper is
  made, and a big sheet's file takes seconds to write.  A canvas.vdb behind
  the drawing is continued from (its operations are the drawing's first
  ones), so the next bake after a restart still applies only what is new.
* ``pigment.vdb``: the pigment grids only, small, written by every bake: the
  pigment volume object.

A cancelled or failed bake leaves both files as they were and drops the
in-memory canvas it was continuing (continue_drawing works in place), so the
next bake starts again from ``canvas.vdb``: the previous result is kept.
"""
import os
import threading
import time

from . import drawing_doc
from . import viewport

CANVAS_FILE = "canvas.vdb"
PIGMENT_FILE = "pigment.vdb"

# Canvases kept alive between bakes, by canvas path (ARCHITECTURE 7: interactive
# drawing keeps the Canvas in the module).
_CANVASES = {}


def cached_canvas(canvas_path):
    return _CANVASES.get(os.path.abspath(canvas_path))


# Canvases in memory that are ahead of their canvas.vdb.
_DIRTY = set()

# The pigment file writer of each kept canvas, by canvas path: it remakes
# only the tiles a bake changed, so a stroke costs the same on any sheet.
_PIGMENT_WRITERS = {}


def pigment_writer(pv, canvas_path):
    key = os.path.abspath(canvas_path)
    if key not in _PIGMENT_WRITERS:
        _PIGMENT_WRITERS[key] = pv.PigmentFileWriter()
    return _PIGMENT_WRITERS[key]


def forget_canvas(canvas_path=None):
    if canvas_path is None:
        _CANVASES.clear()
        _DIRTY.clear()
        _PIGMENT_WRITERS.clear()
    else:
        _CANVASES.pop(os.path.abspath(canvas_path), None)
        _DIRTY.discard(os.path.abspath(canvas_path))
        _PIGMENT_WRITERS.pop(os.path.abspath(canvas_path), None)


def move_canvas(old_path, new_path):
    """The canvas kept for ``old_path`` is now the one of ``new_path`` (its cache folder moved)."""
    old, new = os.path.abspath(old_path), os.path.abspath(new_path)
    if old in _CANVASES:
        _CANVASES[new] = _CANVASES.pop(old)
    if old in _PIGMENT_WRITERS:
        _PIGMENT_WRITERS[new] = _PIGMENT_WRITERS.pop(old)
    if old in _DIRTY:
        _DIRTY.discard(old)
        _DIRTY.add(new)


def is_dirty(canvas_path):
    return os.path.abspath(canvas_path) in _DIRTY


def flush_canvases(pv):
    """Write every in-memory canvas that is ahead of its canvas.vdb; returns the paths."""
    written = []
    for path in sorted(_DIRTY):
        d = _CANVASES.get(path)
        if d is not None:
            pv.write_vdb(d, path)
            written.append(path)
    _DIRTY.clear()
    return written


def canvas_paths(cache_dir):
    return os.path.join(cache_dir, CANVAS_FILE), os.path.join(cache_dir, PIGMENT_FILE)


def baked_document(pv, cache_dir):
    """The document of the canvas in ``cache_dir`` (memory first, then the file), or None."""
    canvas_path, _ = canvas_paths(cache_dir)
    d = cached_canvas(canvas_path)
    if d is not None:
        return drawing_doc.json.loads(d.document)
    if not os.path.isfile(canvas_path):
        return None
    try:   # the metadata only: the bake reads (or draws again) the voxels on its thread
        return drawing_doc.json.loads(pv.read_vdb_document(canvas_path))
    except Exception:   # unreadable: draw again from scratch
        return None


def sheet_preview(pv, d, paper):
    """The preview the sheet plane shows: the native preview of canvas d in
    this paper look, at a pixel per column up to core/viewport.py's cap."""
    w, h = viewport.preview_size(*d.size[:2])
    return pv.preview(d, w, h, paper=paper)


class BakeJob:
    """Carry out a BakePlan into ``cache_dir``; run() in a worker thread."""

    def __init__(self, pv, plan, cache_dir, max_memory_gib=0.0, preview_paper=None):
        self.pv = pv
        self.plan = plan
        self.cache_dir = cache_dir
        self.canvas_path, self.pigment_path = canvas_paths(cache_dir)
        # 0: no ceiling of the user's; the memory the machine has free always is one.
        self.max_memory_gib = float(max_memory_gib)
        self.progress = pv.Progress()
        self.stage = "waiting"
        self.error = None
        self.cancelled = False
        self.finished = False
        self.paper_rewritten = False
        self.document = None          # the canvas's document after success (JSON text)
        self.preview_paper = preview_paper  # a paper look: also render the native preview
        self.preview = None           # float32 [row, column, 3] when asked for
        self.seconds = 0.0
        self._thread = None
        self._lock = threading.Lock()

    # -- main thread ------------------------------------------------------
    def start(self):
        self._thread = threading.Thread(target=self.run, name="pencilvox-bake", daemon=True)
        self._thread.start()

    def cancel(self):
        self.progress.cancel()

    def is_alive(self):
        return self._thread is not None and self._thread.is_alive()

    def wait(self, timeout=None):
        if self._thread is not None:
            self._thread.join(timeout)
        return not self.is_alive()

    def status(self):
        """(stage, fraction in [0, 1] of the whole job, a line for the status bar)."""
        f = float(self.progress.fraction)
        stage = self.stage
        n = self.plan.new_operations if self.plan else 0
        if stage == "paper":
            return stage, 0.3 * f, "making the paper %d %%" % int(100 * f)
        if stage == "strokes":
            done = min(n, int(round(f * n)))
            base = 0.3 if self.plan.kind == "full" else 0.0
            return stage, base + (0.9 - base) * f, "stroke %d / %d" % (done, n)
        if stage == "writing":
            return stage, 0.95, "writing the canvas"
        if stage == "preview":
            return stage, 0.98, "preview"
        if stage == "reading":
            return stage, 0.0, "reading the saved canvas"
        return stage, 1.0 if self.finished else 0.0, stage

    # -- worker thread ------------------------------------------------------
    def _check_memory(self, document, canvas, export_canvas):
        """Before any work: ValueError, one line, when the bake would add more
        than the Memory limit or than the machine has free."""
        self.stage = "checking"
        self.pv.check_memory(drawing_doc.dumps(document), canvas, self.max_memory_gib, export_canvas=export_canvas,
                             export_pigment=True, preview=bool(self.preview_paper),
                             limit_name=drawing_doc.ADDON_MEMORY_LIMIT_NAME, advice=drawing_doc.ADDON_MEMORY_ADVICE)

    def run(self):
        pv, plan = self.pv, self.plan
        t0 = time.monotonic()
        d = None
        try:
            os.makedirs(self.cache_dir, exist_ok=True)
            canvas_limit = self.max_memory_gib if self.max_memory_gib > 0 else 1e9
            if plan.kind == "full":
                forget_canvas(self.canvas_path)
                self._check_memory(plan.document, None, True)
                self.stage = "paper"
                d = pv.draw(drawing_doc.dumps(drawing_doc.paper_only(plan.document)), self.progress,
                            canvas_limit)
                self.paper_rewritten = True
                ops_doc = dict(plan.document)
                ops_doc.pop("paper", None)   # the canvas has it; continue_drawing checks equality otherwise
                if ops_doc.get("operations"):
                    self.stage = "strokes"
                    pv.continue_drawing(d, drawing_doc.dumps(ops_doc), self.progress)
            elif plan.kind == "continue":
                d = cached_canvas(self.canvas_path)
                _CANVASES.pop(os.path.abspath(self.canvas_path), None)   # modified in place: not valid until done
                if d is None:   # a format 3 file draws its document again: followed, and Esc stops it
                    self.stage = "reading"
                    d = pv.read_vdb(self.canvas_path, canvas_limit, progress=self.progress)
                self._check_memory(plan.document, d, not os.path.isfile(self.canvas_path))
                self.stage = "strokes"
                pv.continue_drawing(d, drawing_doc.dumps(plan.document), self.progress)
            else:
                self.finished = True
                return
            if self.progress.cancelled:
                raise pv.Cancelled("cancelled")
            self.stage = "writing"
            key = os.path.abspath(self.canvas_path)
            if plan.kind == "full" or not os.path.isfile(self.canvas_path):
                pv.write_vdb(d, self.canvas_path)
                _DIRTY.discard(key)
            else:
                _DIRTY.add(key)
            pigment_writer(pv, self.canvas_path).write(d, self.pigment_path)
            self.document = d.document
            _CANVASES[key] = d
            if self.preview_paper:
                self.stage = "preview"
                self.preview = sheet_preview(pv, d, self.preview_paper)
            self.stage = "done"
        except pv.Cancelled:
            self.cancelled = True
            self.stage = "cancelled"
        except Exception as exc:  # reported by the operator on the main thread
            text = drawing_doc.in_panel_words(
                "%s: %s" % (type(exc).__name__, exc) if not isinstance(exc, ValueError) else str(exc))
            if text.startswith("this drawing needs"):   # the memory guard's line, as a sentence
                text = "T" + text[1:]
            self.error = text
            self.stage = "failed"
        finally:
            self.seconds = time.monotonic() - t0
            self.finished = True
