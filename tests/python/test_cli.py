"""esr-remesh: --stats JSON on stdout; exit 2 with a message naming the place on bad input or a
bad path, before any work; outputs written all or nothing; STL refused where it would change the
surface; progress on a terminal."""
import json
import math
import pathlib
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


def test_set_reaches_options_and_tuning_values(cli, models, tmp_path):
    def remesh(name, *sets):
        out = tmp_path / name
        r = run(cli, models / "helmet.off", out, "--target-vertices", 800,
                *[a for s in sets for a in ("--set", s)])
        return r, out
    r, default = remesh("default.off")
    assert r.returncode == 0, r.stderr
    r, same = remesh("same.off", "wedge_angle_deg=15", "angle_iterations=6")  # the defaults, spelt out
    assert r.returncode == 0, r.stderr
    assert same.read_bytes() == default.read_bytes()
    r, other = remesh("other.off", "best_angle_passes=0")
    assert r.returncode == 0, r.stderr
    assert other.read_bytes() != default.read_bytes()
    r, _ = remesh("nope.off", "nope=1")
    assert r.returncode == 2 and "'nope'" in r.stderr
    r, _ = remesh("bad.off", "wedge_angle_deg=200")
    assert r.returncode == 2 and "wedge_angle_deg" in r.stderr and "200" in r.stderr


def test_check_validates_the_options_and_touches_no_file(cli, tmp_path):
    """--check runs the option checks of a remesh (esr-batch relies on it before starting)."""
    r = run(cli, "--check", "--target-vertices", 500, "--contrast", 1, "--set", "area_steps=3")
    assert (r.returncode, r.stdout, r.stderr) == (0, "", "")
    for args, expected in [(("--target-vertices", 0), "--target-vertices must be > 0"),
                           (("--target-vertices", 10, "--set", "area_steps=0"), "area_steps must be in"),
                           (("--contrast", 1), "give --target-vertices N"),
                           (("--target-vertices", 10, "--bogus"), "unknown option '--bogus'"),
                           (("--target-vertices", 10, tmp_path / "a.off"), "--check takes no files")]:
        r = run(cli, "--check", *args)
        assert r.returncode == 2 and expected in r.stderr, (args, r.stderr)
    assert list(tmp_path.iterdir()) == []


def test_a_result_that_breaks_a_promise_is_not_written(cli, tmp_path):
    # a tetrahedron has no fewer than four vertices: the result's check (exit 1), or a refusal
    # before the work (exit 2), and no file
    out = tmp_path / "out.off"
    r = run(cli, write(tmp_path, "tet.off", "OFF\n4 4 0\n" + TETRA + TETRA_FACES), out, "--target-vertices", 3)
    assert r.returncode in (1, 2), (r.stdout, r.stderr)
    assert "3" in r.stderr and not out.exists()


def thin_torus_off(n=96, m=12, ring=1.0, tube=0.1):
    """A torus of n x m quads, each split by a diagonal, whose tube is a tenth of its ring."""
    points = [((ring + tube * math.cos(2 * math.pi * j / m)) * math.cos(2 * math.pi * i / n),
               (ring + tube * math.cos(2 * math.pi * j / m)) * math.sin(2 * math.pi * i / n),
               tube * math.sin(2 * math.pi * j / m)) for i in range(n) for j in range(m)]
    faces = []
    for i in range(n):
        for j in range(m):
            a, b = i * m + j, (i + 1) % n * m + j
            c, d = (i + 1) % n * m + (j + 1) % m, i * m + (j + 1) % m
            faces += [(a, b, c), (a, c, d)]
    return (f"OFF\n{len(points)} {len(faces)} 0\n" + "".join("%.17g %.17g %.17g\n" % p for p in points)
            + "".join("3 %d %d %d\n" % f for f in faces))


