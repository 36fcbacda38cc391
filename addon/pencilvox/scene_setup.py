# SPDX-License-Identifier: GPL-3.0-or-later
"""Render presets for a canvas: "scan", "raking" and "desk" (ARCHITECTURE 6).

"desk" puts the sheet on a desk (a matte wooden plane just under it) in a
small 3D scene: perspective camera in front of the sheet 40 degrees above
the desk (core/framing.desk_camera), sun at 40 degrees, a room-grey world.
``setup_layers`` splits a scene into compositing layers: view layers
"Paper" (the sheet's paper alone), "Pigment" (the pigment alone) and
"Scene" (everything else, without the sheet), film transparent,
volume passes on, for a multilayer EXR.

Both use the scan camera: orthographic, top-down, centred on the sheet at
(W vs / 2, H vs / 2), ortho_scale = W vs, image in the sheet's aspect ratio.
"scan" lights the sheet like a flatbed scanner lamp (sun at 45 degrees);
"raking" uses a grazing sun (10 degrees) that shows the relief, at 0.7 of the
scan's irradiance so the sunlit flanks of fibers do not clip
(framing.PRESET_IRRADIANCE).  The world is
dim: the sheet is lit by the sun, and thin spots of the paper let the dark
background through.  Cycles on the CPU, no denoiser (Debian's Blender has no
OpenImageDenoise), volume and transparent bounces >= 2 (paper white, not grey).
"""
import math

import bpy

from .core import framing

CAMERA_NAME = "Pencilvox Camera"
SUN_NAME = "Pencilvox Sun"
WORLD_NAME = "Pencilvox World"

# Irradiance on the sheet plane: pi, so that a perfect white Lambertian
# surface would render exactly 1.0 (Standard view transform): pixel values are
# reflectances, like a calibrated scan.
SHEET_IRRADIANCE = math.pi
WORLD_COLOR = (0.02, 0.02, 0.02)
# Multiple scattering in the paper needs many volume bounces: the mean linear
# value of bare white paper (table1-1, scan, 32 samples) is 0.93 at 16
# bounces, 1.19 at 64 and 1.19 at 256 before the tint calibration (which is
# measured at the default: core/transfer.tint_response_curve).  16 bounces
# left dense high-albedo strokes dark (a burnished yellow rendered olive).
# Most paths leave the dense surface within a few bounces, so the render time
# hardly grows with the limit.  The default is data/render_options.json's.
VOLUME_BOUNCES = framing.VOLUME_BOUNCES


# -- the drawing's layout --------------------------------------------------------
#
# A drawing made in the sidebar (Draw on the Sheet) lives in a collection of
# its own, "Pencilvox", a child of the scene's collection: the Grease Pencil
# drawing, the viewport sheet, the paper and pigment volumes, the camera, the
# sun (and the desk of the desk preset).  When that collection is made, the
# view layer the artist works in excludes every other collection (the startup
# file's Cube, Camera and Light; objects linked straight to the scene's
# collection are first moved into "Scene Objects"): nothing is deleted, the
# outliner's checkbox brings a collection back, into the viewport and the
# renders alike, lights included.  So a render shows, and is lit by, exactly
# what the view layer includes: the drawing's collection, the Pencilvox World,
# and whatever the artist included again.  The guides (the Grease Pencil
# drawing, the viewport sheet) are hidden from renders, not from the view.

DRAWING_COLLECTION = "Pencilvox"
DRAWING_COLLECTION_KEY = "pencilvox_drawing_collection"
SCENE_OBJECTS_COLLECTION = "Scene Objects"


def find_drawing_collection(scene):
    """The scene's drawing collection (a child of its collection), or None."""
    for coll in scene.collection.children:
        if coll.get(DRAWING_COLLECTION_KEY):
            return coll
    return None


def target_collection(scene):
    """Where Pencilvox puts what it makes in ``scene``: the drawing's collection
    if there is one, else the scene's collection (imported canvases, batch renders)."""
    return find_drawing_collection(scene) or scene.collection


def link_to_scene(scene, ob):
    """``ob`` in the scene's target collection (unless the scene has it already)."""
    if ob.name not in scene.objects:
        target_collection(scene).objects.link(ob)
    return ob


def _is_pencilvox(ob):
    return any(k.startswith("pencilvox_") for k in ob.keys()) or \
        ob.name.startswith(("Pencilvox ", CAMERA_NAME, SUN_NAME))


