"""esr-remesh --stats: JSON on stdout, exit 2 with a message naming the place on bad input."""
import json
import subprocess

import pytest


def run(cli, *args):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=120)


def test_cow_stats(cli, models):
    r = run(cli, "--stats", models / "cow.off")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["vertices"] == 2904 and s["faces"] == 5804
    assert s["irregular_percent"] == pytest.approx(53.2, abs=0.05)
    assert s["min_angle_deg"] == pytest.approx(2.83, abs=0.01)
    assert s["mean_min_angle_deg"] == pytest.approx(30.18, abs=0.01)
    assert s["topology"]["genus"] == 0


def test_two_meshes_give_distances(cli, models):
    r = run(cli, "--stats", models / "cow.off", models / "cow.off", "--samples", "10000")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert set(s) == {"original", "other", "distance"}
    assert s["distance"]["hausdorff_over_bbox_diag"] < 1e-12


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


TETRA = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
TETRA_FACES = "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n"


@pytest.mark.parametrize(
    "name, text, expected",
    [
        ("nan.off", "OFF\n4 4 0\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n" + TETRA_FACES, "vertex 1"),
        ("range.off", "OFF\n4 4 0\n" + TETRA + "3 0 2 1\n3 0 1 3\n3 1 2 7\n3 0 3 2\n", "face 2 = (1, 2, 7) has index 7"),
        ("nonmanifold.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n",
         "edge (0, 1) in faces 0 1 2"),
        ("degenerate.off", "OFF\n4 5 0\n" + TETRA + TETRA_FACES + "3 1 1 2\n", "face 4 = (1, 1, 2)"),
        ("bowtie.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n", "vertex 0 joins 2 fans"),
        ("empty.off", "OFF\n0 0 0\n", "no vertices"),
    ],
)
def test_bad_files_exit_2_naming_the_problem(cli, tmp_path, name, text, expected):
    r = run(cli, "--stats", write(tmp_path, name, text))
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert expected in r.stderr
    assert name in r.stderr
    assert r.stdout == ""


def test_usage_errors_exit_2(cli, tmp_path):
    assert run(cli).returncode == 2
    assert run(cli, "--stats").returncode == 2
    assert run(cli, "--bogus").returncode == 2
    assert run(cli, "--stats", tmp_path / "missing.off").returncode == 2
    r = run(cli, "--help")
    assert r.returncode == 0 and "--stats" in r.stdout


def test_features_out_lists_the_detected_creases_and_corners(cli, models, tmp_path):
    out, feats, stats = tmp_path / "fandisk.off", tmp_path / "features.obj", tmp_path / "stats.json"
    r = run(cli, models / "fandisk.off", out, "--target-vertices", 2000, "--features-out", feats,
            "--stats-json", stats)
    assert r.returncode == 0, r.stderr
    lines = feats.read_text().splitlines()
    expected = json.loads(stats.read_text())["features"]
    n_vertices = sum(1 for l in lines if l.startswith("v "))
    edges = [tuple(map(int, l.split()[1:])) for l in lines if l.startswith("l ")]
    corners = [int(l.split()[1]) for l in lines if l.startswith("p ")]
    assert len(edges) == expected["feature_edges"] > 0
    assert len(corners) == expected["corners"] > 0
    assert all(1 <= i <= n_vertices for e in edges for i in e) and all(1 <= i <= n_vertices for i in corners)
    assert lines[0].startswith("# esr-remesh features: %d feature edges" % expected["feature_edges"])


def test_a_result_that_breaks_a_promise_is_not_written(cli, tmp_path):
    # a tetrahedron has no fewer than four vertices: the result's check (exit 1), or a refusal
    # before the work (exit 2), and no file
    out = tmp_path / "out.off"
    r = run(cli, write(tmp_path, "tet.off", "OFF\n4 4 0\n" + TETRA + TETRA_FACES), out, "--target-vertices", 3)
    assert r.returncode in (1, 2), (r.stdout, r.stderr)
    assert "3" in r.stderr and not out.exists()