def test_a_count_reached_only_by_relaxing_the_fidelity_test_is_one_warning_line(cli, tmp_path):
    # at 100 vertices a few edges span the thin torus' tube: under the paper's 54/72 deg the
    # collapses stop above the count (docs/DESIGN.md#stalled-decimation)
    torus = write(tmp_path, "torus.off", thin_torus_off())
    out, stats = tmp_path / "out.off", tmp_path / "stats.json"
    r = run(cli, torus, out, "--target-vertices", 100, "--stats-json", stats)
    assert r.returncode == 0, r.stderr
    warnings = [line for line in r.stderr.splitlines() if line.startswith("esr-remesh: warning: ")]
    assert len(warnings) == 1, r.stderr
    assert "relaxing the surface-fidelity test from 54/72 deg to " in warnings[0]
    assert "ask for more vertices" in warnings[0]
    s = json.loads(stats.read_text())
    assert s["warnings"] == [warnings[0][len("esr-remesh: warning: "):]]
    assert s["vertex_count"]["fidelity_relaxation_step"] >= 1
    assert s["vertex_count"]["fidelity_relaxed_smoothness_deg"] > 54
    assert abs(s["quality_after"]["vertices"] - 100) <= 1
    # at 200 the paper's thresholds reach the count: nothing to say
    r = run(cli, torus, out, "--target-vertices", 200, "--stats-json", stats)
    assert r.returncode == 0 and "warning" not in r.stderr, r.stderr
    assert json.loads(stats.read_text())["warnings"] == []


# -- paths: checked before any work, exit 2 naming the path, and no file written -------------

def files_in(folder):
    return sorted(p.name for p in folder.iterdir())


def remesh_args(tmp_path, *extra, output="out.off"):
    mesh = write(tmp_path, "tet.off", "OFF\n4 4 0\n" + TETRA + TETRA_FACES)
    return [mesh, tmp_path / output, "--target-vertices", 20, *extra]


def test_a_folder_as_input_exits_2_naming_it(cli, tmp_path):
    (tmp_path / "meshes.off").mkdir()
    r = run(cli, tmp_path / "meshes.off", tmp_path / "out.off", "--target-vertices", 20)
    assert r.returncode == 2, r.stderr
    assert "INPUT '%s' is a folder, not a file" % (tmp_path / "meshes.off") in r.stderr
    assert files_in(tmp_path) == ["meshes.off"]
    r = run(cli, "--stats", tmp_path / "meshes.off")
    assert r.returncode == 2 and "is a folder" in r.stderr and r.stdout == ""


@pytest.mark.parametrize("flag, role", [(None, "OUTPUT"), ("--stats-json", "--stats-json"),
                                        ("--features-out", "--features-out")])
def test_an_output_in_a_missing_folder_exits_2_before_any_work(cli, tmp_path, flag, role):
    missing = tmp_path / "missing" / ("x.json" if flag else "out.off")
    args = remesh_args(tmp_path, *([flag, missing] if flag else []))
    if not flag:
        args[1] = missing
    r = run(cli, *args)
    assert r.returncode == 2, r.stderr
    assert "%s '%s': the folder '%s' does not exist" % (role, missing, missing.parent) in r.stderr
    assert r.stdout == ""  # no remeshing summary: nothing ran
    assert files_in(tmp_path) == ["tet.off"]  # in particular not the mesh output


def test_a_folder_as_output_and_two_outputs_on_one_file_exit_2(cli, tmp_path):
    (tmp_path / "sub").mkdir()
    r = run(cli, *remesh_args(tmp_path, output="sub"))
    assert r.returncode == 2 and "OUTPUT '%s' is a folder; give a file name" % (tmp_path / "sub") in r.stderr
    r = run(cli, *remesh_args(tmp_path, "--stats-json", tmp_path / "out.off"))
    assert r.returncode == 2 and "OUTPUT and --stats-json name the same file" in r.stderr
    r = run(cli, *remesh_args(tmp_path, output="out.xyz"))
    assert r.returncode == 2 and "unsupported file type 'xyz'" in r.stderr
    r = run(cli, *remesh_args(tmp_path, "--density-weights", tmp_path / "sub"))
    assert r.returncode == 2 and "--density-weights '%s' is a folder" % (tmp_path / "sub") in r.stderr
    assert files_in(tmp_path) == ["sub", "tet.off"]


