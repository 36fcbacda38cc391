# SPDX-License-Identifier: GPL-3.0-or-later
"""The Grease Pencil drawing: creating it, its palette materials, reading its
strokes (bpy side of core/gp_strokes.py) and the drawing-order log.

The drawing is a Grease Pencil object (v2 or v3, through gpencil/) aligned
with the sheet: at the sheet's origin, just above the paper, scaled (with
its pixel factor in v2) so that line width 1 is one voxel; one layer per tool (Pencil, Water, Eraser), a locked "Sheet"
layer with the sheet's outline and, after an import, a locked "Imported"
layer showing the imported document's strokes.  Each palette pencil has a
Grease Pencil material "PV <name>" carrying ``pencilvox_pencil``: a stroke's
material is its pencil.
"""
import json
import uuid

import bpy
import numpy as np
from bpy.app.handlers import persistent
from mathutils import Matrix

from .core import drawing_doc as dd
from .core import gp_strokes as gs
from .gpencil import NewStroke
from .gpencil import api as gp
from .gpencil import legacy

DRAWING_NAME = "Pencilvox Drawing"
MATERIAL_PREFIX = "PV "
ORDER_KEY = "pencilvox_order"
LINE_VOXEL_KEY = "pencilvox_line_voxel_mm"    # the voxel size (mm) line width 1 was made for
PENCIL_UID_KEY = "pencilvox_pencil_uid"          # the material's pencil (PencilvoxPencil.uid)
PENCIL_DEFINITION_KEY = "pencilvox_pencil_definition"   # a removed pencil's document pencil
SHEET_MATERIAL = "PV Sheet outline"
TOOL_MATERIALS = {"water": ("PV Water", (0.25, 0.55, 1.0, 0.6)),
                  "eraser": ("PV Eraser", (1.0, 0.55, 0.8, 0.6))}


def _srgb_to_linear(c):
    c = min(1.0, max(0.0, float(c)))
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def matrix_tuple(m):
    return tuple(tuple(float(m[i][j]) for j in range(4)) for i in range(4))


def voxel_size_m(scene):
    return scene.pencilvox.sheet.voxel_size_mm / 1000.0


def is_drawing(ob):
    return ob is not None and ob.type == gp.OBJECT_TYPE and bool(ob.get("pencilvox_drawing"))


def find_drawing(scene):
    ob = scene.pencilvox.drawing
    if is_drawing(ob) and ob.name in scene.objects:
        return ob
    for ob in scene.objects:
        if is_drawing(ob):
            return ob
    return None


def sheet_matrix(scene):
    ob = scene.pencilvox.paper_object
    if ob is not None and ob.name in scene.objects:
        return matrix_tuple(ob.matrix_world)
    return gs.IDENTITY


# -- palette ------------------------------------------------------------------

def new_pencil(scene, name):
    """A palette pencil named ``name`` (made unique), with an id of its own."""
    p = scene.pencilvox.pencils.add()
    p.uid = uuid.uuid4().hex
    p.name = unique_pencil_name(scene, name, exclude=p)
    return p


def ensure_default_palette(scene):
    s = scene.pencilvox
    if len(s.pencils):
        return
    for name, rgb, hardness, binder, soluble in dd.DEFAULT_PALETTE:
        p = new_pencil(scene, name)
        p.color = rgb
        p.hardness, p.binder, p.water_soluble = hardness, binder, soluble


def unique_pencil_name(scene, base="Pencil", exclude=None):
    """``base``, or ``base 2``, ``base 3``...: a name no other pencil has."""
    names = {p.name for p in scene.pencilvox.pencils if exclude is None or p != exclude}
    base = base.strip() or "Pencil"
    if base not in names:
        return base
    i = 2
    while "%s %d" % (base, i) in names:
        i += 1
    return "%s %d" % (base, i)


def pencil_renamed(pencil, scene):
    """The palette's name update: the name stays unique and non-empty, and the
    pencil's material (and so the strokes drawn with it) follows the new name."""
    name = unique_pencil_name(scene, pencil.name, exclude=pencil)
    if name != pencil.name:
        pencil.name = name          # runs this update again, with the unique name
        return
    sync_palette_materials(scene)


