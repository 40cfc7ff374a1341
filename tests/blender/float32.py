"""Comparisons of values Blender stores as float32 (positions, matrices, float properties).

A matrix_world assigned from a copy comes back recomposed from location, rotation and scale:
equal only to a few float32 ulps of its largest entry, so entries near zero differ by ~1e-8
absolutely and np.allclose's default atol (1e-8) fails on them.
"""
import numpy as np

EPS = float(np.finfo(np.float32).eps)  # 1.19e-7
ULPS = 8                               # rounding of a few float32 operations


def assert_close(actual, expected, ulps=ULPS):
    """`actual` equals `expected` within `ulps` float32 ulps of the largest entry of either."""
    a = np.asarray(actual, dtype=np.float64)
    b = np.asarray(expected, dtype=np.float64)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(1.0, float(np.abs(a).max(initial=0.0)), float(np.abs(b).max(initial=0.0)))
    tolerance = ulps * EPS * scale
    worst = float(np.abs(a - b).max(initial=0.0))
    assert worst <= tolerance, f"differ by {worst:.3g} > {tolerance:.3g}:\n{a}\n{b}"