def _layer_collections(lc):
    yield lc
    for child in lc.children:
        yield from _layer_collections(child)


def ensure_drawing_collection(scene, view_layer=None):
    """The drawing's collection, made on first use (returns (collection, made)).

    When it is made: Pencilvox's objects of the scene's own collection move
    into it, the others into "Scene Objects", and ``view_layer`` (default: the
    context's) excludes every collection but the drawing's."""
    coll = find_drawing_collection(scene)
    if coll is not None:
        return coll, False
    coll = bpy.data.collections.new(DRAWING_COLLECTION)
    coll[DRAWING_COLLECTION_KEY] = True
    scene.collection.children.link(coll)
    others = None
    for ob in list(scene.collection.objects):
        if _is_pencilvox(ob):
            dest = coll
        else:
            if others is None:
                others = bpy.data.collections.new(SCENE_OBJECTS_COLLECTION)
                scene.collection.children.link(others)
            dest = others
        dest.objects.link(ob)
        scene.collection.objects.unlink(ob)
    view_layer = view_layer or bpy.context.view_layer
    if view_layer is not None and view_layer in tuple(scene.view_layers):
        for lc in view_layer.layer_collection.children:
            lc.exclude = lc.collection != coll
    return coll, True


def planned_info(scene):
    """A CanvasInfo of the sheet the sidebar describes (before its first bake)."""
    from .core import canvas_info as ci
    sh = scene.pencilvox.sheet
    return ci.CanvasInfo(path="", size_x=int(sh.size_x), size_y=int(sh.size_y),
                         size_z=2 * int(sh.depth), voxel_size_mm=float(sh.voxel_size_mm),
                         paper_depth=int(sh.depth))


def _object(scene, name, data):
    ob = bpy.data.objects.get(name)
    if ob is None or ob.type != ('CAMERA' if isinstance(data, bpy.types.Camera) else 'LIGHT'):
        ob = bpy.data.objects.new(name, data)
    else:
        ob.data = data
    return link_to_scene(scene, ob)


def _place_camera(scene, cam, f):
    """The camera object at framing f's clip range, location and rotation, made the scene's camera."""
    cam.clip_start = f.clip_start
    cam.clip_end = f.clip_end
    cam.shift_x = cam.shift_y = 0.0
    ob = _object(scene, CAMERA_NAME, cam)
    ob.location = f.location
    ob.rotation_mode = 'XYZ'
    ob.rotation_euler = f.rotation_euler
    ob.scale = (1.0, 1.0, 1.0)
    scene.camera = ob
    return ob


def setup_camera(scene, info):
    f = framing.scan_camera(info.size_x, info.size_y, info.size_z, info.voxel_size_m)
    cam = bpy.data.cameras.get(CAMERA_NAME) or bpy.data.cameras.new(CAMERA_NAME)
    cam.type = 'ORTHO'
    cam.ortho_scale = f.ortho_scale
    cam.sensor_fit = f.sensor_fit
    return _place_camera(scene, cam, f)


def setup_sun(scene, elevation_deg, azimuth_deg, irradiance=SHEET_IRRADIANCE):
    light = bpy.data.lights.get(SUN_NAME)
    if light is None or light.type != 'SUN':
        light = bpy.data.lights.new(SUN_NAME, 'SUN')
    light.energy = framing.sun_strength_for(elevation_deg, irradiance)
    light.angle = math.radians(0.5)
    light.color = (1.0, 1.0, 1.0)
    ob = _object(scene, SUN_NAME, light)
    ob.rotation_mode = 'XYZ'
    ob.rotation_euler = framing.sun_rotation_euler(elevation_deg, azimuth_deg)
    ob["pencilvox_sun_elevation"] = float(elevation_deg)
    ob["pencilvox_sun_azimuth"] = float(azimuth_deg)
    return ob


def setup_world(scene, color=WORLD_COLOR):
    world = bpy.data.worlds.get(WORLD_NAME) or bpy.data.worlds.new(WORLD_NAME)
    if bpy.app.version < (5, 0, 0):     # always on from 5.0 (use_nodes deprecated)
        world.use_nodes = True
    bg = world.node_tree.nodes.get("Background")
    if bg is None:
        bg = world.node_tree.nodes.new("ShaderNodeBackground")
        out = world.node_tree.nodes.get("World Output") or \
            world.node_tree.nodes.new("ShaderNodeOutputWorld")
        world.node_tree.links.new(bg.outputs[0], out.inputs["Surface"])
    bg.inputs["Color"].default_value = (*color, 1.0)
    bg.inputs["Strength"].default_value = 1.0
    scene.world = world
    return world