def _gp_material(name, rgba, pencil=None):
    mat = bpy.data.materials.get(name)
    if mat is None or not mat.is_grease_pencil:
        mat = bpy.data.materials.new(name)
        bpy.data.materials.create_gpencil_data(mat)
    mat.grease_pencil.color = rgba
    mat.grease_pencil.show_fill = False
    if pencil is not None:
        mat["pencilvox_pencil"] = pencil
    return mat


def _material_of_uid(uid):
    for mat in bpy.data.materials:
        if mat.get(PENCIL_UID_KEY) == uid:
            return mat
    return None


def pencil_material(pencil):
    """The pencil's Grease Pencil material "PV <name>", found by the pencil's
    id (so a renamed pencil keeps its material and its strokes): created,
    renamed, recolored as the palette says."""
    if not pencil.uid:
        pencil.uid = uuid.uuid4().hex
    name = MATERIAL_PREFIX + pencil.name
    mat = _material_of_uid(pencil.uid)
    if mat is None:
        old = bpy.data.materials.get(name)
        # A material of this name from before pencils had ids, made for this
        # pencil: adopted.  Else a new one (Blender suffixes a taken name).
        if old is not None and old.is_grease_pencil and PENCIL_UID_KEY not in old \
                and old.get("pencilvox_pencil", pencil.name) == pencil.name:
            mat = old
        else:
            mat = bpy.data.materials.new(name)
            bpy.data.materials.create_gpencil_data(mat)
        mat[PENCIL_UID_KEY] = pencil.uid
    if mat.name != name and not mat.name.startswith(name + "."):
        mat.name = name
    rgb = pencil.display_srgb()
    mat.grease_pencil.color = tuple(_srgb_to_linear(c) for c in rgb) + (1.0,)
    mat.grease_pencil.show_fill = False
    mat["pencilvox_pencil"] = pencil.name
    return mat


def _slot_index(ob, mat):
    for i, slot in enumerate(ob.material_slots):
        if slot.material == mat:
            return i
    ob.data.materials.append(mat)
    return len(ob.material_slots) - 1


def select_tool_material(ob, tool):
    """Make the material of ``tool`` ("water" or "eraser") the drawing's active one."""
    ob.active_material_index = _slot_index(ob, _gp_material(*TOOL_MATERIALS[tool]))


def sync_palette_materials(scene):
    """Give every palette pencil its material on the drawing (name and color
    follow the palette), and keep the active pencil's the one drawn with."""
    ob = find_drawing(scene)
    for p in scene.pencilvox.pencils:
        mat = pencil_material(p)
        if ob is not None:
            _slot_index(ob, mat)
    select_active_pencil(scene, layer=False)


def select_active_pencil(scene, layer=True):
    """The active pencil's material becomes the drawing's active one (what new
    strokes are drawn with); with ``layer``, the Pencil layer the active one."""
    s = scene.pencilvox
    ob = find_drawing(scene)
    if ob is None or not (0 <= s.active_pencil < len(s.pencils)):
        return
    mat = pencil_material(s.pencils[s.active_pencil])
    if not layer:
        active = gp.active_layer(ob.data)
        if active is not None and gp.layer_name(active) != gs.LAYER_NAMES["pencil"]:
            return      # drawing with water or the eraser: their material stays
    ob.active_material_index = _slot_index(ob, mat)
    if layer:
        pencil_layer = gp.get_layer(ob.data, gs.LAYER_NAMES["pencil"])
        if pencil_layer is not None:
            gp.set_active_layer(ob.data, pencil_layer)


def ensure_pencil_ids(scene):
    """Pencils of a .blend from before pencils had ids get theirs, and their
    materials (found by name, "PV <name>") are tied to them: opening a file."""
    for p in scene.pencilvox.pencils:
        if not p.uid:
            pencil_material(p)


