# SPDX-License-Identifier: GPL-3.0-or-later
"""The input edges the remesher must keep as constraint curves so that attributes carry
without smearing: UV island borders of every UV map, jumps of corner colors, edges marked as
seams, and borders between materials.

An output face that crossed such an edge would interpolate across a jump: half of it in one UV
island and half in another. Sent as `constraint_edges`, they become curves that no output face
crosses (docs/DESIGN.md#carrying-attributes), so each output face lies in one island and one
material. Numpy only: it works on attribute_transfer.SourceAttributes.
"""
import numpy as np

from .attribute_transfer import ATTRIBUTE_TYPES

# Two corners of one vertex hold the same UV or color when they differ by at most this: UVs
# of one island are stored equal at a shared vertex, so this only absorbs float32 rounding.
SAME_CORNER_VALUE = 1e-6


def _edge_uses(source):
    """The interior edges of the loop triangles (those used by exactly two), each as the two
    uses' corners: (pairs (e, 2) sorted vertex pairs, corners (e, 2 uses, 2 ends) loop indices
    of the lower and the higher vertex in each use, triangles (e, 2))."""
    tris = np.asarray(source.triangle_vertices, dtype=np.int64)
    loops = np.asarray(source.triangle_loops, dtype=np.int64)
    empty = np.empty((0, 2), dtype=np.int64)
    if len(tris) == 0:
        return empty, np.empty((0, 2, 2), dtype=np.int64), empty
    a, b = tris.ravel(), tris[:, [1, 2, 0]].ravel()
    la, lb = loops.ravel(), loops[:, [1, 2, 0]].ravel()
    triangle = np.repeat(np.arange(len(tris)), 3)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    lo_loop, hi_loop = np.where(a < b, la, lb), np.where(a < b, lb, la)
    n = int(hi.max()) + 1
    keys = lo * n + hi
    order = np.argsort(keys, kind="stable")
    keys = keys[order]
    _, start, count = np.unique(keys, return_index=True, return_counts=True)
    first = order[start[count == 2]]
    second = order[start[count == 2] + 1]
    pairs = np.column_stack([lo[first], hi[first]])
    corners = np.stack([np.column_stack([lo_loop[first], hi_loop[first]]),
                        np.column_stack([lo_loop[second], hi_loop[second]])], axis=1)
    return pairs, corners, np.column_stack([triangle[first], triangle[second]])


def _corner_jump(values, corners):
    """(e,) whether a corner attribute differs between the two uses of an edge at either end."""
    v = np.asarray(values, dtype=np.float64).reshape(len(values), -1)
    difference = np.abs(v[corners[:, 0]] - v[corners[:, 1]])  # (e, 2 ends, components)
    return (difference > SAME_CORNER_VALUE).any(axis=(1, 2))


def constraint_edges(source):
    """(k, 2) int64 sorted pairs of input vertices: the edges across which a UV map or a corner
    color jumps, the edges marked as seams and the borders between materials."""
    pairs, corners, triangles = _edge_uses(source)
    border = np.zeros(len(pairs), dtype=bool)
    for values in source.uv_values:
        border |= _corner_jump(values, corners)
    for layer in source.layers:
        if layer.domain == 'CORNER' and ATTRIBUTE_TYPES[layer.data_type][0] == "color":
            border |= _corner_jump(layer.values, corners)
    if source.material_index is not None and len(source.material_index):
        material = source.material_index[source.triangle_polygon[triangles]]
        border |= material[:, 0] != material[:, 1]
    seams = source.edge_flags.get("use_seam")
    if seams is not None and seams.any():
        marked = np.sort(np.asarray(source.edges, dtype=np.int64)[seams], axis=1)
        n = int(max(pairs.max(initial=0), marked.max(initial=0))) + 1
        border |= np.isin(pairs[:, 0] * n + pairs[:, 1], marked[:, 0] * n + marked[:, 1])
    return pairs[border]