DENOISE_PREFILTERS = ("ACCURATE", "FAST", "NONE")
DEFAULT_DENOISE_PREFILTER = "ACCURATE"


def oidn_available():
    """True if this Blender's Cycles is built with OpenImageDenoise (run-time check).

    PyPI's bpy 4.5 / 5.0 are; Debian's 3.4 is not (it fails a denoised render
    with "Build without OpenImageDenoiser").
    """
    try:
        import _cycles
    except ImportError:
        return False
    return bool(getattr(_cycles, "with_openimagedenoise", False))


def resolve_denoise(denoise):
    """``denoise`` None -> on where OIDN exists; True on a Blender without it -> ValueError."""
    if denoise is None:
        return oidn_available()
    if denoise and not oidn_available():
        raise ValueError("this Blender %s has no OpenImageDenoise: render without denoising"
                         % bpy.app.version_string)
    return bool(denoise)


def setup_denoising(scene, denoise=None, prefilter=DEFAULT_DENOISE_PREFILTER):
    """Final-render denoising: OIDN on the CPU with the albedo and normal passes.

    ``denoise``: None = on where this Blender has OIDN, else off; returns
    whether it is on.  ``prefilter`` (ACCURATE / FAST / NONE) is OIDN's
    treatment of the albedo and normal passes.
    """
    cy = scene.cycles
    on = resolve_denoise(denoise)
    if prefilter not in DENOISE_PREFILTERS:
        raise ValueError("denoise prefilter must be one of %s, got %r"
                         % (", ".join(DENOISE_PREFILTERS), prefilter))
    cy.use_denoising = on
    cy.use_preview_denoising = False
    if on:
        cy.denoiser = 'OPENIMAGEDENOISE'
        cy.denoising_input_passes = 'RGB_ALBEDO_NORMAL'
        cy.denoising_prefilter = prefilter
        if hasattr(cy, "denoising_quality"):       # 4.1+
            cy.denoising_quality = 'HIGH'
        if hasattr(cy, "denoising_use_gpu"):       # 4.1+: this project renders on the CPU
            cy.denoising_use_gpu = False
    scene["pencilvox_denoise"] = on
    return on


def setup_cycles(scene, samples=16, resolution=None, info=None, seed=0,
                 volume_bounces=VOLUME_BOUNCES, step_rate=1.0, denoise=None,
                 denoise_prefilter=DEFAULT_DENOISE_PREFILTER):
    scene.render.engine = 'CYCLES'
    cy = scene.cycles
    cy.device = 'CPU'
    cy.samples = int(samples)
    cy.use_adaptive_sampling = False
    setup_denoising(scene, denoise, denoise_prefilter)
    cy.seed = int(seed)
    cy.volume_bounces = max(2, int(volume_bounces))   # >= 2: white paper, not grey
    cy.max_bounces = cy.volume_bounces + 8
    cy.transparent_max_bounces = 16   # >= 2: volume bounds are crossed as transparent
    cy.diffuse_bounces = 2
    cy.glossy_bounces = 2
    cy.transmission_bounces = 2
    cy.caustics_reflective = False
    cy.caustics_refractive = False
    cy.volume_step_rate = float(step_rate)   # times the material's rate (core/transfer.py)
    if hasattr(cy, "volume_biased"):
        # 5.0 renders volumes unbiased (null scattering) by default, ignoring the
        # step rate.  Measured on solver paper (small, 128 x 96, 8 samples):
        # unbiased 0.81 sRGB in 14.5 s, biased ray marching 0.93 in 2.2 s; 3.4
        # and 4.5 march (0.90-0.93), and the paper looks are calibrated on that.
        cy.volume_biased = True
    cy.volume_max_steps = 1024
    r = scene.render
    if resolution is not None:
        r.resolution_x, r.resolution_y = (int(v) for v in resolution)
    elif info is not None:
        r.resolution_x, r.resolution_y = framing.render_resolution(info.size_x, info.size_y)
    r.resolution_percentage = 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    r.film_transparent = False
    r.use_border = False
    scene.view_settings.view_transform = 'Standard'
    scene.view_settings.look = 'None'
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.display_settings.display_device = 'sRGB'


DESK_NAME = "Pencilvox Desk"
DESK_COLOR = (0.30, 0.17, 0.08)     # linear: oiled oak
DESK_WORLD_COLOR = (0.25, 0.25, 0.25)