def remove_pencil(scene, index):
    """Remove a palette pencil.  Its material keeps the pencil's definition, so
    the strokes drawn with it still bake as that pencil."""
    s = scene.pencilvox
    p = s.pencils[index]
    mat = pencil_material(p)
    mat[PENCIL_DEFINITION_KEY] = json.dumps(p.to_dict(), sort_keys=True)
    s.pencils.remove(index)
    s.active_pencil = max(0, min(s.active_pencil, len(s.pencils) - 1))
    select_active_pencil(scene, layer=False)


def pencil_of_material(mat, palette, uids=None):
    """(pencil name, document pencil or None when it is a palette pencil).

    ``palette``: the palette's pencil names; ``uids``: {pencil id: name}.  A
    material is its pencil's by id first (the pencil may have been renamed),
    then by name (materials from before pencils had ids)."""
    if mat is None:
        return None, None
    uids = uids or {}
    uid = mat.get(PENCIL_UID_KEY)
    name = mat.get("pencilvox_pencil") or mat.name
    if uid is not None:
        if uid in uids:
            return uids[uid], None
        # The pencil was removed: baked as it was (else as its color), under
        # a name the palette has not taken meanwhile.
        if name in palette:
            name = mat.name if mat.name not in palette else "%s (removed)" % mat.name
        if PENCIL_DEFINITION_KEY in mat:
            return name, json.loads(mat[PENCIL_DEFINITION_KEY])
    else:
        if name in palette:
            return name, None
        if mat.name.startswith(MATERIAL_PREFIX) and mat.name[len(MATERIAL_PREFIX):] in palette:
            return mat.name[len(MATERIAL_PREFIX):], None
        name = mat.name
    # A material the palette does not know: a pencil of its color, default lead.
    col = mat.grease_pencil.color if mat.grease_pencil else (0.0, 0.0, 0.0, 1.0)
    srgb = [_linear_to_srgb(c) for c in col[:3]]
    return name, dd.pencil_dict(color=srgb)


def _linear_to_srgb(c):
    c = min(1.0, max(0.0, float(c)))
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


# -- creating the drawing -------------------------------------------------------

def _layer(gpd, name):
    return gp.get_layer(gpd, name) or gp.new_layer(gpd, name)


def _outline(gpd, scene, ob):
    s = scene.pencilvox.sheet
    layer = _layer(gpd, gs.SHEET_LAYER)
    vs = voxel_size_m(scene)
    corners = [(0, 0), (s.size_x, 0), (s.size_x, s.size_y), (0, s.size_y), (0, 0)]
    local = gs.voxels_to_local(corners, sheet_matrix(scene), gs.inverse(matrix_tuple(gp.layer_matrix(ob, layer))),
                               vs, (s.depth + 1) * vs)
    mat = _slot_index(ob, _gp_material(SHEET_MATERIAL, (0.35, 0.35, 0.35, 1.0)))
    gp.write_strokes(ob, layer, [NewStroke(local, [1.0] * len(local), vs, mat)], clear=True)
    layer.lock = True
    layer.opacity = 0.6


def has_strokes(ob):
    return any(stroke_counts(ob).values())


def _place(ob, scene):
    """Put the drawing at the sheet's origin, a voxel above the paper (strokes
    show on top).  Its scale (and v2 pixel factor) make line width 1 one
    voxel, but only while it holds no strokes: the strokes are on the paper
    in millimetres, and keep their place and width whatever the voxel size."""
    s = scene.pencilvox
    vs = voxel_size_m(scene)
    if has_strokes(ob):
        scale = gs.xy_scale(matrix_tuple(ob.matrix_world))
    else:
        scale, pixel_factor = gs.drawing_scale(vs)
        gp.setup_data(ob.data, pixel_factor)
        ob[LINE_VOXEL_KEY] = float(s.sheet.voxel_size_mm)
    top = gs.transform(sheet_matrix(scene), (0.0, 0.0, (s.sheet.depth + 1) * vs))
    # (a mathutils Matrix: a nested tuple would be read column by column)
    ob.matrix_world = Matrix(gs.matmul(gs.translation(*top), gs.scaling(scale)))