def test_a_folder_that_is_not_writable_exits_2(cli, tmp_path):
    # root may write anywhere: the check then runs as nobody (setpriv), in a folder nobody may enter
    import os
    import shutil
    import tempfile
    root = pathlib.Path(tempfile.mkdtemp(prefix="esr_readonly_"))
    try:
        root.chmod(0o755)
        mesh = write(root, "tet.off", "OFF\n4 4 0\n" + TETRA + TETRA_FACES)
        mesh.chmod(0o644)
        locked = root / "locked"
        locked.mkdir(mode=0o555)
        command = [cli, str(mesh), str(locked / "out.off"), "--target-vertices", "20"]
        if os.geteuid() == 0:
            if not shutil.which("setpriv") or not os.access(cli, os.X_OK):
                pytest.skip("running as root without setpriv")
            command = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", *command]
        r = subprocess.run(command, capture_output=True, text=True, timeout=60)
        if "Permission denied" in r.stderr and "esr-remesh" not in r.stderr:
            pytest.skip("nobody cannot run the build: " + r.stderr)
        assert r.returncode == 2, r.stderr
        assert "the folder '%s' is not writable" % locked in r.stderr
        assert list(locked.iterdir()) == []
    finally:
        shutil.rmtree(root)


def test_every_output_is_written_together_with_no_temporary_left(cli, tmp_path):
    r = run(cli, *remesh_args(tmp_path, "--stats-json", tmp_path / "s.json",
                              "--features-out", tmp_path / "f.obj"))
    assert r.returncode == 0, r.stderr
    assert files_in(tmp_path) == ["f.obj", "out.off", "s.json", "tet.off"]
    assert json.loads((tmp_path / "s.json").read_text())["quality_after"]["vertices"] == 20


def test_samples_beyond_the_bound_exit_2_before_reading(cli, tmp_path):
    r = run(cli, "--stats", tmp_path / "missing.off", "--samples", 10**12)
    assert r.returncode == 2
    assert "samples must be in [0, 100000000], got 1000000000000" in r.stderr


# -- STL both ways ----------------------------------------------------------------------------

def ascii_stl(facets):
    text = "solid part\n"
    for facet in facets:
        text += " facet normal 0 0 0\n  outer loop\n"
        text += "".join("   vertex %r %r %r\n" % tuple(p) for p in facet)
        text += "  endloop\n endfacet\n"
    return text + "endsolid part\n"


def binary_stl(facets):
    import struct
    data = b"binary STL of a test".ljust(80) + struct.pack("<I", len(facets))
    for facet in facets:
        data += struct.pack("<12fH", 0, 0, 0, *[x for p in facet for x in p], 0)
    return data


TETRA_POINTS = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_FACETS = [[TETRA_POINTS[i] for i in map(int, f.split()[1:])] for f in TETRA_FACES.splitlines()]


@pytest.mark.parametrize("encoding", ["ascii", "binary"])
@pytest.mark.parametrize("case", ["extra", "mangled"])
def test_a_degenerate_stl_facet_exits_2_naming_it(cli, tmp_path, encoding, case):
    facets = [list(f) for f in TETRA_FACETS]
    if case == "extra":  # an added facet with two equal corners
        facets.append([(0, 0, 0), (0, 0, 0), (1, 0, 0)])
        where = "facet 4 has corners 0 and 1 at (0, 0, 0)"
    else:  # a facet of the closed tetrahedron whose corner was mangled: dropped, it left a hole
        facets[2][1] = facets[2][2]
        where = "facet 2 has corners 1 and 2 at (0, 0, 1)"
    path = tmp_path / "tet.stl"
    if encoding == "ascii":
        path.write_text(ascii_stl(facets))
    else:
        path.write_bytes(binary_stl(facets))
    r = run(cli, path, tmp_path / "out.off", "--target-vertices", 20)
    assert r.returncode == 2, r.stderr
    assert "1 facets are degenerate" in r.stderr and where in r.stderr
    assert files_in(tmp_path) == ["tet.stl"]


