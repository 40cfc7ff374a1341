"""The pybind11 module on numpy arrays: validation errors as ValueError, stats as dicts,
options mirrored with field_names(), the GIL released around native work."""
import threading
import time

import numpy as np
import pytest


def tetrahedron():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    f = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]], dtype=np.int64)
    return v, f


def grid(n, z=0.0):
    xs, ys = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    v = np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, z)])
    idx = np.arange((n + 1) * (n + 1)).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    f = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return v, f


def test_stats_of_a_tetrahedron(native):
    s = native.mesh_stats(*tetrahedron())
    assert s["vertices"] == 4 and s["faces"] == 4
    assert s["valence_histogram"] == {"3": 4}
    assert s["min_angle_deg"] == pytest.approx(45.0)
    assert s["max_angle_deg"] == pytest.approx(90.0)
    assert s["topology"] == {"components": 1, "boundary_loops": 0, "euler_characteristic": 2, "genus": 0}


def test_float32_and_int32_arrays_are_accepted(native):
    v, f = tetrahedron()
    s = native.mesh_stats(v.astype(np.float32), f.astype(np.int32))
    assert s["faces"] == 4


def test_distance_between_shifted_planes(native):
    a, fa = grid(4)
    b, fb = grid(6, z=0.1)
    s = native.mesh_stats(a, fa, b, fb, samples=20000)
    assert s["distance"]["hausdorff_over_bbox_diag"] == pytest.approx(0.1 / np.sqrt(2), rel=1e-9)
    assert s["distance"]["rms_over_bbox_diag"] == pytest.approx(0.1 / np.sqrt(2), rel=1e-9)
    assert s["original"]["vertices"] == 25 and s["other"]["vertices"] == 49


@pytest.mark.parametrize(
    "change, expected",
    [
        (lambda v, f: (v, np.vstack([f, [[0, 0, 1]]])), "face 4 = (0, 0, 1)"),
        (lambda v, f: (v, np.vstack([f, [[0, 1, 9]]])), "has index 9"),
        (lambda v, f: (v, np.vstack([f, [[0, -1, 2]]])), "has index -1"),
        (lambda v, f: (np.where(np.arange(12).reshape(4, 3) == 4, np.nan, v), f), "vertex 1 = (1, nan, 0)"),
        (lambda v, f: (v, np.vstack([f, f[:1]])), "duplicate"),
        (lambda v, f: (v, np.vstack([f[0, ::-1], f[1:]])), "inconsistent orientation"),
        (lambda v, f: (v[:0], f[:0]), "no vertices"),
        (lambda v, f: (v, f[:0]), "no faces"),
    ],
)
def test_bad_input_raises_value_error_naming_the_place(native, change, expected):
    v, f = change(*tetrahedron())
    with pytest.raises(ValueError, match=expected.replace("(", r"\(").replace(")", r"\)")):
        native.validate_mesh(np.asarray(v), np.asarray(f))


def test_shapes_and_dtypes_are_checked(native):
    v, f = tetrahedron()
    with pytest.raises(ValueError, match=r"vertices must have shape \(n, 3\)"):
        native.mesh_stats(v[:, :2], f)
    with pytest.raises(ValueError, match="faces must hold integers"):
        native.mesh_stats(v, f.astype(np.float64))
    with pytest.raises(ValueError, match="both other_vertices and other_faces"):
        native.mesh_stats(v, f, other_vertices=v)


def test_uint64_indices_past_int64_are_named_as_given(native):
    # cast to int64 they would wrap to -1 and the message would name an index nobody passed
    v, f = tetrahedron()
    huge = np.uint64(2**64 - 1)
    with pytest.raises(ValueError, match="faces holds the index 18446744073709551615"):
        native.validate_mesh(v, np.vstack([f.astype(np.uint64), np.array([[huge, 1, 2]], dtype=np.uint64)]))
    with pytest.raises(ValueError, match="feature_edges holds the index 18446744073709551615"):
        native.remesh(v, f, feature_edges=np.array([[0, huge]], dtype=np.uint64))
    with pytest.raises(ValueError, match=r"feature edge \(0, 9\) refers to a vertex out of range"):
        native.remesh(v, f, feature_edges=np.array([[0, 9]], dtype=np.uint64))