def line_width_voxels(scene):
    """Voxels of line width 1 on the scene's drawing: 1 but after the voxel
    size changed under strokes (None without a drawing)."""
    ob = find_drawing(scene)
    if ob is None:
        return None
    made_for = ob.get(LINE_VOXEL_KEY)
    return float(made_for) / scene.pencilvox.sheet.voxel_size_mm if made_for else 1.0


def sheet_changed(scene):
    """The sheet's size, depth or voxel size changed: the outline follows the
    sheet; the strokes stay where they are on the paper, in millimetres (a
    drawing without strokes takes the new voxel size's scale)."""
    ob = find_drawing(scene)
    if ob is None:
        return
    _place(ob, scene)
    _outline(ob.data, scene, ob)
    _redraw_imported(scene, ob)
    ob.data.update_tag()


def _redraw_imported(scene, ob):
    base = scene.pencilvox.bake.base_document
    if base and gp.get_layer(ob.data, gs.IMPORTED_LAYER) is not None:
        draw_imported(scene, ob, json.loads(base))     # in voxels: it follows the sheet


def create_drawing(context):
    """The scene's Grease Pencil drawing, created or brought in line with the sheet."""
    scene = context.scene
    s = scene.pencilvox
    ensure_default_palette(scene)
    ob = find_drawing(scene)
    if ob is None:
        gpd = gp.new_data(DRAWING_NAME)
        ob = bpy.data.objects.new(DRAWING_NAME, gpd)
        ob["pencilvox_drawing"] = True
        if gp.VERSION == "v3":
            ob[legacy.MARK] = True      # nothing to restore (gpencil/legacy.py)
    # Its own collection, camera and sun; the guides hidden from renders
    # (scene_setup.drawing_layout: what takes part in a render).
    from . import scene_setup
    scene_setup.drawing_layout(scene, ob, context.view_layer)
    gpd = ob.data
    _place(ob, scene)
    s.drawing = ob
    _outline(gpd, scene, ob)
    _redraw_imported(scene, ob)
    for tool in gs.TOOLS:
        name = gs.LAYER_NAMES[tool]
        new = gp.get_layer(gpd, name) is None
        layer = _layer(gpd, name)
        if new:
            layer.opacity = 0.5      # the baked sheet shows through the strokes
        gp.ensure_frame(layer, scene.frame_current)
        if tool in TOOL_MATERIALS:
            _slot_index(ob, _gp_material(*TOOL_MATERIALS[tool]))
    sync_palette_materials(scene)
    select_active_pencil(scene)
    sync_layer_tools(scene, ob)
    ts = scene.tool_settings
    ts.gpencil_stroke_placement_view3d = 'ORIGIN'
    ts.gpencil_sculpt.lock_axis = 'AXIS_Z'      # draw on the sheet's plane (Top, X-Y)
    return ob


# -- reading strokes ---------------------------------------------------------

def stroke_counts(ob):
    counts = {}
    for tool in gs.TOOLS:
        layer = gp.get_layer(ob.data, gs.LAYER_NAMES[tool])
        counts[tool] = gp.stroke_count(layer) if layer is not None else 0
    return counts


def _mix(base, vertex):
    """A material colour (linear RGBA) with a vertex colour mixed in by its alpha."""
    f = min(1.0, max(0.0, float(vertex[3]))) if len(vertex) > 3 else 0.0
    return tuple(float(base[i]) * (1.0 - f) + float(vertex[i]) * f for i in range(3)), f


def _colour_pencil(name, rgb_linear):
    srgb = [_linear_to_srgb(c) for c in rgb_linear]
    return name, dd.pencil_dict(color=srgb)


