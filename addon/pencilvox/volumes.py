# SPDX-License-Identifier: GPL-3.0-or-later
"""Pencilvox .vdb files as Blender volume objects: an imported canvas
(``import_canvas``), the bake's paper and pigment objects (``update_volumes``)
and their reload after the solver rewrote a file (``reload_canvas``).

The grids' transform is already in metres (voxel_size_mm / 1000), so the object
keeps location 0 and scale 1 and the sheet has its real size.  The canvas
facts (size in voxels, voxel size) are kept as ID properties ``pencilvox_*`` on
the Volume datablock: grids are sparse, so their bounds do not tell the size.
"""
import itertools
import os
import sys

import bpy

from .core import bake_job
from .core import canvas_info as ci
from .core import cycles_workaround, viewport
from .core.canvas_info import CanvasFileError

PROP_KEYS = ("size_x", "size_y", "size_z", "voxel_size_mm")
PAPER_OBJECT = "Pencilvox Paper"         # the bake's objects (update_volumes)
PIGMENT_OBJECT = "Pencilvox Pigment"


class VolumeLoadError(CanvasFileError):
    """Blender could not load the grids of a .vdb (message from grids.error_message)."""


def bundled_site_packages():
    """The site-packages of the Python that ships with this Blender (where
    Blender 4+ keeps its ``openvdb`` and ``OpenImageIO`` modules), or None."""
    site = os.path.join(bpy.utils.system_resource('PYTHON'), "lib",
                        "python%d.%d" % sys.version_info[:2], "site-packages")
    return site if os.path.isdir(site) else None


def _import_bundled(name):
    """``import name``, from Blender's own site-packages when not on sys.path; None if absent."""
    import importlib
    try:
        return importlib.import_module(name)
    except ImportError:
        site = bundled_site_packages()
        if site is None:
            return None
        if site not in sys.path:
            sys.path.append(site)
        try:
            return importlib.import_module(name)
        except ImportError:
            return None


def ensure_openvdb_module():
    """Make OpenVDB's Python module importable as ``pyopenvdb`` (core/canvas_info.py).

    Debian's Blender 3.4 sees Debian's ``pyopenvdb``.  Blender 4+ ships the
    module as ``openvdb`` in its own Python's site-packages; PyPI's bpy module
    (4.5, 5.0) has that folder too but not on sys.path, so it is added here.
    """
    try:
        import pyopenvdb  # noqa: F401
        return
    except ImportError:
        pass
    openvdb = _import_bundled("openvdb")
    if openvdb is not None:         # else canvas_info reports the missing module
        sys.modules.setdefault("pyopenvdb", openvdb)


def ensure_oiio_module():
    """Make ``import OpenImageIO`` work (core/print_tiles.py reads and writes
    EXR with it): Debian's python3-openimageio in 3.4, the copy in Blender's
    own site-packages in 4.5 and 5.0.  Raises RuntimeError if there is none."""
    if _import_bundled("OpenImageIO") is None:
        raise RuntimeError("this Blender %s has no OpenImageIO Python module (Debian: apt-get install "
                           "python3-openimageio)" % bpy.app.version_string)


def _load_grids(vol, filepath):
    if vol.grids.load():
        return
    # A failed load leaves its message on the datablock for good (3.4, 4.5):
    # once the file is there, setting filepath again (even "" and back) or
    # unload() reloads the grids, but error_message stays "... not found" and
    # load() keeps returning False.  The Properties editor's volume Data tab
    # calls load() on every redraw, so a look at it while the cache was
    # missing made Rebuild Canvas fail although it had written the file.
    # Loaded grids from a file that exists are a success.
    if vol.grids.is_loaded and len(vol.grids) and os.path.isfile(filepath):
        return
    msg = vol.grids.error_message or "unknown error"
    raise VolumeLoadError("Blender could not load the grids of %s: %s" % (filepath, msg))