def setup_desk_camera(scene, info, elevation_deg=framing.DESK_CAMERA_ELEVATION_DEG):
    f = framing.desk_camera(info.size_x, info.size_y, info.voxel_size_m, elevation_deg)
    cam = bpy.data.cameras.get(CAMERA_NAME) or bpy.data.cameras.new(CAMERA_NAME)
    cam.type = 'PERSP'
    cam.lens = f.lens_mm
    cam.sensor_width = f.sensor_mm
    cam.sensor_fit = 'HORIZONTAL'
    ob = _place_camera(scene, cam, f)
    return ob, f


def setup_desk(scene, info, framing_info):
    """A matte wooden desk plane just under the sheet (z = -0.1 voxel)."""
    mesh = bpy.data.meshes.get(DESK_NAME)
    if mesh is None:
        mesh = bpy.data.meshes.new(DESK_NAME)
        mesh.from_pydata([(-0.5, -0.5, 0), (0.5, -0.5, 0), (0.5, 0.5, 0), (-0.5, 0.5, 0)], [],
                         [(0, 1, 2, 3)])
    ob = bpy.data.objects.get(DESK_NAME)
    if ob is None or ob.type != 'MESH':
        ob = bpy.data.objects.new(DESK_NAME, mesh)
    link_to_scene(scene, ob)
    size = framing_info.desk_size
    w, h = info.sheet_size_m
    ob.location = (w / 2.0, h / 2.0, -0.1 * info.voxel_size_m)
    ob.scale = (size, size, 1.0)
    mat = bpy.data.materials.get(DESK_NAME) or bpy.data.materials.new(DESK_NAME)
    if bpy.app.version < (5, 0, 0):     # always on from 5.0 (use_nodes deprecated)
        mat.use_nodes = True
    bsdf = mat.node_tree.nodes.get("Principled BSDF")
    if bsdf is not None:
        bsdf.inputs["Base Color"].default_value = (*DESK_COLOR, 1.0)
        bsdf.inputs["Roughness"].default_value = 0.55
    if not mesh.materials:
        mesh.materials.append(mat)
    ob["pencilvox_desk"] = True
    return ob


def apply_preset(scene, canvas_ob, preset="scan", samples=16, resolution=None,
                 sun_azimuth_deg=framing.DEFAULT_SUN_AZIMUTH_DEG, sun_elevation_deg=None,
                 volume_bounces=VOLUME_BOUNCES, step_rate=1.0, denoise=None,
                 denoise_prefilter=DEFAULT_DENOISE_PREFILTER, seed=0):
    """Set up camera, light, world and Cycles for ``canvas_ob``; returns the CanvasInfo.

    ``denoise``: None = OIDN where available (setup_denoising), True / False.
    """
    from .volumes import canvas_info_of

    return apply_preset_info(scene, canvas_info_of(canvas_ob), preset=preset, samples=samples,
                             resolution=resolution, sun_azimuth_deg=sun_azimuth_deg,
                             sun_elevation_deg=sun_elevation_deg, volume_bounces=volume_bounces,
                             step_rate=step_rate, denoise=denoise,
                             denoise_prefilter=denoise_prefilter, seed=seed)


def apply_preset_info(scene, info, preset="scan", samples=16, resolution=None,
                      sun_azimuth_deg=framing.DEFAULT_SUN_AZIMUTH_DEG, sun_elevation_deg=None,
                      volume_bounces=VOLUME_BOUNCES, step_rate=1.0, denoise=None,
                      denoise_prefilter=DEFAULT_DENOISE_PREFILTER, seed=0):
    """apply_preset for a canvas described by ``info`` (planned_info: one not baked yet)."""
    if preset not in framing.PRESETS:
        raise ValueError("unknown preset %r (one of: %s)" % (preset, ", ".join(framing.PRESETS)))
    elevation = framing.preset_sun_elevation(preset) if sun_elevation_deg is None \
        else float(sun_elevation_deg)
    if preset == "desk":
        _, f = setup_desk_camera(scene, info)
        setup_desk(scene, info, f)
        setup_world(scene, DESK_WORLD_COLOR)
    else:
        setup_camera(scene, info)
        setup_world(scene)
    setup_sun(scene, elevation, sun_azimuth_deg,
              irradiance=SHEET_IRRADIANCE * framing.preset_irradiance(preset))
    setup_cycles(scene, samples=samples, resolution=resolution, info=info,
                 volume_bounces=volume_bounces, step_rate=step_rate, denoise=denoise,
                 denoise_prefilter=denoise_prefilter, seed=seed)
    scene["pencilvox_preset"] = preset
    return info