def stroke_pencils(mat, raw, palette, uids=None):
    """What a stroke of material ``mat`` bakes: (line pencil, its document
    pencil or None for a palette pencil, is the line shown, fill pencil or
    None, its document pencil).  A palette material is its pencil; any other
    takes its stroke colour (the points' vertex colour mixed in, as the SVG
    import colours strokes) and, when it shows a fill, its fill colour."""
    if mat is None:
        rgb, f = _mix((0.0, 0.0, 0.0), raw.vertex_color)
        name, definition = _colour_pencil("No material" if f == 0.0 else "No material %s" % dd.srgb_hex(
            [_linear_to_srgb(c) for c in rgb]), rgb)
        return name, definition, True, None, None
    gpm = mat.grease_pencil
    name, definition = pencil_of_material(mat, palette, uids)
    show_line = bool(gpm.show_stroke) if gpm is not None else True
    fill, fill_def = None, None
    if definition is not None and gpm is not None:
        rgb, f = _mix(gpm.color, raw.vertex_color)
        if f > 0.0:
            name, definition = _colour_pencil(
                "%s %s" % (mat.name, dd.srgb_hex([_linear_to_srgb(c) for c in rgb])), rgb)
    if gpm is not None and gpm.show_fill:
        rgb, f = _mix(gpm.fill_color, raw.fill_color)
        base = mat.get("pencilvox_pencil") or mat.name
        fill, fill_def = _colour_pencil(
            "%s fill %s" % (base, dd.srgb_hex([_linear_to_srgb(c) for c in rgb])) if f > 0.0
            else "%s fill" % base, rgb)
    return name, definition, show_line, fill, fill_def


def layer_setting(scene, name):
    """The panel's tool for a layer (Layers): "AUTO" when it has none."""
    entry = scene.pencilvox.layer_tools.get(name)
    return entry.tool if entry is not None else "AUTO"


def sync_layer_tools(scene, ob=None):
    """Gives every layer of the drawing (but the add-on's own) an entry in the
    panel's Layers list, so its tool can be set; entries of layers that are
    gone stay (a layer renamed back finds its setting)."""
    ob = ob or find_drawing(scene)
    if ob is None:
        return
    entries = scene.pencilvox.layer_tools
    for layer in ob.data.layers:
        name = gp.layer_name(layer)
        if name not in gs.RESERVED_LAYERS and entries.get(name) is None:
            entries.add().name = name


def read_strokes(ob, palette, scene=None, skipped=None, uids=None):
    """({tool: [StrokeIn]} of the layers named Pencil, Water and Eraser,
    [StrokeIn] of every other layer in layer order, {pencil name: document
    pencil} of foreign materials).  ``uids``: {pencil id: name} of the
    palette.  Each layer's tool follows gs.layer_tool
    (the panel's per-layer setting wins); ``skipped`` counts strokes of
    ignored layers by reason."""
    layers, others, foreign = {t: [] for t in gs.TOOLS}, [], {}
    for layer in ob.data.layers:
        name = gp.layer_name(layer)
        tool, reason = gs.layer_tool(name, layer_setting(scene, name) if scene is not None else "AUTO")
        if tool is None:
            if reason is not None and skipped is not None:
                n = gp.stroke_count(layer)
                if n:
                    gs.count_skip(skipped, reason, n)
            continue
        out = layers[gs.TOOL_OF_LAYER[name]] if name in gs.TOOL_OF_LAYER else others
        m = matrix_tuple(gp.layer_matrix(ob, layer))
        for st in gp.read_strokes(ob, layer):
            pencil, fill, line = None, None, True
            if tool == "pencil":
                mat = ob.material_slots[st.material_index].material \
                    if 0 <= st.material_index < len(ob.material_slots) else None
                pencil, definition, line, fill, fill_def = stroke_pencils(mat, st, palette, uids)
                if definition is not None:
                    foreign[pencil] = definition
                if fill_def is not None:
                    foreign[fill] = fill_def
            out.append(gs.StrokeIn(tool, st.co, st.pressure, st.line_width, st.line_change,
                                   st.pixel_factor, m, pencil, fill, line))
    return layers, others, foreign


def restore_legacy_strokes(scene):
    """A drawing made in Grease Pencil v2 (Blender 3.4), opened in v3: its
    strokes' widths and pressures as they were (gpencil/legacy.py)."""
    ob = find_drawing(scene)
    if gp.VERSION != "v3" or ob is None or ob.get(legacy.MARK):
        return 0
    for view_layer in scene.view_layers:    # at load_post matrix_world is not evaluated yet
        view_layer.update()
    vs = voxel_size_m(scene)
    sheet = gs.Sheet(vs, gs.inverse(sheet_matrix(scene)))
    return legacy.restore(ob, scene, sheet, vs, scene.pencilvox.bake.ledger,
                          lambda layer: matrix_tuple(gp.layer_matrix(ob, layer)))