def store_info(vol, info):
    vol["pencilvox_size_x"] = int(info.size_x)
    vol["pencilvox_size_y"] = int(info.size_y)
    vol["pencilvox_size_z"] = int(info.size_z)
    vol["pencilvox_voxel_size_mm"] = float(info.voxel_size_mm)
    if info.paper_depth is not None:
        vol["pencilvox_paper_depth"] = int(info.paper_depth)
    if info.solid_threshold is not None:
        vol["pencilvox_solid_threshold"] = float(info.solid_threshold)
    if info.format:
        vol["pencilvox_format"] = info.format


def is_canvas(ob):
    return (ob is not None and ob.type == 'VOLUME'
            and all(("pencilvox_" + k) in ob.data for k in PROP_KEYS))


def canvas_info_of(ob):
    """CanvasInfo of a canvas object (from its ID properties, no file access)."""
    if not is_canvas(ob):
        raise CanvasFileError("%s is not a Pencilvox canvas" % (ob.name if ob else "nothing"))
    vol = ob.data
    return ci.CanvasInfo(
        path=bpy.path.abspath(vol.filepath),
        size_x=int(vol["pencilvox_size_x"]), size_y=int(vol["pencilvox_size_y"]),
        size_z=int(vol["pencilvox_size_z"]),
        voxel_size_mm=float(vol["pencilvox_voxel_size_mm"]),
        paper_depth=vol.get("pencilvox_paper_depth"),
        solid_threshold=vol.get("pencilvox_solid_threshold"),
        grids=[g.name for g in vol.grids])


def find_canvas(scene):
    """The active object if it is a canvas, else the first canvas of the scene."""
    ob = bpy.context.view_layer.objects.active if bpy.context.view_layer else None
    if is_canvas(ob):
        return ob
    for ob in scene.objects:
        if is_canvas(ob):
            return ob
    return None


def volume_data_name(base, info, exclude=None):
    """A Volume datablock name that keeps Cycles' bounding mesh on the voxels.

    See core/cycles_workaround.py: Cycles shifts a volume's bounding mesh by a
    name-dependent amount in object units, which at 0.02 mm voxels moves it off
    the sheet and renders nothing.
    """
    taken = {v.name for v in bpy.data.volumes if v is not exclude}
    return cycles_workaround.safe_volume_name(base, info.voxel_size_m, info.active_dims, taken)


def path_for_blend(path):
    """A //relative path when the .blend is saved (the cache moves with it)."""
    if bpy.data.filepath:
        try:
            return bpy.path.relpath(path)
        except ValueError:   # another drive
            return path
    return path


def relative_to(path, blend):
    """``path`` as //relative to the .blend ``blend`` (absolute on another drive)."""
    try:
        rel = os.path.relpath(os.path.abspath(path), os.path.dirname(os.path.abspath(blend)))
    except ValueError:
        return path
    return "//" + rel.replace(os.sep, "/")


def make_source_relative(vol, blend):
    """The volume's SOURCE_KEY //relative to the .blend ``blend``, which may not
    be bpy.data.filepath yet (during the first save).  Its filepath needs no
    help: Blender makes absolute file paths relative when it writes the file,
    but not ID properties."""
    src = vol.get(SOURCE_KEY)
    if src and not src.startswith("//"):
        vol[SOURCE_KEY] = relative_to(src, blend)


def _new_volume(name, info, filepath):
    """A Volume datablock showing ``filepath`` at full precision in object space."""
    vol = bpy.data.volumes.new(volume_data_name(name, info))
    vol.filepath = filepath
    vol.render.precision = 'FULL'
    vol.render.space = 'OBJECT'
    return vol


def _link_object(name, vol, collection, tag):
    """A new object ``name`` holding ``vol``, marked with the ID property ``tag``, in ``collection``."""
    ob = bpy.data.objects.new(name, vol)
    ob[tag] = True
    collection.objects.link(ob)
    return ob


