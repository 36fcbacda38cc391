#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Puts images of one size side by side with a thin white gap (OIIO)."""
import argparse

import numpy as np
import OpenImageIO as oiio


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("images", nargs="+")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--gap", type=int, default=8)
    ap.add_argument("--crop", help="x,y,w,h: the same region of each image (pixels, scanline 0 at the top)")
    ap.add_argument("--scale", type=int, default=1, help="enlarge each pixel to scale x scale")
    args = ap.parse_args()
    pixels = []
    for path in args.images:
        buf = oiio.ImageBuf(path)
        if buf.has_error:
            raise SystemExit("%s: %s" % (path, buf.geterror()))
        p = buf.get_pixels(oiio.FLOAT)[:, :, :3]
        if args.crop:
            x, y, w, h = (int(v) for v in args.crop.split(","))
            p = p[y:y + h, x:x + w]
        pixels.append(np.repeat(np.repeat(p, args.scale, 0), args.scale, 1))
    if len({p.shape for p in pixels}) != 1:
        raise SystemExit("images differ in size: %s" % [p.shape for p in pixels])
    gap = np.ones((pixels[0].shape[0], args.gap, 3), dtype=np.float32)
    row = [pixels[0]]
    for p in pixels[1:]:
        row += [gap, p]
    image = np.concatenate(row, axis=1)
    out = oiio.ImageBuf(oiio.ImageSpec(image.shape[1], image.shape[0], 3, oiio.UINT8))
    out.set_pixels(oiio.ROI(), image)
    if not out.write(args.output):
        raise SystemExit("%s: %s" % (args.output, out.geterror()))


if __name__ == "__main__":
    main()
