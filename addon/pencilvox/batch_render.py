# SPDX-License-Identifier: GPL-3.0-or-later
"""Render a Pencilvox .vdb to an image in Blender's background mode (ARCHITECTURE 7).

    blender -b --factory-startup --python addon/pencilvox/batch_render.py -- \\
        --vdb paper.vdb -o paper.png [--samples N] [--resolution WxH] \\
        [--preset scan|raking|desk] [--paper white|brown|washi] [--layers] [--no-denoise]
    PYTHON addon/pencilvox/batch_render.py --vdb paper.vdb -o paper.png ...
        (PYTHON: an interpreter with the bpy module, e.g. .venvs/bpy-4.5/bin/python)

Options and defaults: data/render_options.json, the table `pencilvox render`
reads too (it passes its options on as given, so the two cannot differ):
8 samples, 64 volume bounces, volume step
rate 1 (steps of half a voxel with the material's rate: longer steps
lighten thin strokes, whatever a pixel covers), denoised with OpenImageDenoise (albedo + normal
passes) where this Blender has it (scene_setup.oidn_available: 4.5 / 5.0),
else raw with the reconstruction filter of core/postfilter.py (3.4).
``--layers`` renders the compositing layers of scene_setup.setup_layers
(view layers Scene, Paper, Pigment; film transparent; volume passes): a .exr
output is a multilayer EXR with every layer and pass, any other format gets
the composite (Pigment over Paper over Scene).

Works from the source tree and from an installed add-on (the package is found
next to this file).  Prints progress lines and the render time; on failure
prints one line "pencilvox-render: error: ..." on stderr and exits with 2 (bad
arguments or input file) or 1 (failure inside Blender).  The image is written
to a temporary name and renamed, so a failed run leaves no partial file.
"""
import argparse
import math
import os
import sys
import time

PROG = "pencilvox-render"
EXIT_BAD_INPUT = 2
EXIT_FAILURE = 1
FORMATS = {".png": "PNG", ".exr": "OPEN_EXR", ".jpg": "JPEG", ".jpeg": "JPEG",
           ".tif": "TIFF", ".tiff": "TIFF"}


class UsageError(Exception):
    pass


class Parser(argparse.ArgumentParser):
    """argparse whose errors are one UsageError line (exit 2), not usage + error."""

    def error(self, message):  # one line, not usage + error
        raise UsageError("%s (see --help)" % message)


def _value_type(spec, choices):
    """argparse's type for one option of data/render_options.json: converts
    and checks as `pencilvox render` does (native/core/render_options.cpp)."""
    kind = spec["type"]
    lo, hi, lo_open = spec.get("min"), spec.get("max"), spec.get("min_exclusive", False)

    def in_range(v):
        return (lo is None or (v > lo if lo_open else v >= lo)) and (hi is None or v <= hi)

    def range_text():
        return "%s%g, %g]" % ("(" if lo_open else "[", lo, hi)

    def convert(text):
        if kind == "choice":
            if text not in choices:
                raise argparse.ArgumentTypeError("must be one of %s, got %r" % (", ".join(choices), text))
            return text
        if kind in ("int", "float"):
            try:
                v = int(text) if kind == "int" else float(text)
            except ValueError:
                raise argparse.ArgumentTypeError("must be %s in %s, got %r" % (
                    "an integer" if kind == "int" else "a number", range_text(), text))
            if not (math.isfinite(v) and in_range(v)):
                raise argparse.ArgumentTypeError("must be in %s, got %s" % (range_text(), text))
            return v
        if kind == "size":
            sides = text.lower().split("x")
            if not (1 <= len(sides) <= 2 and all(x.isdigit() and in_range(int(x)) for x in sides)):
                raise argparse.ArgumentTypeError(
                    "must be WxH or W, each side an integer in %s, got %r" % (range_text(), text))
            return text
        return text
    convert.__name__ = spec["name"]   # argparse names the option's type in errors
    return convert


