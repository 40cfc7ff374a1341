"""What constraint curves cost in regularity (docs/DESIGN.md#constraint-curves): a model remeshed
with the borders of a UV-like island layout as constraint_edges, against the same runs without.

    /usr/bin/python3.11 bench/constraint_cost.py [--model ../shared/models/cow.off]
        [--seeds 1,2,3,4] [--target N] [--islands 30]

Layouts (islands are sets of the input's faces; their borders become the constraint edges):
  planes  the model cut by the planes through its bounding-box centre across its two longest
          axes: 4 islands, the few-island case (a box projection's seams)
  patches N islands grown from faces spread by farthest-point sampling, each face joining the
          nearest seed over the face graph: a patchwork like Smart UV Project's
One line per layout, means over the seeds: islands, constraint edges, irregular vertices %,
min angle (worst seed), mean min angle, two-sided Hausdorff over the bbox diagonal (x 1e-3),
and the faces whose corners read two islands in the map (0 when every face lies in one).
"""
import argparse
import heapq
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build" / "python"))
import esr_native  # noqa: E402
from subdivide_off import read_off  # noqa: E402  (bench/ is the script's folder)


def face_adjacency(f):
    """Pairs of faces sharing an edge, with that edge's vertex pair."""
    edges = {}
    for t, tri in enumerate(f):
        for k in range(3):
            a, b = sorted((int(tri[k]), int(tri[(k + 1) % 3])))
            edges.setdefault((a, b), []).append(t)
    return [(faces[0], faces[1], pair) for pair, faces in edges.items() if len(faces) == 2]


def plane_labels(v, f):
    centroids = v[f].mean(axis=1)
    centre = (v.max(0) + v.min(0)) / 2
    axes = np.argsort(v.max(0) - v.min(0))[::-1][:2]
    return (centroids[:, axes[0]] > centre[axes[0]]).astype(int) + 2 * (centroids[:, axes[1]] > centre[axes[1]])


def patch_labels(v, f, count):
    centroids = v[f].mean(axis=1)
    seeds = [0]
    nearest = np.linalg.norm(centroids - centroids[0], axis=1)
    for _ in range(count - 1):
        seeds.append(int(nearest.argmax()))
        nearest = np.minimum(nearest, np.linalg.norm(centroids - centroids[seeds[-1]], axis=1))
    neighbours = [[] for _ in f]
    for a, b, _ in face_adjacency(f):
        step = float(np.linalg.norm(centroids[a] - centroids[b]))
        neighbours[a].append((b, step))
        neighbours[b].append((a, step))
    label = np.full(len(f), -1)
    distance = np.full(len(f), np.inf)
    queue = [(0.0, s, i) for i, s in enumerate(seeds)]
    for _, s, i in queue:
        distance[s] = 0.0
    heapq.heapify(queue)
    while queue:  # Dijkstra over the face graph: each face is settled once
        d, t, i = heapq.heappop(queue)
        if label[t] >= 0:
            continue
        label[t] = i
        for u, step in neighbours[t]:
            if label[u] < 0 and d + step < distance[u]:
                distance[u] = d + step
                heapq.heappush(queue, (d + step, u, i))
    return label


def borders(f, label):
    return np.array([pair for a, b, pair in face_adjacency(f) if label[a] != label[b]], dtype=np.int64).reshape(-1, 2)


def island_count(f, label):
    """Connected islands: faces joined across edges of equal labels."""
    parent = list(range(len(f)))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x
    for a, b, _ in face_adjacency(f):
        if label[a] == label[b]:
            parent[find(a)] = find(b)
    return len({find(t) for t in range(len(f))})


def run(v, f, target, seed, constraints, label):
    options = esr_native.RemeshOptions()
    options.target_vertex_count = target
    options.random_seed = seed
    out = esr_native.remesh(v, f, options=options, constraint_edges=constraints)
    quality = esr_native.mesh_stats(out["vertices"], out["faces"])
    distance = esr_native.mesh_stats(v, f, out["vertices"], out["faces"])["distance"]
    corner_labels = label[out["corner_face"]]
    mixed = int(np.count_nonzero((corner_labels != corner_labels[:, :1]).any(axis=1)
                                 | (corner_labels[:, 0] != label[out["face_source"]])))
    return (quality["irregular_percent"], quality["min_angle_deg"], quality["mean_min_angle_deg"],
            distance["hausdorff_over_bbox_diag"] * 1e3, mixed)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--model", default=str(ROOT.parent / "shared" / "models" / "cow.off"))
    parser.add_argument("--seeds", default="1,2,3,4")
    parser.add_argument("--target", type=int, default=0, help="target vertices (default: the model's own)")
    parser.add_argument("--islands", type=int, default=30)
    args = parser.parse_args()
    v, f = read_off(args.model)
    target = args.target or len(v)
    seeds = [int(s) for s in args.seeds.split(",")]
    layouts = [("none", np.zeros(len(f), dtype=int)), ("planes", plane_labels(v, f)),
               ("patches", patch_labels(v, f, args.islands))]
    print(f"{pathlib.Path(args.model).stem}, {target} vertices, seeds {args.seeds}")
    print(f"{'layout':8} {'islands':>7} {'edges':>6} {'irreg %':>8} {'min ang':>8} {'mean min':>8} "
          f"{'H x1e3':>7} {'mixed':>5}")
    for name, label in layouts:
        constraints = borders(f, label)
        rows = np.array([run(v, f, target, s, constraints if len(constraints) else None, label) for s in seeds])
        print(f"{name:8} {island_count(f, label):7d} {len(constraints):6d} {rows[:, 0].mean():8.2f} "
              f"{rows[:, 1].min():8.2f} {rows[:, 2].mean():8.2f} {rows[:, 3].mean():7.2f} {int(rows[:, 4].sum()):5d}",
              flush=True)


if __name__ == "__main__":
    main()