def apply_settings(scene, info):
    """apply_preset_info with the sidebar's render settings (scene.pencilvox)."""
    settings = scene.pencilvox
    res = framing.render_resolution(info.size_x, info.size_y, settings.resolution_x)
    # Denoise: None = with OIDN where this Blender has it; the checkbox turns it off.
    denoise = None if getattr(settings, "denoise", True) else False
    return apply_preset_info(scene, info, preset=settings.preset, samples=settings.samples,
                             resolution=res, sun_azimuth_deg=math.degrees(settings.sun_azimuth),
                             denoise=denoise)


def drawing_layout(scene, drawing_ob=None, view_layer=None):
    """The layout of the scene's drawing (see DRAWING_COLLECTION above): its
    collection, made on first use with the scene's camera, sun, world and
    Cycles set up for the sheet (before its first bake: the sheet the sidebar
    describes); the guides hidden from renders.  Returns the collection."""
    coll, made = ensure_drawing_collection(scene, view_layer)
    for ob in (drawing_ob, bpy.data.objects.get("Pencilvox Sheet")):
        if ob is not None:
            if ob.name not in coll.objects:
                coll.objects.link(ob)
            if ob.name in scene.collection.objects:
                scene.collection.objects.unlink(ob)
            ob.hide_render = True       # guides: in the view, not in renders
    if made:
        from .volumes import canvas_info_of, is_canvas
        paper = scene.pencilvox.paper_object
        info = canvas_info_of(paper) if is_canvas(paper) else planned_info(scene)
        apply_settings(scene, info)
    return coll


LAYER_PAPER = "Paper"
LAYER_PIGMENT = "Pigment"
LAYER_SCENE = "Scene"


def _collection(scene, name):
    coll = bpy.data.collections.get(name) or bpy.data.collections.new(name)
    if coll.name not in scene.collection.children:
        scene.collection.children.link(coll)
    return coll


def _layer_collection(view_layer, coll):
    for lc in view_layer.layer_collection.children:
        if lc.collection == coll:
            return lc
    raise KeyError(coll.name)


def setup_layers(scene, canvas_ob, passes=True):
    """Compositing layers (ARCHITECTURE 6): paper and pigment as separate view layers.

    The canvas object keeps the paper (its material slot is set per object to
    a paper-only material); a second object on the same Volume datablock (the
    grids are loaded once) gets a pigment-only material.  View layers:
    "Paper": the paper alone; "Pigment": the pigment alone (its alpha is its
    coverage, so pigment over paper composites); "Scene": every other
    object, without the sheet.  Film transparent;
    each layer with the volume direct / indirect passes.  Returns
    {layer name: view layer}.
    """
    from . import shading
    from .volumes import canvas_info_of

    info = canvas_info_of(canvas_ob)
    vol = canvas_ob.data
    base = vol.materials[0] if vol.materials else None
    settings = {}
    if base is not None and base.node_tree and shading.PAPER_NODE in base.node_tree.nodes:
        node = base.node_tree.nodes[shading.PAPER_NODE]
        settings = dict(paper=shading.paper_color(base),
                        solid_threshold=node.inputs["Solid Threshold"].default_value,
                        paper_density=node.inputs["Solid Density"].default_value,
                        ramp_start=node.inputs["Ramp Start"].default_value,
                        ramp_width=node.inputs["Ramp Width"].default_value,
                        loose_density=node.inputs["Loose Density"].default_value)
    paper_mat = shading.build_canvas_material(canvas_ob.name + " paper", info.voxel_size_m,
                                              has_pigment=False, **settings)
    pigment_mat = shading.build_canvas_material(canvas_ob.name + " pigment", info.voxel_size_m,
                                                has_paper=False, **settings)
    pig_ob = bpy.data.objects.new(canvas_ob.name + " pigment", vol)
    pig_ob["pencilvox_pigment_layer"] = True
    for ob, mat in ((canvas_ob, paper_mat), (pig_ob, pigment_mat)):
        if not ob.material_slots:
            vol.materials.append(base)
        ob.material_slots[0].link = 'OBJECT'
        ob.material_slots[0].material = mat
    c_paper = _collection(scene, "Pencilvox Paper")
    c_pigment = _collection(scene, "Pencilvox Pigment")
    for coll in canvas_ob.users_collection:
        coll.objects.unlink(canvas_ob)
    c_paper.objects.link(canvas_ob)
    c_pigment.objects.link(pig_ob)
    # Everything else (desk, props) moves into "Pencilvox Scene".
    c_scene = _collection(scene, "Pencilvox Scene")
    for ob in list(scene.collection.objects):
        if ob.type not in ('CAMERA', 'LIGHT'):
            scene.collection.objects.unlink(ob)
            c_scene.objects.link(ob)

    first = scene.view_layers[0]
    first.name = LAYER_SCENE
    layers = {LAYER_SCENE: first}
    for name in (LAYER_PAPER, LAYER_PIGMENT):
        layers[name] = scene.view_layers.get(name) or scene.view_layers.new(name)
    # Each layer renders its own collection alone (collection holdouts do not
    # cut volumes in Cycles 3.4: a held-out paper still renders white).
    rules = {  # collection -> (excluded, holdout) per layer
        LAYER_SCENE: {c_paper: (True, False), c_pigment: (True, False), c_scene: (False, False)},
        LAYER_PAPER: {c_paper: (False, False), c_pigment: (True, False), c_scene: (True, False)},
        LAYER_PIGMENT: {c_paper: (True, False), c_pigment: (False, False), c_scene: (True, False)},
    }
    for name, vl in layers.items():
        for coll, (exclude, holdout) in rules[name].items():
            lc = _layer_collection(vl, coll)
            lc.exclude = exclude
            lc.holdout = holdout
        vl.use_pass_combined = True
        if passes:
            vl.cycles.use_pass_volume_direct = True
            vl.cycles.use_pass_volume_indirect = True
    scene.render.film_transparent = True
    scene["pencilvox_layers"] = [LAYER_SCENE, LAYER_PAPER, LAYER_PIGMENT]
    return layers