def make_parser():
    p = Parser(prog=PROG, description="Render a Pencilvox canvas (.vdb) with Cycles.",
                epilog="Run as: blender -b --factory-startup --python batch_render.py -- ARGS")
    p.add_argument("--vdb", required=True, help="canvas file written by the solver")
    p.add_argument("-o", "--output", required=True,
                   help="image to write (.png, .exr, .jpg, .tif)")
    add_render_options(p)
    return p


def add_render_options(p):
    """Every option of data/render_options.json, the table that `pencilvox
    render` reads too (it passes its options on as given), on parser ``p``."""
    from pencilvox.core import facts, framing, transfer
    choices_from = {"paper_looks": list(transfer.PAPER_LOOKS), "presets": list(framing.PRESETS)}
    for spec in facts.load("render_options")["options"]:
        flag = "--" + spec["name"]
        default = spec.get("default")
        text = spec["help"] + ("" if default is None else " (default %s)" % default)
        if spec["type"] == "flag":
            p.add_argument(flag, action="store_true", help=text)
            continue
        choices = spec.get("choices") or choices_from.get(spec.get("choices_from"))
        p.add_argument(flag, type=_value_type(spec, choices), default=default, help=text,
                       metavar=spec.get("metavar") or (spec["name"].upper().replace("-", "_")))
    return p


def script_args(argv, script=__file__):
    """The script's own arguments: after "--" (blender -b --python batch_render.py -- ARGS),
    or after the script (PYTHON batch_render.py ARGS, PYTHON having the bpy module)."""
    if "--" in argv:
        return argv[argv.index("--") + 1:]
    if argv and os.path.basename(argv[0]) == os.path.basename(script):
        return argv[1:]
    return []


def parse_args(args):
    """The options, checked (the table's types and ranges, and the output's format)."""
    _ensure_package_importable()
    a = make_parser().parse_args(args)
    a.denoise = not a.no_denoise
    ext = os.path.splitext(a.output)[1].lower()
    if ext not in FORMATS:
        raise UsageError("--output must end in one of %s, got %r"
                         % (", ".join(sorted(FORMATS)), a.output))
    return a


def _ensure_package_importable():
    here = os.path.dirname(os.path.abspath(__file__))       # .../pencilvox
    parent = os.path.dirname(here)                          # .../addon or .../addons
    if parent not in sys.path:
        sys.path.insert(0, parent)


def log(msg):
    print("%s: %s" % (PROG, msg), flush=True)