def test_stl_reads_back_what_it_wrote(cli, tmp_path):
    path = tmp_path / "tet.stl"
    path.write_bytes(binary_stl(TETRA_FACETS))
    r = run(cli, path, tmp_path / "out.stl", "--target-vertices", 30)
    assert r.returncode == 0, r.stderr
    s = json.loads(run(cli, "--stats", tmp_path / "out.stl").stdout)
    assert s["vertices"] == 30 and s["topology"]["genus"] == 0 and s["topology"]["boundary_loops"] == 0
    assert (tmp_path / "out.stl").stat().st_size == 84 + 50 * s["faces"]


def test_stl_output_beyond_float32_exits_2_and_writes_nothing(cli, tmp_path):
    big = "".join("%r %r %r\n" % tuple(1e39 * x for x in p) for p in TETRA_POINTS)
    mesh = write(tmp_path, "big.off", "OFF\n4 4 0\n" + big + TETRA_FACES)
    r = run(cli, mesh, tmp_path / "out.stl", "--target-vertices", 20, "--stats-json", tmp_path / "s.json")
    assert r.returncode == 2, r.stderr
    assert "beyond float32's range" in r.stderr and "vertex 1 at (1e+39, 0, 0)" in r.stderr
    assert "write OFF, OBJ or PLY" in r.stderr
    assert files_in(tmp_path) == ["big.off"]
    assert run(cli, mesh, tmp_path / "out.ply", "--target-vertices", 20).returncode == 0  # doubles hold it


def test_stl_output_of_distinct_vertices_at_one_position_exits_2(cli, tmp_path):
    # two open squares that meet along an edge by position only: their corners there coincide
    v = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n1 0 0\n2 0 0\n2 1 0\n1 1 0\n"
    mesh = write(tmp_path, "cut.off", "OFF\n8 4 0\n" + v + "3 0 1 2\n3 0 2 3\n3 4 5 6\n3 4 6 7\n")
    r = run(cli, mesh, tmp_path / "out.stl", "--target-vertices", 8)
    assert r.returncode == 2, r.stderr
    assert "pairs of distinct vertices share one float32 position" in r.stderr
    assert "write OFF, OBJ or PLY, which keep them apart" in r.stderr
    assert files_in(tmp_path) == ["cut.off"]


# -- progress ---------------------------------------------------------------------------------

def test_progress_only_when_asked_or_on_a_terminal(cli, tmp_path):
    quiet = run(cli, *remesh_args(tmp_path))
    assert quiet.returncode == 0 and quiet.stderr == ""
    shown = run(cli, *remesh_args(tmp_path, "--progress"))
    assert shown.returncode == 0
    stages = [line.split(",")[0] for line in shown.stderr.splitlines()]
    assert stages[0] == "esr-remesh: preparation" and "esr-remesh: area remeshing" in stages
    assert all(line.endswith(" s") for line in shown.stderr.splitlines())


def test_progress_is_one_line_redrawn_on_a_terminal(cli, tmp_path):
    import os
    import pty
    main, secondary = pty.openpty()
    try:
        r = subprocess.run([str(a) for a in [cli, *remesh_args(tmp_path)]], stdout=subprocess.PIPE,
                           stderr=secondary, timeout=120)
        os.close(secondary)
        secondary = None
        shown = b""
        while True:
            try:
                chunk = os.read(main, 65536)
            except OSError:
                break
            if not chunk:
                break
            shown += chunk
    finally:
        if secondary is not None:
            os.close(secondary)
        os.close(main)
    assert r.returncode == 0
    text = shown.decode()
    assert "\resr-remesh: preparation" in text and "\n" not in text.replace("\r\n", "")
    assert text.endswith("\r")  # cleared at the end, so the summary starts on a clean line
