"""A drawn figure's pixels written as a PNG file: rows unfiltered, deflated at level 1.

PIL's PNG writer chooses a filter for every row, which costs as much as the deflating
itself, whatever the compression level. A figure's large flat areas compress well without
a filter, and level 1 is zlib's quickest. The image is written as RGBA, as the canvas holds
it (each row copied whole; dropping a constant alpha would cost more than it deflates), and
the file records the figure's DPI as its pixel density.
"""

import struct
import zlib

import numpy as np

__all__ = ["write_png"]

SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: zlib's quickest compression level.
LEVEL = 1


def write_png(file, rgba, dpi):
    """Write the image ``rgba`` to the open binary ``file`` as PNG.

    Parameters
    ----------
    file : file object
        Opened for binary writing.
    rgba : array_like of uint8, shape (height, width, 4)
        The pixels, top row first, with straight (not premultiplied) alpha: what
        ``FigureCanvasAgg.buffer_rgba()`` holds.
    dpi : float
        The pixel density the file records (pixels per inch).
    """
    rgba = np.asarray(rgba)
    if rgba.dtype != np.uint8 or rgba.ndim != 3 or rgba.shape[2] != 4 or 0 in rgba.shape:
        raise ValueError(f"write_png needs a non-empty (height, width, 4) uint8 image, got "
                         f"shape {rgba.shape} of {rgba.dtype}")
    if not (np.isfinite(dpi) and dpi > 0):
        raise ValueError(f"dpi must be a positive number, got {dpi!r}")
    height, width, _ = rgba.shape
    rows = np.empty((height, 1 + 4 * width), np.uint8)
    rows[:, 0] = 0  # each row's filter: none
    rows[:, 1:] = rgba.reshape(height, 4 * width)
    per_metre = round(dpi / 0.0254)
    file.write(SIGNATURE)
    for kind, body in (
            (b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)),
            (b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)),
            (b"IDAT", zlib.compress(rows, LEVEL)),
            (b"IEND", b"")):
        file.write(struct.pack(">I", len(body)) + kind)
        file.write(body)
        file.write(struct.pack(">I", zlib.crc32(body, zlib.crc32(kind))))