class Setup:
    """The scene ``build_scene`` made: scene, canvas object and its CanvasInfo,
    resolution, step rate, whether it is denoised, the post-filter's
    smoothing (voxels) and sigma (pixels; 0 = none)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def build_scene(a, say=None):
    """A factory scene with the canvas ``a.vdb`` imported and the preset, Cycles,
    denoising (and with ``a.layers`` the compositing layers) of the options
    ``a`` (parse_args's); returns a Setup.  Raises UsageError for bad input.
    ``say``: where its progress lines go (default: this script's log)."""
    import bpy
    from pencilvox import scene_setup, volumes
    from pencilvox.core import framing, postfilter, transfer
    from pencilvox.core.canvas_info import CanvasFileError

    vdb = os.path.abspath(a.vdb)
    if not os.path.isfile(vdb):
        raise UsageError("no such file: %s" % vdb)
    try:
        transfer.paper_preset(a.paper)
        res_w, res_h = framing.parse_resolution(a.resolution) if a.resolution else (None, None)
    except ValueError as exc:
        raise UsageError(str(exc))

    say = say or log
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    say("loading %s" % vdb)
    shading = {"paper": a.paper, "pigment_strength": a.pigment_strength}
    if a.paper_density is not None:
        shading["paper_density"] = a.paper_density
    try:
        ob, info = volumes.import_canvas(vdb, collection=scene.collection, **shading)
    except CanvasFileError as exc:
        raise UsageError(str(exc))
    say("canvas: %s; grids: %s" % (info.describe(), ", ".join(g.name for g in ob.data.grids)))
    resolution = framing.render_resolution(info.size_x, info.size_y, res_w, res_h)
    err = framing.aspect_error(info.size_x, info.size_y, *resolution)
    if err > 0.01:
        say("warning: image aspect %dx%d differs from the sheet's %dx%d by %.1f%%"
            % (resolution + (info.size_x, info.size_y, err * 100.0)))
    kw = {}
    if a.sun_azimuth is not None:
        kw["sun_azimuth_deg"] = a.sun_azimuth
    if a.volume_bounces is not None:
        kw["volume_bounces"] = a.volume_bounces
    step_rate = a.step_rate
    try:
        denoise = scene_setup.resolve_denoise(None if a.denoise else False)
    except ValueError as exc:
        raise UsageError(str(exc))
    scene_setup.apply_preset(scene, ob, preset=a.preset, samples=a.samples,
                             resolution=resolution, sun_elevation_deg=a.sun_elevation,
                             step_rate=step_rate, denoise=denoise,
                             denoise_prefilter=a.denoise_prefilter, seed=a.seed, **kw)
    if a.layers:
        scene_setup.setup_layers(scene, ob)
        scene_setup.setup_composite(scene)
    # The post-filter stands in for a denoiser: denoised renders skip it
    # unless --smooth asks for it (docs/RENDERING.md, scripts/measure-denoise.py).
    smooth = (0.0 if denoise else postfilter.SMOOTH_VOXELS) if a.smooth is None else a.smooth
    sigma = postfilter.sigma_pixels(smooth, info.size_x, info.size_y, *resolution)
    return Setup(scene=scene, ob=ob, info=info, resolution=resolution, step_rate=step_rate,
                 denoise=denoise, smooth=smooth, sigma=sigma)


def describe(a, setup):
    """The log line of what renders: size, preset, samples, seed, denoising..."""
    scene = setup.scene
    return ("%dx%d, preset %s, paper %s, %d samples, seed %d, %d volume bounces, "
            "step rate %.2f, %s%s (Cycles CPU, %d threads)"
            % (setup.resolution[0], setup.resolution[1], a.preset, a.paper, a.samples, a.seed,
               scene.cycles.volume_bounces, setup.step_rate,
               "denoised (OpenImageDenoise, albedo + normal, prefilter %s)" % a.denoise_prefilter
               if setup.denoise else "not denoised",
               ", layers %s" % "/".join(scene["pencilvox_layers"]) if a.layers else "",
               scene.render.threads))


def run(a):
    import bpy

    out = os.path.abspath(a.output)
    if not os.path.isdir(os.path.dirname(out)):
        raise UsageError("output folder does not exist: %s" % os.path.dirname(out))
    t0 = time.time()
    setup = build_scene(a)
    scene = setup.scene
    ext = os.path.splitext(out)[1].lower()
    r = scene.render
    set_format(r.image_settings, FORMATS[ext])
    r.use_file_extension = False
    stem = os.path.join(os.path.dirname(out), ".%s.tmp-%d" % (
        os.path.splitext(os.path.basename(out))[0], os.getpid()))
    tmp = stem + ext
    sigma, smooth = setup.sigma, setup.smooth
    if a.layers:
        sigma = 0.0   # the layers are written as rendered (the filter reads one image)
        if FORMATS[ext] == "OPEN_EXR":
            set_format(r.image_settings, "OPEN_EXR_MULTILAYER", depth="32")
    # With a filter, Cycles writes a linear float EXR that is filtered and then
    # saved through the scene's view transform and format.
    raw = stem + ".raw.exr" if sigma > 0 else tmp
    if sigma > 0:
        set_format(r.image_settings, "OPEN_EXR", depth="32")
    r.filepath = raw
    if a.save_blend:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(a.save_blend), check_existing=False)
        log("saved scene %s" % os.path.abspath(a.save_blend))
    log("rendering " + describe(a, setup))
    t1 = time.time()
    try:
        try:
            result = bpy.ops.render.render(write_still=True)
        except RuntimeError as exc:
            raise RuntimeError("render failed: %s" % str(exc).strip())
        dt = time.time() - t1
        if "FINISHED" not in result or not os.path.isfile(raw):
            raise RuntimeError("render failed: Blender wrote no image (%s)" % ", ".join(result))
        if sigma > 0:
            log("reconstruction filter: Gaussian of %.2f voxel = %.2f px" % (smooth, sigma))
            filter_and_save(scene, raw, tmp, sigma, FORMATS[ext])
        os.replace(tmp, out)
    finally:
        _remove(tmp)
        if raw != tmp:
            _remove(raw)
    log("render time %.2f s (total %.2f s)" % (dt, time.time() - t0))
    log("wrote %s" % out)
    return 0


def set_format(settings, fmt, depth=None):
    if hasattr(settings, "media_type"):
        # 5.0: the formats are grouped by media type; OPEN_EXR_MULTILAYER is
        # offered only under MULTI_LAYER_IMAGE, the others under IMAGE.
        settings.media_type = 'MULTI_LAYER_IMAGE' if fmt == "OPEN_EXR_MULTILAYER" else 'IMAGE'
    settings.file_format = fmt
    if fmt in ("OPEN_EXR", "OPEN_EXR_MULTILAYER"):
        settings.color_depth = depth or "16"
        settings.color_mode = "RGBA"
    else:
        settings.color_mode = "RGB"
        if fmt in ("PNG", "TIFF"):
            settings.color_depth = "8"


def filter_and_save(scene, raw, dst, sigma, fmt):
    """Blur the linear EXR ``raw`` (core/postfilter.py) and save it like a render."""
    import bpy
    import numpy as np
    from pencilvox.core import postfilter

    src = bpy.data.images.load(raw, check_existing=False)
    img = None
    try:
        w, h = src.size
        px = np.empty(w * h * 4, np.float32)
        src.pixels.foreach_get(px)
        px = postfilter.blur(px.reshape(h, w, 4), sigma)
        img = bpy.data.images.new("pencilvox-filtered", w, h, alpha=True, float_buffer=True)
        img.colorspace_settings.name = src.colorspace_settings.name
        img.pixels.foreach_set(px.ravel())
        set_format(scene.render.image_settings, fmt)
        img.save_render(dst, scene=scene)
    finally:
        bpy.data.images.remove(src)
        if img is not None:
            bpy.data.images.remove(img)
    if not os.path.isfile(dst):
        raise RuntimeError("could not save the filtered image %s" % dst)


def _remove(path):
    try:
        os.remove(path)
    except OSError:
        pass


def run_script(prog, args, parse, run, bad_input=(UsageError,), before_run=None):
    """A batch script's exit code, as the CLI's: 0, EXIT_BAD_INPUT with one
    line naming the problem in the user's options, EXIT_FAILURE with one line
    for anything inside Blender."""
    try:
        a = parse(args)
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    except bad_input as exc:
        print("%s: error: %s" % (prog, exc), file=sys.stderr, flush=True)
        return EXIT_BAD_INPUT
    if before_run is not None:
        before_run()
    try:
        return run(a)
    except bad_input as exc:
        print("%s: error: %s" % (prog, exc), file=sys.stderr, flush=True)
        return EXIT_BAD_INPUT
    except Exception as exc:  # anything inside Blender: one line, code 1
        print("%s: error: %s: %s" % (prog, type(exc).__name__, exc), file=sys.stderr, flush=True)
        return EXIT_FAILURE


def main(argv=None):
    return run_script(PROG, script_args(sys.argv if argv is None else argv), parse_args, run,
                      before_run=_ensure_package_importable)


if __name__ == "__main__":
    code = main()
    if code:
        sys.exit(code)
