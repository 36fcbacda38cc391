# SPDX-License-Identifier: GPL-3.0-or-later
"""Render presets for a canvas: "scan" and "raking" (DESIGN 6).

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
# Multiple scattering in the paper needs many volume bounces: measured mean
# sRGB of solver paper (small, seed 3; scan, 45 deg sun, core/transfer.py's
# material) for 2/4/8/16/32/64 bounces: 0.70 / 0.79 / 0.87 / 0.93 / 0.95 /
# 0.96.  Most paths leave the dense surface within a few bounces, so the
# render time grows slowly with the limit (the volume step costs more, see
# core/transfer.py).  16 is the default; batch_render has --volume-bounces.
VOLUME_BOUNCES = 16


def _object(scene, name, data):
    ob = bpy.data.objects.get(name)
    if ob is None or ob.type != ('CAMERA' if isinstance(data, bpy.types.Camera) else 'LIGHT'):
        ob = bpy.data.objects.new(name, data)
    else:
        ob.data = data
    if ob.name not in scene.collection.objects:
        scene.collection.objects.link(ob)
    return ob


def setup_camera(scene, info):
    f = framing.scan_camera(info.size_x, info.size_y, info.size_z, info.voxel_size_m)
    cam = bpy.data.cameras.get(CAMERA_NAME) or bpy.data.cameras.new(CAMERA_NAME)
    cam.type = 'ORTHO'
    cam.ortho_scale = f.ortho_scale
    cam.sensor_fit = f.sensor_fit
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


def setup_cycles(scene, samples=16, resolution=None, info=None, seed=0,
                 volume_bounces=VOLUME_BOUNCES):
    scene.render.engine = 'CYCLES'
    cy = scene.cycles
    cy.device = 'CPU'
    cy.samples = int(samples)
    cy.use_adaptive_sampling = False
    cy.use_denoising = False          # no OpenImageDenoise in Debian's build
    cy.use_preview_denoising = False
    cy.seed = int(seed)
    cy.volume_bounces = max(2, int(volume_bounces))   # >= 2: white paper, not grey
    cy.max_bounces = cy.volume_bounces + 8
    cy.transparent_max_bounces = 16   # >= 2: volume bounds are crossed as transparent
    cy.diffuse_bounces = 2
    cy.glossy_bounces = 2
    cy.transmission_bounces = 2
    cy.caustics_reflective = False
    cy.caustics_refractive = False
    cy.volume_step_rate = 1.0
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


def apply_preset(scene, canvas_ob, preset="scan", samples=16, resolution=None,
                 sun_azimuth_deg=framing.DEFAULT_SUN_AZIMUTH_DEG, sun_elevation_deg=None,
                 volume_bounces=VOLUME_BOUNCES):
    """Set up camera, light, world and Cycles for ``canvas_ob``; returns the CanvasInfo."""
    from .volumes import canvas_info_of

    info = canvas_info_of(canvas_ob)
    elevation = framing.preset_sun_elevation(preset) if sun_elevation_deg is None \
        else float(sun_elevation_deg)
    setup_camera(scene, info)
    setup_sun(scene, elevation, sun_azimuth_deg,
              irradiance=SHEET_IRRADIANCE * framing.preset_irradiance(preset))
    setup_world(scene)
    setup_cycles(scene, samples=samples, resolution=resolution, info=info,
                 volume_bounces=volume_bounces)
    scene["pencilvox_preset"] = preset
    return info