def import_canvas(filepath, collection=None, name=None, material=True, **shading_options):
    """Import a Pencilvox .vdb as a volume object; returns (object, CanvasInfo).

    Raises CanvasFileError (or its subclass VolumeLoadError) with a message
    that names the file and the reason; nothing is left behind on failure.
    """
    filepath = os.path.abspath(bpy.path.abspath(filepath))
    ensure_openvdb_module()
    info = ci.read_canvas_info(filepath)      # format check, sizes (pyopenvdb)
    missing = ci.missing_grids(info)
    if missing:
        raise CanvasFileError("%s has no %s grid: not a Pencilvox canvas"
                              % (filepath, " / ".join(missing)))
    name = name or os.path.splitext(os.path.basename(filepath))[0]
    vol = _new_volume(name, info, filepath)
    try:
        _load_grids(vol, filepath)
        loaded = {g.name for g in vol.grids}
        missing = ci.missing_paper_grids(loaded)
        if missing:
            raise VolumeLoadError("Blender sees no %s grid in %s" % (" / ".join(missing), filepath))
        store_info(vol, info)
        if material:
            from . import shading
            mat = shading.build_canvas_material(name, info.voxel_size_m,
                                                has_pigment="pigment_k" in loaded,
                                                solid_threshold=info.solid_threshold,
                                                **shading_options)
            vol.materials.append(mat)
    except Exception:
        bpy.data.volumes.remove(vol)
        raise
    ob = _link_object(name, vol, collection or bpy.context.scene.collection, "pencilvox_canvas")
    fit_viewport_display(ob, info)
    return ob, info


BOUNDS_KEY = "pencilvox_bounds_only"


def fit_viewport_display(ob, info):
    """A volume too big for the viewport's 3D texture (core/viewport.py) shows
    its bounds, not an error: the sheet plane's preview shows the drawing.
    Put back when a reload makes it fit (only if Pencilvox changed it)."""
    if info is None or info.size_x is None:
        return
    fits = viewport.volume_fits(info.size_x, info.size_y, info.size_z)
    if not fits and ob.display_type != 'BOUNDS':
        ob.display_type = 'BOUNDS'
        ob[BOUNDS_KEY] = True
    elif fits and ob.get(BOUNDS_KEY):
        ob.display_type = 'TEXTURED'
        del ob[BOUNDS_KEY]


# Blender 4.2+ (measured in 4.5 and 5.0) keeps every .vdb it has read in a
# session-wide file cache keyed by the path: the grid list, metadata and
# transforms of a file stay cached after its volumes drop it (only voxel trees
# are ever unloaded), so a rewritten file at the same path reloads stale.
# There the reload reads the file through a new path: a hard link (or copy)
# beside it, SOURCE_KEY keeping the real path.
FILE_CACHE_KEEPS_PATHS = bpy.app.version >= (4, 2, 0)
SOURCE_KEY = "pencilvox_source_path"
RELOAD_DIR = ".pencilvox-reload"
_ALIAS_COUNTER = itertools.count(1)


def source_path(vol):
    """Absolute path of the file a canvas volume shows (the original, not a reload alias)."""
    return os.path.abspath(bpy.path.abspath(vol.get(SOURCE_KEY) or vol.filepath))


def _fresh_alias(src):
    """A new path with the current content of ``src`` (hard link, else copy); old aliases removed."""
    import shutil
    folder = os.path.join(os.path.dirname(src), RELOAD_DIR)
    os.makedirs(folder, exist_ok=True)
    stem, ext = os.path.splitext(os.path.basename(src))
    in_use = {os.path.abspath(bpy.path.abspath(v.filepath)) for v in bpy.data.volumes}
    for name in os.listdir(folder):
        old = os.path.join(folder, name)
        if name.startswith(stem + ".") and old not in in_use:
            try:
                os.remove(old)
            except OSError:
                pass
    # Never a name this session has used: the cache remembers those too.
    while True:
        alias = os.path.join(folder, "%s.%d-%d%s" % (stem, os.getpid(), next(_ALIAS_COUNTER), ext))
        if not os.path.exists(alias):
            break
    try:
        os.link(src, alias)
    except OSError:
        shutil.copyfile(src, alias)
    return alias


