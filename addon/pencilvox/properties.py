# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene settings of the add-on (bpy.types.Scene.pencilvox), saved with the .blend.

PencilvoxSettings
  paper, paper_density, pigment_strength, preset, ...   how canvases render
  sheet: PencilvoxPaper          the paper the solver makes (document ``paper``)
  pencils: [PencilvoxPencil]     the palette (document ``pencils``)
  pencil_tool, water_tool, eraser_tool   settings given to new strokes (pencil: fills too)
  layer_tools: [PencilvoxLayerTool]   per Grease Pencil layer: bake as Auto/Pencil/Water/Eraser/Ignore
  bake: PencilvoxBakeState       what was baked, where, and the running bake
"""
import math

import bpy

from .core import drawing_doc as dd
from . import native
from .core import framing, gp_strokes, sheet_memory, transfer

PAPER_ITEMS = [(key,) + transfer.PAPER_LABELS[key] for key in transfer.PAPER_PRESETS]
PRESET_ITEMS = framing.PRESET_LABELS   # data/render_options.json
SHEET_PRESET_ITEMS = [(name, label, sheet_memory.preset_tooltip(native(), name, size, desc))
                      for name, label, size, desc in dd.PAPER_PRESETS]
PRESET_SIZES = {name: tuple(size) for name, _label, size, _desc in dd.PAPER_PRESETS}
_VOXEL = dd.SHEET_FIELDS["voxel_size_mm"]        # the document's range is the panel's
PIGMENT_ITEMS = [(n, n.replace("_", " ").title(), "Curtis et al. 1997 Kubelka-Munk coefficients")
                 for n in dd.PIGMENT_NAMES]


def _palette_changed(self, context):
    from . import drawing
    drawing.sync_palette_materials(context.scene)


def _pencil_renamed(self, context):
    from . import drawing
    drawing.pencil_renamed(self, context.scene)


def _active_pencil_changed(self, context):
    from . import drawing
    drawing.select_active_pencil(context.scene)


def _sheet_changed(self, context):
    from . import drawing
    drawing.sheet_changed(context.scene)


def _sheet_preset_chosen(self, context):
    # A preset is a texture made for its sheet size: choosing it applies the
    # size and voxel size its tooltip gives (the artist can change them after).
    self.size_x, self.size_y = PRESET_SIZES[self.preset]
    self.voxel_size_mm = dd.PRESET_VOXEL_SIZES[self.preset]


def _float_fields(fields, prefix_doc):
    ann = {}
    for key, label, default, lo, hi, desc in fields:
        ann[key] = bpy.props.FloatProperty(name=label, default=default, min=lo, max=hi,
                                           description="%s (%s)" % (desc, prefix_doc))
    return ann


class PencilvoxFibers(bpy.types.PropertyGroup):
    __annotations__ = _float_fields(dd.FIBER_FIELDS, "document paper.pulp")


class PencilvoxTalc(bpy.types.PropertyGroup):
    __annotations__ = _float_fields(dd.TALC_FIELDS, "document paper.talc")


class PencilvoxPaper(bpy.types.PropertyGroup):
    preset: bpy.props.EnumProperty(name="Preset", items=SHEET_PRESET_ITEMS, default=dd.DEFAULT_PRESET,
                                   update=_sheet_preset_chosen,
                                   description="Paper microstructure (Takagi et al. 1999, Table 1)")
    size_x: bpy.props.IntProperty(name="Width", min=8, max=32768, default=512, update=_sheet_changed,
                                  description="Sheet width in voxels (times the voxel size: its width in mm)")
    size_y: bpy.props.IntProperty(name="Height", min=8, max=32768, default=384, update=_sheet_changed,
                                  description="Sheet height in voxels (times the voxel size: its height in mm)")
    depth: bpy.props.IntProperty(name="Depth", min=1, max=255, default=6, update=_sheet_changed,
                                 description="Paper layers (voxels)")
    seed: bpy.props.IntProperty(name="Seed", min=0, default=1,
                                description="Every random choice of the paper and the strokes derives from it")
    voxel_size_mm: bpy.props.FloatProperty(name="Voxel size", min=_VOXEL["min"], max=_VOXEL["max"],
                                           default=_VOXEL["default"], precision=3, step=0.1,
                                           update=_sheet_changed,
                                           description="Physical voxel size in millimetres "
                                                       "(%g to %g: data/paper_presets.json)"
                                                       % (_VOXEL["min"], _VOXEL["max"]))
    custom_fibers: bpy.props.BoolProperty(name="Custom fibers", default=False,
                                          description="Override the preset's pulp fiber parameters")
    fibers: bpy.props.PointerProperty(type=PencilvoxFibers)
    custom_talc: bpy.props.BoolProperty(name="Custom talc", default=False,
                                        description="Override the preset's talc (loading matter) parameters")
    talc: bpy.props.PointerProperty(type=PencilvoxTalc)

    def to_dict(self):
        fibers = {f[0]: getattr(self.fibers, f[0]) for f in dd.FIBER_FIELDS} if self.custom_fibers else None
        talc = {f[0]: getattr(self.talc, f[0]) for f in dd.TALC_FIELDS} if self.custom_talc else None
        return dd.paper_dict(self.preset, (self.size_x, self.size_y), self.depth, self.voxel_size_mm,
                             fibers=fibers, talc=talc)


class PencilvoxPencil(bpy.types.PropertyGroup):
    # ``name`` is the pencil's key in the document: the built-in one (same
    # storage), with an update that keeps it unique and renames its material.
    name: bpy.props.StringProperty(name="Name", update=_pencil_renamed,
                                   description="The pencil's name in the document")
    uid: bpy.props.StringProperty(name="Id", options={'HIDDEN'},
                                  description="Ties the pencil to its material whatever its name")
    color_mode: bpy.props.EnumProperty(
        name="Color from", default='COLOR', update=_palette_changed,
        items=[('COLOR', "Color", "An sRGB color, inverted to Kubelka-Munk K and S"),
               ('PIGMENT', "Pigment", "A named pigment (Curtis et al. 1997)"),
               ('KS', "K and S", "Explicit Kubelka-Munk absorption K and scattering S per unit amount")])
    color: bpy.props.FloatVectorProperty(name="Color", subtype='COLOR_GAMMA', size=3, min=0.0, max=1.0,
                                         default=(0.75, 0.16, 0.18), update=_palette_changed)
    pigment: bpy.props.EnumProperty(name="Pigment", items=PIGMENT_ITEMS, default="burnt_umber",
                                    update=_palette_changed)
    k: bpy.props.FloatVectorProperty(name="K", size=3, min=0.0, max=1000.0, default=(0.5, 0.5, 0.5),
                                     update=_palette_changed, description="Absorption per unit amount (RGB)")
    s: bpy.props.FloatVectorProperty(name="S", size=3, min=0.0, max=1000.0, default=(0.5, 0.5, 0.5),
                                     update=_palette_changed, description="Scattering per unit amount (RGB)")
    hardness: bpy.props.FloatProperty(name="Hardness", min=0.0, max=1.0, default=0.5,
                                      description="0 soft (lays down much pigment) .. 1 hard lead")
    binder: bpy.props.FloatProperty(name="Binder", min=0.0, max=1.0, default=0.5,
                                    description="Bonding agent: adhesion and resistance to water")
    water_soluble: bpy.props.FloatProperty(name="Water solubility", min=0.0, max=1.0, default=0.0,
                                           description="0 dry pencil .. 1 fully water-soluble")

    def display_srgb(self):
        if self.color_mode == 'COLOR':
            return tuple(self.color)
        if self.color_mode == 'KS':
            return dd.pigment_display_srgb((tuple(self.k), tuple(self.s)))
        return dd.pigment_display_srgb(self.pigment)

    def to_dict(self):
        kw = dict(hardness=self.hardness, binder=self.binder, water_soluble=self.water_soluble)
        if self.color_mode == 'PIGMENT':
            return dd.pencil_dict(pigment=self.pigment, **kw)
        if self.color_mode == 'KS':
            return dd.pencil_dict(k=tuple(self.k), s=tuple(self.s), **kw)
        return dd.pencil_dict(color=tuple(self.color), **kw)


_T = gp_strokes.TOOL_DEFAULTS


def _pressure_props(tool):
    return {
        "use_pressure": bpy.props.BoolProperty(
            name="Tablet pressure", default=_T[tool]["use_pressure"],
            description="Use the tablet pressure of each point (else the fixed pressure)"),
        "pressure_factor": bpy.props.FloatProperty(
            name="Pressure factor", min=0.0, max=4.0, default=_T[tool]["pressure_factor"],
            description="Multiplies the tablet pressure"),
        "pressure": bpy.props.FloatProperty(
            name="Pressure", min=0.0, max=1.0, default=_T[tool]["pressure"],
            description="Pressure without a tablet"),
    }


class PencilvoxPencilTool(bpy.types.PropertyGroup):
    __annotations__ = dict(
        _pressure_props("pencil"),
        fills=bpy.props.EnumProperty(
            name="Fills", default=_T["pencil"]["fills"],
            items=[('HATCH', "Hatch", "Fill a filled stroke (an imported SVG's shapes) with parallel "
                                      "pencil strokes in the fill's colour, clipped to its outline"),
                   ('LEAVE_OUT', "Leave out", "Bake only the lines; the panel counts the fills left out")],
            description="What the fills of Grease Pencil materials become"),
        hatch_spacing=bpy.props.FloatProperty(
            name="Hatch spacing", min=0.5, max=256.0, default=_T["pencil"]["hatch_spacing"],
            description="Distance between hatch strokes, voxels (also their width)"),
        hatch_angle_deg=bpy.props.FloatProperty(
            name="Hatch angle", min=-360.0, max=360.0, default=_T["pencil"]["hatch_angle_deg"],
            description="Angle of the hatch strokes against +x (degrees)"))

    def to_dict(self):
        return {k: getattr(self, k) for k in _T["pencil"]}


class PencilvoxWaterTool(bpy.types.PropertyGroup):
    __annotations__ = dict(
        _pressure_props("water"),
        thickness=bpy.props.FloatProperty(name="Thickness", min=0.1, max=256.0,
                                          default=_T["water"]["thickness"],
                                          description="Brush thickness in voxels (its probe radius)"),
        water=bpy.props.FloatProperty(name="Water", min=0.0, max=1.0, default=_T["water"]["water"],
                                      description="How wet the brush is"),
        speed=bpy.props.FloatProperty(name="Speed", min=0.0, max=1.0, default=_T["water"]["speed"],
                                      description="Brush speed"),
        kernel_length=bpy.props.FloatProperty(name="Kernel length", min=1.0, max=4096.0,
                                              default=_T["water"]["kernel_length"],
                                              description="How far dissolved pigment moves (voxels)"))

    def to_dict(self):
        return {k: getattr(self, k) for k in _T["water"]}


class PencilvoxEraserTool(bpy.types.PropertyGroup):
    __annotations__ = dict(
        _pressure_props("eraser"),
        softness=bpy.props.FloatProperty(name="Softness", min=0.0, max=1.0, default=_T["eraser"]["softness"],
                                         description="A softer eraser takes more and reaches deeper"),
        aspect=bpy.props.FloatProperty(name="Aspect", min=0.05, max=1.0, default=_T["eraser"]["aspect"],
                                       description="Minor / major semi-axis of the elliptical pat"),
        angle_deg=bpy.props.FloatProperty(name="Angle", min=-360.0, max=360.0,
                                          default=_T["eraser"]["angle_deg"],
                                          description="Angle of the pat's major axis against +x (degrees)"))

    def to_dict(self):
        return {k: getattr(self, k) for k in _T["eraser"]}


LAYER_TOOL_ITEMS = [
    ('AUTO', "Auto", gp_strokes.LAYER_RULE),
    ('PENCIL', "Pencil", "Pencil strokes, each stroke's material its pencil"),
    ('WATER', "Water", "Water brush strokes"),
    ('ERASER', "Eraser", "Eraser strokes"),
    ('IGNORE', "Ignore", "Not baked (guides, references); the panel counts the strokes it skips")]


class PencilvoxLayerTool(bpy.types.PropertyGroup):
    # ``name`` (built in): the Grease Pencil layer's name
    tool: bpy.props.EnumProperty(name="Bake as", items=LAYER_TOOL_ITEMS, default='AUTO',
                                 description="What this layer's strokes are baked as. " + gp_strokes.LAYER_RULE)


# A path property that holds a //-relative path says so from Blender 4.5 on
# (else 4.5 warns on every "//..." it is given); older Blenders lack the flag.
RELATIVE_PATH = {'PATH_SUPPORTS_BLEND_RELATIVE'} if bpy.app.version >= (4, 5, 0) else set()


class PencilvoxBakeState(bpy.types.PropertyGroup):
    is_baking: bpy.props.BoolProperty(name="Baking", default=False, options={'SKIP_SAVE'})
    progress: bpy.props.FloatProperty(name="Progress", subtype='PERCENTAGE', min=0.0, max=100.0,
                                      default=0.0, options={'SKIP_SAVE'})
    status: bpy.props.StringProperty(name="Status", default="")
    cache_dir: bpy.props.StringProperty(name="Canvas cache", subtype='DIR_PATH', default="",
                                        options=RELATIVE_PATH,
                                        description="Folder of the last bake's canvas.vdb and pigment.vdb")
    baked_document: bpy.props.StringProperty(
        name="Baked document", default="",
        description="The drawing document of the last bake (rebuilds the canvas when its cache is missing)")
    base_document: bpy.props.StringProperty(
        name="Imported document", default="",
        description="Operations of an imported document, drawn before the Grease Pencil strokes")
    ledger: bpy.props.StringProperty(name="Stroke ledger", default="",
                                     description="Operations the strokes were baked with (JSON)")
    baked_operations: bpy.props.IntProperty(name="Baked operations", default=0)
    # Strokes of the drawing that the canvas holds (a hatched fill is one
    # stroke of many operations): what the panel counts against its strokes.
    baked_strokes: bpy.props.IntProperty(name="Baked strokes", default=0)
    stroke_count: bpy.props.IntProperty(name="Strokes", default=0, options={'SKIP_SAVE'})


def _paper_look_changed(self, context):
    # Each look has its own density (washi is half as dense as the white and
    # brown papers): picking a look starts from that, the artist tunes it after.
    self.paper_density = transfer.paper_look(self.paper).solid_density


class PencilvoxSettings(bpy.types.PropertyGroup):
    paper: bpy.props.EnumProperty(name="Paper", items=PAPER_ITEMS, default=transfer.DEFAULT_PAPER,
                                  update=_paper_look_changed,
                                  description="Paper color of newly imported canvases and the preview "
                                              "(sets the paper density to the look's own)")
    paper_density: bpy.props.FloatProperty(
        name="Paper density", min=0.0, soft_max=50.0, default=transfer.SOLID_DENSITY,
        description="Scattering optical depth of one solid paper voxel "
                    "(Solid Density of the Pencilvox Paper node group; set from the paper look)")
    pigment_strength: bpy.props.FloatProperty(
        name="Pigment strength", min=0.0, soft_max=10.0, default=1.0,
        description="Multiplier on the Kubelka-Munk K and S of the pigment")
    preset: bpy.props.EnumProperty(name="Preset", items=PRESET_ITEMS, default=framing.PRESETS[0])
    sun_azimuth: bpy.props.FloatProperty(
        name="Sun azimuth", subtype='ANGLE', default=math.radians(framing.DEFAULT_SUN_AZIMUTH_DEG),
        description="Direction the light comes from, counter-clockwise from +X")
    samples: bpy.props.IntProperty(name="Samples", min=1, soft_max=1024, default=16)
    denoise: bpy.props.BoolProperty(
        name="Denoise", default=True,
        description="Denoise renders with OpenImageDenoise (albedo and normal passes) where this "
                    "Blender has it (4.5, 5.0; not Debian's 3.4)")
    resolution_x: bpy.props.IntProperty(
        name="Width", min=1, max=framing.MAX_SIDE, default=framing.DEFAULT_WIDTH,
        description="Image width in pixels; the height follows the sheet's aspect ratio")

    sheet: bpy.props.PointerProperty(type=PencilvoxPaper)
    pencils: bpy.props.CollectionProperty(type=PencilvoxPencil)
    active_pencil: bpy.props.IntProperty(name="Active pencil", default=0, min=0,
                                         update=_active_pencil_changed)
    pencil_tool: bpy.props.PointerProperty(type=PencilvoxPencilTool)
    water_tool: bpy.props.PointerProperty(type=PencilvoxWaterTool)
    eraser_tool: bpy.props.PointerProperty(type=PencilvoxEraserTool)
    layer_tools: bpy.props.CollectionProperty(type=PencilvoxLayerTool, name="Layer tools",
                                              description="Per Grease Pencil layer (by name): what it bakes as")
    bake: bpy.props.PointerProperty(type=PencilvoxBakeState)
    drawing: bpy.props.PointerProperty(type=bpy.types.Object, name="Drawing",
                                       description="The Grease Pencil drawing whose strokes are baked")
    paper_object: bpy.props.PointerProperty(type=bpy.types.Object, name="Paper volume")
    pigment_object: bpy.props.PointerProperty(type=bpy.types.Object, name="Pigment volume")

    def tools_dict(self):
        return {"pencil": self.pencil_tool.to_dict(), "water": self.water_tool.to_dict(),
                "eraser": self.eraser_tool.to_dict()}

    def palette_dict(self):
        return {p.name: p.to_dict() for p in self.pencils}


CLASSES = [PencilvoxFibers, PencilvoxTalc, PencilvoxPaper, PencilvoxPencil, PencilvoxPencilTool,
           PencilvoxWaterTool, PencilvoxEraserTool, PencilvoxLayerTool, PencilvoxBakeState, PencilvoxSettings]
