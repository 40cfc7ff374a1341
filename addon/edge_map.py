# SPDX-License-Identifier: GPL-3.0-or-later
"""Which input edges each output edge runs along, for carrying EDGE attributes (seams, sharp
edges, creases, bevel weights) by the core's map.

An output edge runs along an input edge when both ends' tracked points lie on it. On a marked
curve (a chain of sharp or seam edges), the remesher places its own vertices anywhere along the
chain (the paper's Section 2.1: feature vertices slide along their feature curve), so an output
edge usually spans several input edges, its ends on two of them. Such an output edge takes the
marks when its ends are joined by marked input edges no longer than CHAIN_STRETCH times the
edge itself: the chain it follows, and not two curves it cuts across (at a corner the path
turns and is longer than the chord by sqrt(2) and more). docs/DESIGN.md#carrying-attributes
"""
import heapq
from dataclasses import dataclass

import numpy as np

# A tracked point whose barycentric coordinate is at most this lies on the opposite edge of its
# triangle (the core puts points on constraint and feature curves on the input's edges; this
# is the rounding of its barycentric coordinates, not a geometric distance).
ON_EDGE_BARYCENTRIC = 1e-7
# An output edge follows a marked chain when the chain between its ends is at most this much
# longer than the edge: a chord of a curve bending by 60 degrees between its ends is 1.05
# times shorter; across a corner of 90 degrees the path is 1.41 times longer.
CHAIN_STRETCH = 1.2
# Input vertices a chain search visits at most, per output edge.
CHAIN_SEARCH_LIMIT = 256


@dataclass
class EdgeMap:
    lo: np.ndarray          # per output vertex: (u, u) at input vertex u, (u, w) on edge u-w,
    hi: np.ndarray          # (-1, -1) inside a triangle
    points: np.ndarray      # (n, 3) the tracked points on the flat input
    output_edges: np.ndarray  # (e_out, 2)
    direct: np.ndarray      # (e_out,) the input edge holding both ends, or -1
    input_edges: np.ndarray  # (e, 2) sorted vertex pairs, in the input's edge order
    positions: np.ndarray   # (n_in, 3) input positions


def _supports(triangle_vertices, result):
    corners = triangle_vertices[np.asarray(result["vertex_face"], dtype=np.int64)]
    on = np.asarray(result["vertex_barycentric"], dtype=np.float64) > ON_EDGE_BARYCENTRIC
    first = np.where(on[:, 0], corners[:, 0], np.where(on[:, 1], corners[:, 1], corners[:, 2]))
    last = np.where(on[:, 2], corners[:, 2], np.where(on[:, 1], corners[:, 1], corners[:, 0]))
    lo, hi = np.minimum(first, last), np.maximum(first, last)
    inside = on.sum(axis=1) == 3
    lo[inside], hi[inside] = -1, -1
    return lo, hi


def _edge_index(input_edges, lo, hi):
    """Index in `input_edges` of each pair (lo, hi), or -1 (also where lo < 0)."""
    found = np.full(len(lo), -1, dtype=np.int64)
    if len(input_edges) == 0 or len(lo) == 0:
        return found
    n = int(max(input_edges.max(), hi.max())) + 1
    keys = input_edges[:, 0] * n + input_edges[:, 1]
    order = np.argsort(keys)
    wanted = lo * n + hi
    at = np.clip(np.searchsorted(keys[order], wanted), 0, len(keys) - 1)
    hit = (lo >= 0) & (lo != hi) & (keys[order][at] == wanted)
    found[hit] = order[at[hit]]
    return found


