#!/usr/bin/env python3
"""Convert an X window dump (``xwd -root``, TrueColor ZPixmap of 24 or 32 bits per pixel) to PNG,
optionally cropped.

Debian's Pillow has no XWD reader and ImageMagick is a large dependency for one screenshot, so this
reads the format itself: a header of 25 big-endian CARD32 fields, the window name, the colour map
(12 bytes per entry), then the pixel rows.

Usage: xwd_to_png.py IN.xwd OUT.png [X Y W H]
"""
import struct
import sys

import numpy as np
from PIL import Image


def read_xwd(path: str) -> np.ndarray:
    """(H, W, 3) uint8 RGB of the dump at ``path``; ValueError for a layout this reader does not know."""
    data = open(path, "rb").read()
    (header_size, version, fmt, depth, width, height, _xoff, byte_order, _unit, _bit_order, _pad,
     bits_per_pixel, bytes_per_line, visual_class, red_mask, green_mask, blue_mask, _bits_rgb, _cmap_entries,
     ncolors, *_rest) = struct.unpack(">25I", data[:100])
    bpp = bits_per_pixel // 8            # xwd packs depth-24 dumps in 3 bytes per pixel, rows padded
    if version != 7 or fmt != 2 or bits_per_pixel not in (24, 32) or bytes_per_line < bpp * width \
            or visual_class not in (4, 5):
        raise ValueError(f"unsupported XWD layout: version {version}, format {fmt}, {bits_per_pixel} bpp, "
                         f"visual class {visual_class}")
    start = header_size + 12 * ncolors
    rows = np.frombuffer(data[start:start + bytes_per_line * height], dtype=np.uint8).reshape(height, bytes_per_line)
    px = rows[:, :bpp * width].reshape(height, width, bpp).astype(np.uint32)
    if byte_order == 1:                 # MSBFirst
        px = px[..., ::-1]
    value = np.zeros((height, width), np.uint32)
    for k in range(bpp):
        value |= px[..., k] << (8 * k)

    def channel(mask: int) -> np.ndarray:
        shift = (mask & -mask).bit_length() - 1
        return ((value & mask) >> shift).astype(np.uint8)
    return np.dstack([channel(red_mask), channel(green_mask), channel(blue_mask)])


def main(argv) -> int:
    if len(argv) not in (2, 6):
        print(__doc__, file=sys.stderr)
        return 2
    img = read_xwd(argv[0])
    if len(argv) == 6:
        x, y, w, h = (int(v) for v in argv[2:])
        img = img[y:y + h, x:x + w]
    Image.fromarray(img).save(argv[1], optimize=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
