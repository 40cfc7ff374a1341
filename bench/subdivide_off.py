#!/usr/bin/python3
"""Midpoint subdivision of an OFF triangle mesh (every face into four), for large-input runs.

    /usr/bin/python3 bench/subdivide_off.py IN.off OUT.off [--times 2]

The feline subdivided twice has 797,854 vertices and 1,595,712 faces (README, "a million faces").
"""

import argparse

import numpy as np


def read_off(path):
    tokens = [t for line in open(path) for t in line.split("#", 1)[0].split()]
    start = 1 if tokens[0] == "OFF" else 0
    nv, nf = int(tokens[start]), int(tokens[start + 1])
    at = start + 3
    points = np.array(tokens[at:at + 3 * nv], dtype=float).reshape(nv, 3)
    at += 3 * nv
    faces = np.array(tokens[at:at + 4 * nf], dtype=np.int64).reshape(nf, 4)
    if (faces[:, 0] != 3).any():
        raise SystemExit(f"{path}: only triangle meshes")
    return points, faces[:, 1:]


def subdivide(points, faces):
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    mid = len(points) + inverse.reshape(3, -1).T  # midpoints of edges (0,1), (1,2), (2,0)
    new_points = np.concatenate([points, 0.5 * (points[unique[:, 0]] + points[unique[:, 1]])])
    a, b, c = faces.T
    ab, bc, ca = mid.T
    new_faces = np.concatenate([np.stack(t, axis=1) for t in
                                ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return new_points, new_faces


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--times", type=int, default=2)
    args = parser.parse_args()
    points, faces = read_off(args.input)
    for _ in range(args.times):
        points, faces = subdivide(points, faces)
    with open(args.output, "w") as out:
        out.write(f"OFF\n{len(points)} {len(faces)} 0\n")
        np.savetxt(out, points, fmt="%.17g")
        np.savetxt(out, np.hstack([np.full((len(faces), 1), 3), faces]), fmt="%d")
    print(f"{args.output}: {len(points)} vertices, {len(faces)} faces")


if __name__ == "__main__":
    main()