def update_order_log(ob):
    counts = stroke_counts(ob)
    log = ob.get(ORDER_KEY, "")
    new = gs.sync_log(log, counts)
    if new != log:
        ob[ORDER_KEY] = new
    return new, counts


@persistent
def on_depsgraph_update(scene, depsgraph=None):
    """Keeps each drawing's order log: which layer got each new stroke."""
    try:
        _APART[scene.name] = objects_apart(scene)   # (cheap: added and removed objects alike)
        for upd in (depsgraph.updates if depsgraph is not None else ()):
            idb = upd.id
            if gp.is_data(idb) or (isinstance(idb, bpy.types.Object)
                                   and idb.type == gp.OBJECT_TYPE):
                break
        else:
            return
        for ob in scene.objects:
            if is_drawing(ob):
                ob = ob.original if hasattr(ob, "original") else ob
                update_order_log(ob)
                sync_layer_tools(scene, ob)     # a joined drawing's layers appear in the panel
    except ReferenceError:
        pass


# scene name -> ((object name, strokes), ...) of the Grease Pencil objects
# that are not the drawing, as the depsgraph handler last counted them.
_APART = {}


def objects_apart(scene):
    """(name, stroke count) of each Grease Pencil object of the scene that is
    not its drawing: strokes the bake will not see until they are joined."""
    return tuple((o.name, sum(gp.stroke_count(l) for l in o.data.layers)) for o in scene.objects
                 if o.type == gp.OBJECT_TYPE and not o.get("pencilvox_drawing") and o.data is not None)


def document_operations(scene, skipped=None):
    """(operations, pencils of foreign materials, new ledger) of the scene's drawing:
    the imported document's operations first, then the strokes in drawing order.
    ``skipped``: {(what, reason): count} of what is not baked, filled in."""
    s = scene.pencilvox
    base = json.loads(s.bake.base_document)["operations"] if s.bake.base_document else []
    ob = find_drawing(scene)
    if ob is None:
        return list(base), {}, {}
    palette = {p.name for p in s.pencils}
    skipped = {} if skipped is None else skipped
    uids = {p.uid: p.name for p in s.pencils if p.uid}
    layers, others, foreign = read_strokes(ob, palette, scene, skipped, uids)
    log, _counts = update_order_log(ob)
    ledger = json.loads(s.bake.ledger) if s.bake.ledger else {}
    sheet = gs.Sheet(voxel_size_m(scene), gs.inverse(sheet_matrix(scene)))
    ops, new_ledger, _sigs = gs.convert_drawing(layers, sheet, s.tools_dict(), log, ledger,
                                                others=others, skipped=skipped)
    used = {op.get("pencil") for op in ops}
    return list(base) + ops, {k: v for k, v in foreign.items() if k in used}, new_ledger


_SUMMARY = {}


def stroke_summary(scene):
    """(strokes to bake, {(what, reason): count} not baked) of the scene's
    drawing, for the panel; cached while the layers' stroke counts and the
    settings stay the same."""
    ob = find_drawing(scene)
    if ob is None:
        return 0, {}
    s = scene.pencilvox
    # Grease Pencil objects beside the drawing (an SVG imported but not yet
    # joined): their strokes are not baked, and the panel says so. Counted by
    # the depsgraph handler, not here: this runs while the panel draws, and
    # reading an object that Join has just merged away crashed Blender 3.4.
    apart = _APART.get(scene.name, ())
    key = (ob.name, tuple((gp.layer_name(l), gp.stroke_count(l)) for l in ob.data.layers),
           tuple((e.name, e.tool) for e in s.layer_tools), s.pencil_tool.fills, s.pencil_tool.hatch_spacing,
           len(ob.material_slots), tuple(apart))
    hit = _SUMMARY.get(scene.name)
    if hit is not None and hit[0] == key:
        return hit[1]
    skipped = {}
    uids = {p.uid: p.name for p in s.pencils if p.uid}
    layers, others, _foreign = read_strokes(ob, {p.name for p in s.pencils}, scene, skipped, uids)
    total = 0
    for st in list(others) + [x for t in gs.TOOLS for x in layers[t]]:
        if not st.co:
            gs.count_skip(skipped, "fewer than 1 point")
        elif not st.line and not st.fill_pencil:
            gs.count_skip(skipped, "its material shows neither line nor fill")
        else:
            total += 1
            if st.fill_pencil and s.pencil_tool.fills != "HATCH":
                gs.count_skip(skipped, "Fills is set to Leave out", what="fill")
    for name, n in apart:
        if n:
            gs.count_skip(skipped, "on '%s', not in the drawing: select it, then the drawing, and join (Ctrl+J)"
                          % name, n)
    _SUMMARY[scene.name] = (key, (total, skipped))
    return total, skipped


