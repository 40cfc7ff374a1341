"""scripts/screen_capture.py: the X screen read from xwd's output, and PNG files written from
pixels, read back by Blender's own image loader (an independent decoder)."""
import struct

import bpy
import numpy as np
import pytest

import source_files

capture = source_files.load("esr_screen_capture", "scripts/screen_capture.py")


def _image(height=37, width=53, seed=5):
    """Noise beside flat runs and repeated rows: what every PNG filter path meets."""
    rgb = np.random.default_rng(seed).integers(0, 256, (height, width, 3), dtype=np.uint8)
    rgb[height // 7:height // 2, width // 5:3 * width // 4] = (40, 40, 40)
    rgb[-1] = rgb[-2]
    return rgb


def test_png_round_trips_through_blenders_loader(tmp_path):
    rgb = _image()
    path = tmp_path / "shot.png"
    capture.write_png(path, rgb)
    image = bpy.data.images.load(str(path))
    try:
        width, height = image.size
        pixels = np.empty(width * height * 4, dtype=np.float32)
        image.pixels.foreach_get(pixels)
    finally:
        bpy.data.images.remove(image)
    assert (width, height) == (53, 37)
    back = np.round(pixels.reshape(height, width, 4)[::-1, :, :3] * 255).astype(np.uint8)
    assert np.array_equal(back, rgb)  # Blender's rows go from the bottom


def test_fewer_bits_keep_black_and_white_and_are_marked(tmp_path):
    rgb = _image()
    rgb[0, :3] = [(0, 0, 0), (255, 255, 255), (128, 64, 3)]
    six = capture.reduced(rgb, 6)
    assert six[0, :3].tolist() == [[0, 0, 0], [255, 255, 255], [130, 65, 0]]
    assert np.abs(six.astype(int) - rgb).max() < 4 and np.all(six % 4 == six // 64)
    data = capture.png_bytes(rgb, bits=6)
    assert b"sBIT\x06\x06\x06" in data and b"sBIT" not in capture.png_bytes(rgb)


def test_png_refuses_what_is_not_an_rgb_image():
    with pytest.raises(ValueError, match=r"expected a non-empty \(h, w, 3\) image"):
        capture.png_bytes(np.zeros((4, 4), dtype=np.uint8))


def _xwd(rgb, byte_order, bits_per_pixel=32, name=b"root\0", pad_bytes=8):
    """An XWD file of `rgb` as xwd writes a 24-bit TrueColor screen (rows padded)."""
    height, width, _ = rgb.shape
    bytes_per_line = width * 4 + pad_bytes
    header_size = 100 + len(name)
    fields = [header_size, 7, 2, 24, width, height, 0, byte_order, 32, byte_order, 32,
              bits_per_pixel, bytes_per_line, 4, 0xFF0000, 0x00FF00, 0x0000FF, 8, 256, 0,
              width, height, 0, 0, 0]
    value = (rgb[..., 0].astype(np.uint32) << 16) | (rgb[..., 1].astype(np.uint32) << 8) \
        | rgb[..., 2].astype(np.uint32)
    rows = np.zeros((height, bytes_per_line), dtype=np.uint8)
    rows[:, :4 * width] = value.astype("<u4" if byte_order == 0 else ">u4").view(np.uint8) \
        .reshape(height, 4 * width)
    return struct.pack(">25I", *fields) + name + rows.tobytes()


@pytest.mark.parametrize("byte_order", [0, 1], ids=["LSBFirst", "MSBFirst"])
def test_xwd_pixels_are_read_in_either_byte_order(byte_order):
    rgb = _image(9, 7)
    assert np.array_equal(capture.parse_xwd(_xwd(rgb, byte_order)), rgb)


def test_xwd_other_than_32_bit_pixels_is_refused():
    with pytest.raises(ValueError, match="expected a 32-bit ZPixmap"):
        capture.parse_xwd(_xwd(_image(3, 3), 0, bits_per_pixel=16))
    with pytest.raises(ValueError, match="shorter than an XWD header"):
        capture.parse_xwd(b"\0" * 10)
