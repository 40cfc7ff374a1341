"""The X server's screen as pixels, and pixels as PNG files; plain Python and numpy, no bpy.

    rgb = capture()                  # (height, width, 3) uint8, rows from the top, via xwd
    write_png("shot.png", rgb[y0:y1, x0:x1])

`capture` reads `xwd -root` (x11-apps), which shows what the X server shows: under Xvfb with
Mesa's software OpenGL, Blender's window as drawn. It touches nothing in Blender, so a test can
look at the window without adding images to the scene being tested. `write_png` writes 8-bit
RGB rows unfiltered at zlib's best level (on three pictures of Blender's window that beat the
"Up" filter by 11-13 % and "Sub" by 6-9 %); with `bits` < 8 it keeps that many high bits of
each channel, repeated into the low ones (so that white stays white), and says so in an sBIT
chunk.
"""
import struct
import subprocess
import zlib

import numpy as np

CAPTURE_TIMEOUT_S = 30
XWD_HEADER_FIELDS = 25  # CARD32s of XWDFileHeader (X11/XWDFile.h)
ZPIXMAP = 2
LSB_FIRST = 0


def capture(display=None):
    """The whole screen of `display` (default: $DISPLAY) as (h, w, 3) uint8 RGB."""
    command = ["xwd", "-root", "-silent"]
    if display:
        command += ["-display", display]
    data = subprocess.run(command, check=True, stdout=subprocess.PIPE,
                          timeout=CAPTURE_TIMEOUT_S).stdout
    return parse_xwd(data)


def parse_xwd(data):
    """(h, w, 3) uint8 RGB of an XWD file holding a 24- or 32-bit ZPixmap."""
    if len(data) < 4 * XWD_HEADER_FIELDS:
        raise ValueError(f"xwd: {len(data)} bytes is shorter than an XWD header")
    header = struct.unpack(f">{XWD_HEADER_FIELDS}I", data[:4 * XWD_HEADER_FIELDS])
    (header_size, _version, pixmap_format, _depth, width, height, _xoffset, byte_order,
     _unit, _bit_order, _pad, bits_per_pixel, bytes_per_line, _visual, red_mask, green_mask,
     blue_mask, _bits_per_rgb, _entries, ncolors) = header[:20]
    if pixmap_format != ZPIXMAP or bits_per_pixel != 32:
        raise ValueError(f"xwd: format {pixmap_format} at {bits_per_pixel} bits per pixel; "
                         "expected a 32-bit ZPixmap (a 24-bit X screen)")
    start = header_size + 12 * ncolors  # the colormap (XWDColor, 12 bytes each) follows
    end = start + height * bytes_per_line
    if len(data) < end:
        raise ValueError(f"xwd: {len(data)} bytes, the {width}x{height} image needs {end}")
    rows = np.frombuffer(data[start:end], dtype=np.uint8).reshape(height, bytes_per_line)
    pixels = rows[:, :4 * width].copy().view("<u4" if byte_order == LSB_FIRST else ">u4")
    rgb = np.empty((height, width, 3), dtype=np.uint8)
    for channel, mask in enumerate((red_mask, green_mask, blue_mask)):
        shift = (mask & -mask).bit_length() - 1
        rgb[..., channel] = (pixels >> np.uint32(shift)) & np.uint32(mask >> shift)
    return rgb


def _chunk(kind, payload):
    return (struct.pack(">I", len(payload)) + kind + payload
            + struct.pack(">I", zlib.crc32(kind + payload) & 0xFFFFFFFF))


def reduced(rgb, bits):
    """`rgb` with `bits` significant bits per channel, the high bits repeated below them."""
    if not 1 <= bits <= 8:
        raise ValueError(f"bits must be in [1, 8], got {bits}")
    high = rgb >> (8 - bits)
    out = np.zeros_like(rgb)
    for shift in range(8 - bits, -bits, -bits):  # at most 8 passes: bits >= 1
        out |= (high << shift) if shift >= 0 else (high >> -shift)
    return out


def png_bytes(rgb, bits=8):
    """An RGB PNG of `rgb` (h, w, 3) uint8, at `bits` significant bits per channel."""
    rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or 0 in rgb.shape:
        raise ValueError(f"expected a non-empty (h, w, 3) image, got shape {rgb.shape}")
    height, width, _ = rgb.shape
    if bits < 8:
        rgb = reduced(rgb, bits)
    rows = np.hstack([np.zeros((height, 1), dtype=np.uint8), rgb.reshape(height, 3 * width)])
    significant = _chunk(b"sBIT", bytes([bits] * 3)) if bits < 8 else b""
    return (b"\x89PNG\r\n\x1a\n"
            + _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + significant
            + _chunk(b"IDAT", zlib.compress(rows.tobytes(), 9))
            + _chunk(b"IEND", b""))


def write_png(path, rgb, bits=8):
    with open(path, "wb") as out:
        out.write(png_bytes(rgb, bits))