def build_document(scene):
    """(document, new ledger) of the scene: paper, palette, operations.

    An imported document's paper and pencils are kept verbatim while the
    sidebar still says the same (they may hold fields the sidebar does not
    show), so import then export gives the same document."""
    s = scene.pencilvox
    ops, foreign, ledger = document_operations(scene)
    base = json.loads(s.bake.base_document) if s.bake.base_document else {}
    base_pencils = base.get("pencils", {})
    pencils = dict(foreign)
    for name, definition in s.palette_dict().items():
        if name in base_pencils and dd.pencil_equivalent(base_pencils[name], definition):
            definition = base_pencils[name]
        pencils[name] = definition
    for name, definition in base_pencils.items():
        pencils.setdefault(name, definition)
    paper = dd.merge_paper(s.sheet.to_dict(), base.get("paper"))
    doc = dd.build_document(paper, s.sheet.seed, pencils, ops)
    return doc, ledger


# -- imported documents: shown on a locked layer ---------------------------------

def _operation_material(op, doc):
    """The material an imported operation is shown with: its pencil's (made
    from the document's definition when the palette has none) or its tool's."""
    if op.get("tool") != "pencil":
        return _gp_material(*TOOL_MATERIALS[op["tool"]]) if op.get("tool") in TOOL_MATERIALS else None
    name = op.get("pencil")
    mat = bpy.data.materials.get(MATERIAL_PREFIX + name) if name else None
    if mat is not None or not name:
        return mat
    col = (0.3, 0.3, 0.3, 1.0)
    definition = doc.get("pencils", {}).get(name, {})
    if "color" in definition:
        col = tuple(_srgb_to_linear(c) for c in dd.hex_srgb(definition["color"])) + (1.0,)
    elif "pigment" in definition:
        col = tuple(_srgb_to_linear(c) for c in dd.pigment_display_srgb(definition["pigment"])) + (1.0,)
    elif "k" in definition and "s" in definition:
        col = tuple(_srgb_to_linear(c) for c in dd.pigment_display_srgb(
            (definition["k"], definition["s"]))) + (1.0,)
    return _gp_material(MATERIAL_PREFIX + name, col, name)


def show_imported(context, doc):
    """Draw the operations of ``doc`` on the drawing's locked "Imported" layer."""
    ob = create_drawing(context)
    return draw_imported(context.scene, ob, doc)


def draw_imported(scene, ob, doc):
    """The operations of ``doc`` on the drawing's locked Imported layer, at the sheet's voxels."""
    layer = _layer(ob.data, gs.IMPORTED_LAYER)
    vs = voxel_size_m(scene)
    inv = gs.inverse(matrix_tuple(gp.layer_matrix(ob, layer)))
    strokes = []
    for op in doc.get("operations", []):
        pts, prs, width = gs.operation_polyline(op)
        if not pts:
            continue
        mat = _operation_material(op, doc)
        local = gs.voxels_to_local(pts, sheet_matrix(scene), inv, vs, (scene.pencilvox.sheet.depth + 1) * vs)
        strokes.append(NewStroke(local, [float(p) for p in prs], width * vs,
                                 _slot_index(ob, mat) if mat is not None else 0))
    gp.write_strokes(ob, layer, strokes, clear=True)
    layer.lock = True
    layer.opacity = 0.8
    return ob