COMPOSITE_GROUP = "Pencilvox Layers"


def composite_tree(scene):
    """(node tree, the socket its final image goes to), emptied, in either compositor API.

    Blender 5.0 dropped ``scene.node_tree`` and the Composite node: the
    compositor is a node group (``scene.compositing_node_group``) whose Group
    Output "Image" is the composite.  Up to 4.5 it is the scene's own tree
    (``use_nodes``) ending in a Composite node.
    """
    if hasattr(scene, "compositing_node_group"):               # 5.0+
        ng = scene.compositing_node_group
        if ng is None:
            ng = bpy.data.node_groups.get(COMPOSITE_GROUP)
            if ng is None or ng.bl_idname != "CompositorNodeTree":
                ng = bpy.data.node_groups.new(COMPOSITE_GROUP, "CompositorNodeTree")
            scene.compositing_node_group = ng
        ng.nodes.clear()
        ng.interface.clear()
        ng.interface.new_socket("Image", in_out='OUTPUT', socket_type='NodeSocketColor')
        out = ng.nodes.new("NodeGroupOutput")
        out.location = (900, 0)
        return ng, out.inputs["Image"]
    scene.use_nodes = True
    nt = scene.node_tree
    nt.nodes.clear()
    comp = nt.nodes.new("CompositorNodeComposite")
    comp.location = (900, 0)
    return nt, comp.inputs["Image"]


def _alpha_over_inputs(node):
    """(background, foreground) inputs of an Alpha Over node (named in 5.0, by index before)."""
    names = [s.name for s in node.inputs]
    if "Background" in names and "Foreground" in names:
        return node.inputs["Background"], node.inputs["Foreground"]
    return node.inputs[1], node.inputs[2]


def setup_composite(scene, background=(0.0, 0.0, 0.0)):
    """Compositor: Scene, then Paper, then Pigment, alpha-over in that order."""
    nt, final = composite_tree(scene)
    prev = None
    for n, name in enumerate((LAYER_SCENE, LAYER_PAPER, LAYER_PIGMENT)):
        rl = nt.nodes.new("CompositorNodeRLayers")
        rl.layer = name
        rl.location = (0, -300 * n)
        if prev is None:
            prev = rl.outputs["Image"]
            continue
        over = nt.nodes.new("CompositorNodeAlphaOver")
        over.location = (300 + 200 * n, -150 * n)
        bg, fg = _alpha_over_inputs(over)
        nt.links.new(prev, bg)
        nt.links.new(rl.outputs["Image"], fg)
        prev = over.outputs["Image"]
    nt.links.new(prev, final)
    return nt
