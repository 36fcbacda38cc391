#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The `pencilvox` that tests/docs/test_docs_commands.py puts in front of
the real CLI (PENCILVOX_REAL_CLI): on PATH as `pencilvox` and as $PENCILVOX
for the example scripts. Everything but `render` passes through unchanged.
`render` gets 2 samples and a small resolution of the asked aspect (64 px
wide); when the command asked for a resolution and the output is not a
layered EXR, the small image is then scaled up to it, so that what a script
does next with the image (crops, side by side) still fits."""
import os
import subprocess
import sys

SAMPLES = "2"
WIDTH = 64


def small(resolution):
    w, _, h = resolution.partition("x")
    w = int(w)
    h = int(h) if h else None
    return "%dx%d" % (WIDTH, max(1, round(WIDTH * h / w))) if h else str(WIDTH), (w, h)


def main(argv):
    real = os.environ["PENCILVOX_REAL_CLI"]
    if "render" not in argv:
        os.execv(real, [real, *argv])
    args, asked, output, layers = list(argv), None, None, "--layers" in argv
    for i, a in enumerate(args):
        if a == "--samples":
            args[i + 1] = SAMPLES
        elif a == "--resolution":
            args[i + 1], asked = small(args[i + 1])
        elif a in ("-o", "--output"):
            output = args[i + 1]
    if "--samples" not in args:
        args += ["--samples", SAMPLES]
    if "--resolution" not in args:
        args += ["--resolution", "%dx%d" % (WIDTH, WIDTH * 3 // 4)]
    code = subprocess.call([real, *args])
    if code == 0 and asked and asked[1] and output and not (layers and output.endswith(".exr")):
        import numpy as np
        import OpenImageIO as oiio
        buf = oiio.ImageBuf(output)
        spec = buf.spec()
        big = oiio.ImageBuf(oiio.ImageSpec(asked[0], asked[1], spec.nchannels, oiio.FLOAT))
        oiio.ImageBufAlgo.resize(big, buf)
        pixels = big.get_pixels(oiio.FLOAT)
        out = oiio.ImageBuf(oiio.ImageSpec(asked[0], asked[1], spec.nchannels, spec.format))
        out.set_pixels(oiio.ROI(), np.ascontiguousarray(pixels))
        if not out.write(output):
            sys.exit("pencilvox_small: %s: %s" % (output, out.geterror()))
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
