"""esr-batch's parts on their own: the counts read from headers for the memory estimate, the
memory gate of the local pool, the manifest's rules for a rerun, the inputs' output paths."""
import json
import threading
import time

import numpy as np
import pytest

import batch_folder
from esr_batch import inputs, job as job_runner, local_pool, manifest, mesh_size

TETRA = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TETRA_FACES = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])


@pytest.mark.parametrize("suffix", [".off", ".obj", ".ply", ".stl"])
def test_header_counts_of_each_format(tmp_path, suffix):
    points = np.repeat(TETRA, 25, axis=0) + np.arange(100)[:, None]
    faces = np.concatenate([TETRA_FACES + 4 * k for k in range(25)])  # 25 tetrahedra
    path = tmp_path / f"mesh{suffix}"
    batch_folder.WRITERS[suffix](path, points, faces)
    size = mesh_size.estimate(path)
    # STL has no vertex list: half its triangles, as for a closed mesh
    assert size.vertices == (50 if suffix == ".stl" else 100)
    assert size.triangles == (100 if suffix == ".stl" else 200)


def test_ascii_stl_and_polygons_count_as_triangles(tmp_path):
    stl = tmp_path / "a.stl"
    facet = "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n" \
            " endloop\nendfacet\n"
    stl.write_text("solid a\n" + facet * 7 + "endsolid a\n")
    assert mesh_size.estimate(stl).triangles == 7
    quads = tmp_path / "quads.obj"  # a cube of six quads: 8 vertices, 12 triangles
    quads.write_text("".join(f"v {x} {y} {z}\n" for x in (0, 1) for y in (0, 1) for z in (0, 1))
                     + "f 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\nf 2 6 8 4\n")
    assert mesh_size.estimate(quads).triangles == 16  # max(6, 2 x 8): an upper estimate
    assert mesh_size.estimate(tmp_path / "missing.off") is None
    (tmp_path / "junk.ply").write_text("not a ply")
    assert mesh_size.estimate(tmp_path / "junk.ply").triangles == 0


def test_the_memory_gate_runs_only_what_fits(monkeypatch):
    """Two workers, estimates 60 + 60 over a budget of 100: one file at a time; 30 + 30: two."""
    active, peak, lock = [0], [0], threading.Lock()

    def fake_run(job):
        with lock:
            active[0] += 1
            peak[0] = max(peak[0], active[0])
        time.sleep(0.05)
        with lock:
            active[0] -= 1
        return job_runner.Outcome({"input": job.input, "status": "ok"})

    monkeypatch.setattr(job_runner, "run_job", fake_run)
    monkeypatch.setattr(local_pool, "available_memory", lambda: 100)
    jobs = [job_runner.Job(f"/in/{i}.off", f"/out/{i}.off", (), 10.0) for i in range(4)]
    for each, expected_peak in ((60, 1), (30, 2), (150, 1)):
        peak[0] = 0
        done = []
        local_pool.run(jobs, [each] * 4, 2, 0, done.append, print)
        assert len(done) == 4 and peak[0] == expected_peak, each


def test_a_run_killed_by_someone_else_is_retried_up_to_the_limit(monkeypatch):
    calls = []

    def killed(job):
        calls.append(job.attempt)
        return job_runner.Outcome({"input": job.input, "status": "failed",
                                   "message": "its process was killed by SIGKILL"},
                                  may_retry=True)

    monkeypatch.setattr(job_runner, "run_job", killed)
    done, notes = [], []
    local_pool.run([job_runner.Job("/in/a.off", "/out/a.off", (), 10.0)], [0], 2, 2,
                   done.append, notes.append)
    assert calls == [1, 2, 3] and len(notes) == 2 and done[0]["status"] == "failed"


def test_a_rerun_skips_done_and_failed_files_of_the_same_input_and_options(tmp_path):
    source, output = tmp_path / "a.off", tmp_path / "out" / "a.off"
    source.write_text("OFF\n")
    output.parent.mkdir()
    output.write_text("result")
    job = job_runner.Job(str(source), str(output), ("--target-vertices", "10"), 10.0)
    record = job_runner.new_record(job)
    record.update(status="ok", output_size=len("result"))
    path = tmp_path / "manifest.jsonl"
    path.write_text(json.dumps(record) + "\n{cut short\n")
    assert manifest.previous_outcome(manifest.read(path), job) == "done"
    other_options = job_runner.Job(job.input, job.output, ("--target-vertices", "20"), 10.0)
    assert manifest.previous_outcome(manifest.read(path), other_options) is None
    output.write_text("changed")  # not what the manifest recorded
    assert manifest.previous_outcome(manifest.read(path), job) is None
    record.update(status="failed", output_size=None)
    path.write_text(json.dumps(record) + "\n")
    assert manifest.previous_outcome(manifest.read(path), job) == "failed"
    source.write_text("OFF\n\n")  # a new input
    assert manifest.previous_outcome(manifest.read(path), job) is None


def test_outputs_keep_relative_paths_and_never_come_from_out(tmp_path):
    library = tmp_path / "library"
    (library / "deep" / "er").mkdir(parents=True)
    for name in ("a.off", "deep/b.OBJ", "deep/er/c.gltf", "notes.txt"):
        (library / name).write_text("x")
    out = library / "out"  # inside IN: its files are no inputs
    (out / "deep").mkdir(parents=True)
    (out / "deep" / "b.OBJ").write_text("an earlier result")
    items = inputs.find(library, out)
    assert [(i.input.relative_to(library).as_posix(), i.output.relative_to(out).as_posix(),
             i.uses_blender) for i in items] == [
        ("a.off", "a.off", False), ("deep/b.OBJ", "deep/b.OBJ", False),
        ("deep/er/c.gltf", "deep/er/c.glb", True)]
    (library / "deep" / "a.off").write_text("x")
    listed = tmp_path / "list.txt"
    listed.write_text(f"{library / 'a.off'}\n{library / 'deep' / 'a.off'}\n")
    assert [i.output.relative_to(out).as_posix() for i in inputs.find(listed, out)] == \
        ["a.off", "deep/a.off"]
    (library / "deep" / "er" / "c.glb").write_text("x")  # a .gltf is written as .glb
    with pytest.raises(inputs.InputError, match="would both be written to"):
        inputs.find(library, out)
    with pytest.raises(inputs.InputError, match="line 1: nowhere.off is not a file"):
        (tmp_path / "bad.txt").write_text("nowhere.off\n")
        inputs.find(tmp_path / "bad.txt", out)