def build(triangle_vertices, edges, positions, result, output_edges):
    """The EdgeMap of a result: `triangle_vertices` (m, 3) the input triangles, `edges` (e, 2)
    the input mesh's edges, `positions` (n_in, 3), `output_edges` (e_out, 2)."""
    lo, hi = _supports(triangle_vertices, result)
    corners = triangle_vertices[np.asarray(result["vertex_face"], dtype=np.int64)]
    weights = np.asarray(result["vertex_barycentric"], dtype=np.float64)
    points = np.einsum("pk,pkc->pc", weights, np.asarray(positions)[corners])
    a, b = np.asarray(output_edges, dtype=np.int64).reshape(-1, 2).T
    a_vertex, b_vertex = (lo[a] == hi[a]) & (lo[a] >= 0), (lo[b] == hi[b]) & (lo[b] >= 0)
    a_edge, b_edge = lo[a] != hi[a], lo[b] != hi[b]
    pair_lo = np.full(len(a), -1, dtype=np.int64)
    pair_hi = np.full(len(a), -1, dtype=np.int64)
    same = a_edge & b_edge & (lo[a] == lo[b]) & (hi[a] == hi[b])      # on one input edge
    a_end = a_edge & b_vertex & ((lo[b] == lo[a]) | (lo[b] == hi[a]))  # b at an end of a's
    b_end = b_edge & a_vertex & ((lo[a] == lo[b]) | (lo[a] == hi[b]))  # a at an end of b's
    ends = a_vertex & b_vertex & (lo[a] != lo[b])                      # at both ends
    for mask, p, q in ((same | a_end, lo[a], hi[a]), (b_end, lo[b], hi[b]),
                       (ends, np.minimum(lo[a], lo[b]), np.maximum(lo[a], lo[b]))):
        pair_lo[mask], pair_hi[mask] = p[mask], q[mask]
    input_edges = np.sort(np.asarray(edges, dtype=np.int64).reshape(-1, 2), axis=1)
    return EdgeMap(lo=lo, hi=hi, points=points, output_edges=np.column_stack([a, b]),
                   direct=_edge_index(input_edges, pair_lo, pair_hi), input_edges=input_edges,
                   positions=np.asarray(positions, dtype=np.float64))


def _starts(edge_map, vertex, marked_index, graph):
    """{input vertex: distance along the chain from `vertex`'s tracked point} and the marked
    edge under the point (-1 at a vertex), or None when the point is not on a marked chain."""
    lo, hi = int(edge_map.lo[vertex]), int(edge_map.hi[vertex])
    point = edge_map.points[vertex]
    if lo < 0:
        return None
    if lo == hi:
        return ({lo: 0.0}, -1) if lo in graph else None
    edge = marked_index.get((lo, hi))
    if edge is None:
        return None
    return ({lo: float(np.linalg.norm(point - edge_map.positions[lo])),
             hi: float(np.linalg.norm(point - edge_map.positions[hi]))}, edge)


def _chain_edge(edge_map, a, b, marked_index, graph):
    """The first marked input edge of a chain joining output vertices a and b no longer than
    CHAIN_STRETCH times their distance, or -1."""
    start, end = _starts(edge_map, a, marked_index, graph), _starts(edge_map, b, marked_index,
                                                                      graph)
    if start is None or end is None:
        return -1
    budget = CHAIN_STRETCH * float(np.linalg.norm(edge_map.points[a] - edge_map.points[b]))
    (sources, first_edge), (targets, _) = start, end
    heap = [(d, v, first_edge) for v, d in sources.items()]
    heapq.heapify(heap)
    settled = {}
    while heap and len(settled) < CHAIN_SEARCH_LIMIT:
        distance, vertex, first = heapq.heappop(heap)
        if distance > budget:
            break
        if vertex in settled:
            continue
        settled[vertex] = first
        if vertex in targets and distance + targets[vertex] <= budget:
            return first
        for neighbour, edge, length in graph.get(vertex, ()):
            if neighbour not in settled:
                heapq.heappush(heap, (distance + length, neighbour, edge if first < 0 else first))
    return -1


def carried(edge_map, values, default=0):
    """Per output edge: the value of the input edge it runs along, or of the first marked edge
    of the marked chain it follows (marked: a value other than `default`), else `default`."""
    values = np.asarray(values)
    out = np.full((len(edge_map.direct),) + values.shape[1:], default, dtype=values.dtype)
    hit = edge_map.direct >= 0
    out[hit] = values[edge_map.direct[hit]]
    marked = (values != default).reshape(len(values), -1).any(axis=1)
    if not marked.any():
        return out
    marked_edges = np.flatnonzero(marked)
    pairs = edge_map.input_edges[marked_edges]
    lengths = np.linalg.norm(edge_map.positions[pairs[:, 0]] - edge_map.positions[pairs[:, 1]],
                             axis=1)
    graph, marked_index = {}, {}
    for edge, (u, w), length in zip(marked_edges.tolist(), pairs.tolist(), lengths.tolist()):
        graph.setdefault(u, []).append((w, edge, length))
        graph.setdefault(w, []).append((u, edge, length))
        marked_index[(u, w)] = edge
    on_curve = edge_map.lo >= 0
    a, b = edge_map.output_edges.T
    for index in np.flatnonzero(~hit & on_curve[a] & on_curve[b]).tolist():
        edge = _chain_edge(edge_map, int(a[index]), int(b[index]), marked_index, graph)
        if edge >= 0:
            out[index] = values[edge]
    return out
