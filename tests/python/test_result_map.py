"""The result's map onto the input (docs/DESIGN.md#result-map): esr_native.remesh's map arrays
and esr-remesh --map-out, read back. Each output vertex's reported point, evaluated on the flat
input, lies within the run's Hausdorff error of the vertex (the rest is the PN surface's bulge);
corners agree with vertices when there are no constraint curves."""
import json
import subprocess

import numpy as np
import pytest


def bumpy_grid(n=16):
    """A height field over the unit square: curved, so the PN surface is off the flat input."""
    xs, ys = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    z = 0.15 * np.sin(2 * np.pi * xs) * np.sin(np.pi * ys)
    v = np.column_stack([xs.ravel(), ys.ravel(), z.ravel()])
    idx = np.arange((n + 1) * (n + 1)).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    f = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return v, f


def evaluate(vertices, faces, face, bary):
    """Points of the flat input: bary (..., 3) in the corners of rows faces[face]."""
    return np.einsum("...k,...kj->...j", bary, vertices[faces[face]])


def hausdorff(native, v, f, out):
    d = native.mesh_stats(v, f, out["vertices"], out["faces"], samples=20000)["distance"]
    return d["hausdorff_over_bbox_diag"] * np.linalg.norm(v.max(0) - v.min(0))


def test_remesh_returns_the_map_in_the_documented_dtypes_and_shapes(native):
    v, f = bumpy_grid()
    options = native.RemeshOptions()
    options.target_vertex_count = 200
    out = native.remesh(v, f, options=options)
    n, m = len(out["vertices"]), len(out["faces"])
    for key, dtype, shape in [("vertex_face", np.int32, (n,)), ("vertex_barycentric", np.float64, (n, 3)),
                              ("corner_face", np.int32, (m, 3)), ("corner_barycentric", np.float64, (m, 3, 3)),
                              ("face_source", np.int32, (m,))]:
        assert out[key].dtype == dtype and out[key].shape == shape, key
    for key in ("vertex_face", "corner_face", "face_source"):
        assert out[key].min() >= 0 and out[key].max() < len(f), key
    for key in ("vertex_barycentric", "corner_barycentric"):
        assert np.allclose(out[key].sum(-1), 1.0, atol=1e-12) and out[key].min() >= -1e-12, key
    # no constraint curves: each corner reads its vertex's point
    assert np.array_equal(out["corner_face"], out["vertex_face"][out["faces"]])
    assert np.array_equal(out["corner_barycentric"], out["vertex_barycentric"][out["faces"]])
    points = evaluate(v, f, out["vertex_face"], out["vertex_barycentric"])
    gap = np.linalg.norm(points - out["vertices"], axis=1).max()
    assert 0.0 < gap <= hausdorff(native, v, f, out)
    # the source of a face holds its centroid's point: near the face, not an edge away
    centroids = out["vertices"][out["faces"]].mean(axis=1)
    sources = v[f[out["face_source"]]].mean(axis=1)
    edge = np.linalg.norm(out["vertices"][out["faces"][:, 0]] - out["vertices"][out["faces"][:, 1]], axis=1).mean()
    assert np.linalg.norm(centroids - sources, axis=1).max() < edge


def read_map(path):
    """The --map-out file as arrays (format in docs/DESIGN.md#result-map)."""
    lines = open(path).read().split("\n")
    assert lines[0] == "esr-remesh map 1"
    counts = {}
    for line in lines[1:4]:
        key, value = line.split()
        counts[key] = int(value)
    t, n, m = counts["input_triangles"], counts["output_vertices"], counts["output_faces"]
    body = lines[4:4 + t + n + m]
    assert all(line.startswith("t ") for line in body[:t])
    assert all(line.startswith("v ") for line in body[t:t + n])
    assert all(line.startswith("f ") for line in body[t + n:])
    triangles = np.array([line.split()[1:] for line in body[:t]], dtype=np.int64)
    vrows = np.array([line.split()[1:] for line in body[t:t + n]], dtype=np.float64)
    frows = np.array([line.split()[1:] for line in body[t + n:]], dtype=np.float64)
    corners = frows[:, 1:].reshape(m, 3, 4)
    return {"triangles": triangles, "vertex_face": vrows[:, 0].astype(np.int64), "vertex_barycentric": vrows[:, 1:],
            "face_source": frows[:, 0].astype(np.int64), "corner_face": corners[:, :, 0].astype(np.int64),
            "corner_barycentric": corners[:, :, 1:]}


def write_off(path, v, f):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(v)} {len(f)} 0\n")
        # repr of a Python float reads back exactly; numpy 2 writes its own scalars as np.float64(x)
        out.writelines(f"{float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in v)
        out.writelines(f"3 {a} {b} {c}\n" for a, b, c in f)


def test_cli_map_out_is_the_modules_map(native, cli, tmp_path):
    v, f = bumpy_grid()
    write_off(tmp_path / "in.off", v, f)
    r = subprocess.run([cli, str(tmp_path / "in.off"), str(tmp_path / "out.off"), "--target-vertices", "200",
                        "--map-out", str(tmp_path / "map.txt")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    got = read_map(tmp_path / "map.txt")
    assert np.array_equal(got["triangles"], f)  # the input's triangles, rows and corner order as given
    options = native.RemeshOptions()
    options.target_vertex_count = 200
    out = native.remesh(v, f, options=options)
    for key in ("vertex_face", "corner_face", "face_source"):
        assert np.array_equal(got[key], out[key]), key
    for key in ("vertex_barycentric", "corner_barycentric"):
        assert np.array_equal(got[key], out[key]), key  # 17 digits: exact
    stats = json.loads(subprocess.run([cli, "--stats", str(tmp_path / "in.off"), str(tmp_path / "out.off")],
                                      capture_output=True, text=True, check=True).stdout)
    with open(tmp_path / "out.off") as text:
        tokens = text.read().split()
    count = int(tokens[1])
    vertices = np.array(tokens[4:4 + 3 * count], dtype=np.float64).reshape(count, 3)
    points = evaluate(v, got["triangles"], got["vertex_face"], got["vertex_barycentric"])
    gap = np.linalg.norm(points - vertices, axis=1).max()
    bound = stats["distance"]["hausdorff_over_bbox_diag"] * np.linalg.norm(v.max(0) - v.min(0))
    assert gap <= bound