def reload_canvas(ob, view_layer=None, filepath=None):
    """Reload a rewritten .vdb (TOOLCHAIN): clear filepath, update, set back, load.

    unload()/load() alone keeps the old voxels in Blender 3.4; in 4.2+ the
    path itself is cached (FILE_CACHE_KEEPS_PATHS), so the file is read
    through a fresh alias.  Updates the pencilvox_* properties from the file's
    metadata.  ``filepath``: the volume shows this file from now on (//relative
    when the .blend is saved).
    """
    vol = ob.data
    if filepath is not None:
        vol.pop(SOURCE_KEY, None)
        vol.filepath = path_for_blend(filepath)
    path = vol.get(SOURCE_KEY) or vol.filepath
    abspath = source_path(vol)
    ensure_openvdb_module()
    info = ci.read_canvas_info(abspath)
    view_layer = view_layer or bpy.context.view_layer
    vol.filepath = ""
    view_layer.update()
    if FILE_CACHE_KEEPS_PATHS:
        alias = _fresh_alias(abspath)
        vol[SOURCE_KEY] = path
        vol.filepath = bpy.path.relpath(alias) if path.startswith("//") else alias
    else:
        vol.filepath = path
    _load_grids(vol, abspath)
    store_info(vol, info)
    if info.solid_threshold is not None:
        from . import shading
        for mat in vol.materials:
            node = mat.node_tree.nodes.get(shading.PAPER_NODE) if mat and mat.node_tree else None
            if node is not None:
                node.inputs["Solid Threshold"].default_value = float(info.solid_threshold)
    # The grids' extent may have changed (pigment grows): keep the name safe.
    if cycles_workaround.max_offset_voxels(vol.name, info.voxel_size_m, info.active_dims) > \
            cycles_workaround.DEFAULT_TOLERANCE_VOXELS:
        vol.name = volume_data_name(vol.name, info, exclude=vol)
    fit_viewport_display(ob, info)
    view_layer.update()
    return info


# -- the bake's volumes ---------------------------------------------------------

def update_volumes(context, cache, paper_rewritten=True):
    """Create or reload the paper and pigment volume objects of the scene
    from the bake's cache folder ``cache``."""
    from . import scene_setup, shading
    scene, s = context.scene, context.scene.pencilvox
    canvas_path, pigment_path = bake_job.canvas_paths(cache)
    info = ci.read_canvas_info(canvas_path)
    vs = info.voxel_size_m
    view_layer = context.view_layer
    paper = s.paper_object if s.paper_object is not None and s.paper_object.name in scene.objects else None
    if paper is None:
        mat = shading.build_canvas_material(PAPER_OBJECT, vs, paper=s.paper, paper_density=s.paper_density,
                                            solid_threshold=info.solid_threshold, has_pigment=False)
        vol = _new_volume(PAPER_OBJECT, info, path_for_blend(canvas_path))
        vol.materials.append(mat)
        paper = _link_object(PAPER_OBJECT, vol, scene_setup.target_collection(scene), "pencilvox_canvas")
        s.paper_object = paper
        _load_grids(paper.data, canvas_path)
        fit_viewport_display(paper, info)
    elif paper_rewritten or source_path(paper.data) != os.path.abspath(canvas_path):
        reload_canvas(paper, view_layer, filepath=canvas_path)
        for mat in paper.data.materials:
            if mat is not None and mat.node_tree is not None:
                node = mat.node_tree.nodes.get(shading.NODE_PREFIX + "inv_voxel_size")
                if node is not None:
                    node.outputs[0].default_value = 1.0 / vs
    store_info(paper.data, info)
    pig = s.pigment_object if s.pigment_object is not None and s.pigment_object.name in scene.objects else None
    if pig is None:
        mat = shading.build_pigment_material(PIGMENT_OBJECT, vs, s.pigment_strength)
        vol = _new_volume(PIGMENT_OBJECT, info, path_for_blend(pigment_path))
        vol.materials.append(mat)
        pig = _link_object(PIGMENT_OBJECT, vol, scene_setup.target_collection(scene), "pencilvox_pigment")
        s.pigment_object = pig
        _load_grids(pig.data, pigment_path)
        fit_viewport_display(pig, info)
    else:
        reload_canvas(pig, view_layer, filepath=pigment_path)
    view_layer.update()
    return paper, pig
