"""constraint_edges (docs/DESIGN.md#constraint-curves): edges the result keeps as curves, so no
output face spans two islands, and the map's corners read their own face's island."""
import subprocess

import numpy as np
import pytest

from test_result_map import bumpy_grid, read_map, write_off

N = 16  # bumpy_grid's cells a side; vertex (i, j) is j (N + 1) + i


def seam():
    """The grid line x = 1/2 from the bottom to the top boundary: two islands."""
    return np.array([[j * (N + 1) + N // 2, (j + 1) * (N + 1) + N // 2] for j in range(N)], dtype=np.int64)


def remesh(native, v, f, **kw):
    options = native.RemeshOptions()
    options.target_vertex_count = 200
    return native.remesh(v, f, options=options, **kw)


def test_bad_pairs_are_named(native):
    v, f = bumpy_grid(N)
    with pytest.raises(ValueError, match=r"constraint edge \(1, 17\) is not an edge"):
        remesh(native, v, f, constraint_edges=np.array([[0, 1], [1, 17]]))  # (1, 17) crosses the diagonal (0, 18)
    with pytest.raises(ValueError, match=r"constraint edge \(0, 999\) refers to a vertex out of range"):
        remesh(native, v, f, constraint_edges=np.array([[0, 999]]))
    with pytest.raises(ValueError, match="constraint_edges must be an integer array of shape"):
        remesh(native, v, f, constraint_edges=np.array([[0.0, 1.0]]))


def test_no_face_spans_the_seam_and_corners_read_their_side(native):
    v, f = bumpy_grid(N)
    out = remesh(native, v, f, constraint_edges=seam())
    left = v[f].mean(axis=1)[:, 0] < 0.5  # the island of each input face
    # the corners' tracked points on the input (the result's vertices are PN points, which a
    # constraint does not straighten: they may lie 1e-5 off the flat seam)
    corners = np.einsum("...k,...kj->...j", out["corner_barycentric"], v[f[out["corner_face"]]])
    vertex_points = np.einsum("...k,...kj->...j", out["vertex_barycentric"], v[f[out["vertex_face"]]])
    assert np.abs(corners - vertex_points[out["faces"]]).max() < 1e-12  # the same points
    x = corners[:, :, 0]
    assert not ((x < 0.5 - 1e-12).any(axis=1) & (x > 0.5 + 1e-12).any(axis=1)).any()
    sides = left[out["corner_face"]]
    assert (sides == left[out["face_source"]][:, None]).all()
    assert (left[out["face_source"]] == (x.mean(axis=1) < 0.5)).all()
    # the seam's vertices are read from both sides: there the corner map leaves the vertex map
    differs = out["corner_face"] != out["vertex_face"][out["faces"]]
    assert differs.any()
    assert np.abs(x[differs] - 0.5).max() < 1e-12
    # the seam is kept: result vertices along it from one end to the other
    on_seam = np.sort(vertex_points[np.abs(vertex_points[:, 0] - 0.5) < 1e-12][:, 1])
    assert on_seam[0] == pytest.approx(0.0, abs=1e-12) and on_seam[-1] == pytest.approx(1.0, abs=1e-12)
    assert np.diff(on_seam).max() < 0.25


def test_cli_takes_constraint_edges_from_a_file(native, cli, tmp_path):
    v, f = bumpy_grid(N)
    write_off(tmp_path / "in.off", v, f)
    (tmp_path / "seam.txt").write_text("".join(f"{a} {b}\n" for a, b in seam()))
    r = subprocess.run([cli, str(tmp_path / "in.off"), str(tmp_path / "out.off"), "--target-vertices", "200",
                        "--constraint-edges", str(tmp_path / "seam.txt"), "--map-out", str(tmp_path / "map.txt")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    out = remesh(native, v, f, constraint_edges=seam())
    got = read_map(tmp_path / "map.txt")
    assert np.array_equal(got["corner_face"], out["corner_face"])
    assert np.array_equal(got["face_source"], out["face_source"])
    (tmp_path / "bad.txt").write_text("0 1\n1 17\n")
    r = subprocess.run([cli, str(tmp_path / "in.off"), str(tmp_path / "out.off"), "--target-vertices", "200",
                        "--constraint-edges", str(tmp_path / "bad.txt")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "constraint edge (1, 17) is not an edge" in r.stderr