def test_isolated_vertices_are_dropped_with_a_warning(native):
    v, f = tetrahedron()
    report = native.validate_mesh(np.vstack([v, [[9, 9, 9]]]), f)
    assert report["isolated_vertices_dropped"] == 1
    assert "isolated" in report["warnings"][0]


def test_options_mirror_the_native_struct(native):
    names = native.RemeshOptions.field_names()
    assert len(names) == len(set(names)) > 10
    o = native.RemeshOptions()
    for n in names:
        assert hasattr(o, n)
    assert o.area_steps == 6 and o.angle_iterations == 6 and o.random_seed == 42
    assert o.feature_angle_rad == pytest.approx(np.radians(60))
    o.validate()
    o.area_steps = 0
    with pytest.raises(ValueError, match="area_steps must be in"):
        o.validate()


FIELD_INFO_KEYS = {"name", "keyword", "label", "description", "type", "unit", "level", "default",
                   "min", "max", "soft_min", "soft_max"}


def test_field_info_describes_every_field_in_order(native):
    info = native.RemeshOptions.field_info()
    assert [i["name"] for i in info] == list(native.RemeshOptions.field_names())
    defaults = native.RemeshOptions()
    for i in info:
        assert set(i) == FIELD_INFO_KEYS, i["name"]
        assert i["default"] == getattr(defaults, i["name"])
        assert i["type"] == type(i["default"]).__name__
        assert i["unit"] in ("plain", "count", "angle") and i["level"] in ("basic", "advanced")
        assert len(i["description"]) > 20 and i["label"]
        if i["type"] == "bool":
            assert (i["min"], i["max"], i["soft_min"], i["soft_max"]) == (None,) * 4
        else:
            assert i["min"] <= i["soft_min"] < i["soft_max"] <= i["max"], i["name"]
            assert i["min"] <= i["default"] <= i["max"], i["name"]
    assert len({i["keyword"] for i in info}) == len(info)
    by_name = {i["name"]: i for i in info}
    assert by_name["feature_angle_rad"]["unit"] == "angle"
    assert by_name["feature_angle_rad"]["max"] == pytest.approx(np.pi)
    assert by_name["feature_angle_rad"]["keyword"] == "feature_angle"
    assert by_name["target_vertex_count"]["keyword"] == "target_vertices"
    assert by_name["area_steps"]["level"] == "advanced"
    # a fresh list each call: changing one cannot change the next
    info[0]["label"] = "changed"
    assert native.RemeshOptions.field_info()[0]["label"] != "changed"


def test_validate_follows_field_info_at_both_ends(native):
    for i in native.RemeshOptions.field_info():
        if i["type"] == "bool" or i["name"] == "random_seed":
            continue
        o = native.RemeshOptions()
        for end, beyond in ((i["min"], -1), (i["max"], +1)):
            if end >= 2**62:  # the count's range ends where int64 does
                continue
            setattr(o, i["name"], end)
            o.validate()
            step = 1 if i["type"] == "int" else np.spacing(abs(end)) * 4 or 1e-300
            setattr(o, i["name"], end + beyond * step)
            with pytest.raises(ValueError, match=f"^{i['name']} must be "):
                o.validate()
            setattr(o, i["name"], i["default"])


def test_exception_hierarchy(native):
    assert issubclass(native.RemeshError, RuntimeError)
    assert issubclass(native.Cancelled, native.RemeshError)


def test_gil_is_released_during_native_work(native):
    """A Python thread keeps running while mesh_stats works. With the GIL held it could not
    run at all during the call."""
    v, f = grid(60)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.0005)

    t = threading.Thread(target=count)
    t.start()
    while not ticks:
        time.sleep(0.001)
    before = len(ticks)
    start = time.perf_counter()
    native.mesh_stats(v, f, v, f, samples=400000)
    elapsed = time.perf_counter() - start
    during = len(ticks) - before
    done.set()
    t.join()
    assert elapsed > 0.05, "the call was too short to tell"
    assert during >= 10, f"only {during} ticks in {elapsed:.3f} s"


def test_cow_stats_match_the_cli(native, cli, models):
    import json
    import subprocess

    from_cli = json.loads(subprocess.run([cli, "--stats", str(models / "cow.off")], check=True,
                                         capture_output=True, text=True).stdout)
    v, f = read_off(models / "cow.off")
    from_module = native.mesh_stats(v, f)
    for key in ("vertices", "faces", "irregular_percent", "min_angle_deg", "mean_min_angle_deg", "topology"):
        assert from_module[key] == pytest.approx(from_cli[key]) if isinstance(from_cli[key], float) \
            else from_module[key] == from_cli[key]


def read_off(path):
    tokens = [t for line in open(path) for t in line.split("#")[0].split()]
    assert tokens[0] == "OFF"
    nv, nf = int(tokens[1]), int(tokens[2])
    v = np.array(tokens[4:4 + 3 * nv], dtype=np.float64).reshape(nv, 3)
    rest = np.array(tokens[4 + 3 * nv:], dtype=np.int64).reshape(nf, 4)
    return v, rest[:, 1:]


def test_memory_estimate_grows_with_faces_and_target(native):
    """The estimate remesh() refuses a run by: about 1 kB a face and 2 kB a target vertex."""
    assert native.memory_estimate(1000, 0) == pytest.approx(1.0e6)
    assert native.memory_estimate(1000, 500) == pytest.approx(1.0e6 + 500 * 2048)
    assert native.memory_estimate(2000, 500) > native.memory_estimate(1000, 500)
    with pytest.raises(TypeError):
        native.memory_estimate(-1, 10)


def test_a_result_that_breaks_a_promise_is_not_returned(native):
    # a tetrahedron has no fewer than four vertices: the result's check (or a refusal before
    # the work) raises, naming the target
    options = native.RemeshOptions()
    options.target_vertex_count = 3
    with pytest.raises((native.RemeshError, ValueError), match="3"):
        native.remesh(*tetrahedron(), options=options)


def thin_torus(n=96, m=12, ring=1.0, tube=0.1):
    u, w = np.meshgrid(2 * np.pi * np.arange(n) / n, 2 * np.pi * np.arange(m) / m, indexing="ij")
    v = np.column_stack([((ring + tube * np.cos(w)) * np.cos(u)).ravel(),
                         ((ring + tube * np.cos(w)) * np.sin(u)).ravel(), (tube * np.sin(w)).ravel()])
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a, b = (i * m + j).ravel(), ((i + 1) % n * m + j).ravel()
    c, d = ((i + 1) % n * m + (j + 1) % m).ravel(), (i * m + (j + 1) % m).ravel()
    return v, np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])


def test_a_count_reached_by_relaxing_the_fidelity_test_is_a_warning_of_the_result(native):
    # a thin torus at 100 vertices stalls under the paper's thresholds
    # (docs/DESIGN.md#stalled-decimation); at 200 it does not
    options = native.RemeshOptions()
    options.target_vertex_count = 100
    result = native.remesh(*thin_torus(), options=options)
    stats = result["stats"]
    assert abs(len(result["vertices"]) - 100) <= 1
    assert len(stats["warnings"]) == 1 and "relaxing the surface-fidelity test" in stats["warnings"][0]
    assert stats["vertex_count"]["fidelity_relaxation_step"] >= 1
    assert stats["vertex_count"]["stalled_vertices"] > 101
    options.target_vertex_count = 200
    stats = native.remesh(*thin_torus(), options=options)["stats"]
    assert stats["warnings"] == [] and stats["vertex_count"]["fidelity_relaxation_step"] == 0


def test_distance_samples_have_a_bound(native):
    v, f = tetrahedron()
    with pytest.raises(ValueError, match=r"samples must be in \[0, 100000000\], got 1000000000"):
        native.mesh_stats(v, f, v, f, samples=10**9)
