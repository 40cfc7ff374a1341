"""esr-batch on the folder of batch_folder.py (20 meshes: good ones, scaled copies in every core
format, three bad files, one past the time limit) with two local workers and with a two-worker
Dask LocalCluster: each good file identical to esr-remesh's output, each bad one failed in the
manifest with its reason, no partial file; a worker killed with SIGKILL in the middle loses no
file; a rerun does nothing and says so."""
import concurrent.futures
import json
import os
import pathlib
import shutil
import signal
import subprocess
import time

import pytest

import batch_folder
from conftest import BUILD

ESR_BATCH = BUILD / "bin" / "esr-batch"
RUN_TIMEOUT_S = 900  # a whole batch on a loaded 2-core machine, never reached when it works
FIND_PROCESS_TIMEOUT_S = 120
OPTIONS = ("--target-vertices", str(batch_folder.TARGET))


def batch(*args, timeout=RUN_TIMEOUT_S):
    assert ESR_BATCH.exists(), f"{ESR_BATCH} is missing: build first"
    return subprocess.run([str(ESR_BATCH), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def records(out):
    return [json.loads(line) for line in (out / "manifest.jsonl").read_text().splitlines()]


def last_records(out):
    return {pathlib.Path(r["input"]): r for r in records(out)}


def output_of(folder, out, source):
    relative = source.relative_to(folder)
    return out / relative


def files_in(out):
    return sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file())


@pytest.fixture(scope="session")
def folder(tmp_path_factory):
    models = batch_folder.ROOT.parent / "shared" / "models"
    models = pathlib.Path(os.environ.get("ESR_MODELS_DIR", models))
    if not (models / "cow.off").exists():
        pytest.skip(f"models not found in {models}")
    root = tmp_path_factory.mktemp("library")
    made = batch_folder.make(root, models)
    made["root"] = root
    return made


@pytest.fixture(scope="session")
def references(folder, tmp_path_factory):
    """esr-remesh's own output for each good file, two at a time."""
    cli = BUILD / "bin" / "esr-remesh"
    out = tmp_path_factory.mktemp("references")

    def remesh(source):
        target = out / source.relative_to(folder["root"]).as_posix().replace("/", "__")
        r = subprocess.run([str(cli), str(source), str(target), *OPTIONS], capture_output=True,
                           text=True, timeout=RUN_TIMEOUT_S)
        assert r.returncode == 0, r.stderr
        return source, target.read_bytes()

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(remesh, folder["good"]))


def run_folder(folder, out, *extra):
    return batch(folder["root"], out, "--time-limit", batch_folder.TIME_LIMIT_S, *extra, *OPTIONS)


@pytest.fixture(scope="session")
def local_run(folder, tmp_path_factory):
    out = tmp_path_factory.mktemp("local") / "out"
    return run_folder(folder, out, "--workers", 2), out


@pytest.fixture(scope="session")
def dask_run(folder, tmp_path_factory):
    out = tmp_path_factory.mktemp("dask") / "out"
    return run_folder(folder, out, "--scheduler", "local:2"), out


def check_batch(proc, out, folder, references):
    assert proc.returncode == 1, proc.stdout + proc.stderr  # some files failed
    by_input = last_records(out)
    assert len(records(out)) == 20 and len(by_input) == 20
    for source in folder["good"]:
        record = by_input[source]
        assert record["status"] == "ok", record
        produced = output_of(folder["root"], out, source)
        assert produced.read_bytes() == references[source], source
        assert record["output_size"] == produced.stat().st_size
        assert record["vertices_before"] > 0 and record["vertices_after"] > 0
        assert record["quality_after"]["vertices"] == record["vertices_after"]
        assert 0 < record["quality_after"]["min_angle_deg"] < 60
        assert record["seconds"] > 0 and record["peak_memory_bytes"] > 1_000_000
    failed = {**folder["bad"], folder["slow"]:
              f"exceeded the time limit of {batch_folder.TIME_LIMIT_S:g} s"}
    for source, message in failed.items():
        record = by_input[source]
        assert record["status"] == "failed" and message in record["message"], record
        assert not output_of(folder["root"], out, source).exists()
        assert str(source) in proc.stdout  # the summary names it
    expected = sorted([output_of(folder["root"], out, s).relative_to(out) for s in folder["good"]]
                      + [pathlib.Path("manifest.jsonl")])
    assert files_in(out) == expected  # no partial file, nothing of the failed ones
    assert "16 of 20 files remeshed" in proc.stdout


def test_two_local_workers_remesh_the_folder_as_esr_remesh_does(local_run, folder, references):
    proc, out = local_run
    check_batch(proc, out, folder, references)


def test_a_dask_local_cluster_remeshes_the_folder_as_esr_remesh_does(dask_run, folder,
                                                                      references):
    proc, out = dask_run
    check_batch(proc, out, folder, references)


def test_a_rerun_does_nothing_and_says_so(local_run, folder):
    proc, out = local_run
    before = (out / "manifest.jsonl").read_text()
    stamps = {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
    again = run_folder(folder, out, "--workers", 2)
    assert again.returncode == 1  # the failed files are still failed
    assert "nothing to do" in again.stdout
    assert "skipped 16 done and 4 failed" in again.stdout
    assert (out / "manifest.jsonl").read_text() == before
    assert {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()} == stamps


def test_a_changed_input_is_run_again(folder, references, tmp_path):
    source = folder["root"] / "helmet.off"
    library = tmp_path / "library"
    library.mkdir()
    shutil.copy(source, library / "helmet.off")
    out = tmp_path / "out"
    assert batch(library, out, *OPTIONS).returncode == 0
    (library / "helmet.off").write_bytes(source.read_bytes() + b"\n")  # same mesh, new file
    again = batch(library, out, *OPTIONS)
    assert again.returncode == 0 and "1 of 1 files remeshed" in again.stdout
    assert (out / "helmet.off").read_bytes() == references[source]
    forced = batch(library, out, "--force", *OPTIONS)
    assert forced.returncode == 0 and "1 of 1 files remeshed" in forced.stdout
    assert len(records(out)) == 3


def esr_remesh_processes(out):
    """{pid: (parent pid, command line)} of the esr-remesh runs writing into `out`."""
    found = {}
    for entry in pathlib.Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            argv = (entry / "cmdline").read_bytes().split(b"\0")
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        words = [a.decode(errors="replace") for a in argv if a]
        if words and words[0].endswith("esr-remesh") and any(str(out) in w for w in words):
            parent = int(stat.rsplit(")", 1)[1].split()[1])
            found[int(entry.name)] = (parent, words)
    return found


def kill_during(command, out, name, pick_victim):
    """Starts `command`, and once the run of `name` is under way kills pick_victim(pid, parent)
    with SIGKILL; returns the finished process and the killed pid."""
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + FIND_PROCESS_TIMEOUT_S
    victim = None
    while victim is None and time.monotonic() < deadline and proc.poll() is None:
        for pid, (parent, words) in esr_remesh_processes(out).items():
            if any(w.endswith(f"/{name}") for w in words):
                victim = pick_victim(pid, parent)
                os.kill(victim, signal.SIGKILL)
                break
        time.sleep(0.02)
    stdout, stderr = proc.communicate(timeout=RUN_TIMEOUT_S)
    assert victim is not None, f"no run of {name} was seen\n{stdout}\n{stderr}"
    return proc, stdout, stderr


@pytest.fixture
def good_only(folder, tmp_path):
    """The eleven unscaled models: a batch with nothing to fail."""
    library = tmp_path / "library"
    library.mkdir()
    for name in batch_folder.MODELS:
        shutil.copy(folder["root"] / f"{name}.off", library / f"{name}.off")
    return library


def check_complete(library, out, folder, references):
    for name in batch_folder.MODELS:
        assert (out / f"{name}.off").read_bytes() == references[folder["root"] / f"{name}.off"]
    assert files_in(out) == sorted([pathlib.Path(f"{n}.off") for n in batch_folder.MODELS]
                                   + [pathlib.Path("manifest.jsonl")])
    assert all(r["status"] == "ok" for r in last_records(out).values())


def test_a_local_worker_killed_in_the_middle_is_run_again(good_only, folder, references, tmp_path):
    out = tmp_path / "out"
    command = [str(ESR_BATCH), str(good_only), str(out), "--workers", "2", *OPTIONS]
    proc, stdout, stderr = kill_during(command, out, "cow.off", lambda pid, parent: pid)
    assert proc.returncode == 0, stdout + stderr
    assert "again: " in stderr and "cow.off (its process was killed by SIGKILL)" in stderr
    check_complete(good_only, out, folder, references)
    assert last_records(out)[good_only / "cow.off"]["attempt"] == 2


def test_a_dask_worker_killed_in_the_middle_loses_no_file(good_only, folder, references,
                                                          tmp_path):
    out = tmp_path / "out"
    command = [str(ESR_BATCH), str(good_only), str(out), "--scheduler", "local:2", *OPTIONS]
    # the parent of an esr-remesh run is the Dask worker process that runs its task
    proc, stdout, stderr = kill_during(command, out, "cow.off", lambda pid, parent: parent)
    assert proc.returncode == 0, stdout + stderr
    check_complete(good_only, out, folder, references)


@pytest.mark.parametrize("args, message", [
    (("{missing}", "{out}", *OPTIONS), "is neither a folder, a file nor a glob pattern"),
    (("{lib}", "{out}", "--target-vertices", "0"), "--target-vertices must be > 0"),
    (("{lib}", "{out}", "--contrast", "1"), "give --target-vertices N"),
    (("{lib}", "{out}", *OPTIONS, "--bogus"), "unknown option '--bogus'"),
    (("{lib}", "{out}", *OPTIONS, "--quality", "fast"),
     "--quality must be one of draft, balanced, best, got 'fast'"),
    (("{lib}", "{out}", *OPTIONS, "--stats-json", "s.json"), "--stats-json names one file"),
    (("{lib}", "{out}", *OPTIONS, "--workers", "0"), "--workers needs a number >= 1"),
    (("{lib}", "{out}", *OPTIONS, "--time-limit", "0"), "--time-limit needs seconds > 0"),
    (("{lib}", "{out}", *OPTIONS, "--scheduler", "nowhere"), "give tcp://HOST:PORT or local:N"),
    (("{lib}", "{out}", *OPTIONS, "--scheduler", "local:0"), "local:N needs a number"),
    (("--workers", "2", "{lib}", "{out}"), "give IN and OUT first"),
    (("{empty}", "{out}", *OPTIONS), "no mesh files"),
])
def test_bad_arguments_exit_2_before_anything_runs(tmp_path, folder, args, message):
    empty = tmp_path / "empty"
    empty.mkdir()
    places = {"missing": tmp_path / "missing", "out": tmp_path / "out",
              "lib": folder["root"] / "bad", "empty": empty}
    proc = batch(*[a.format(**{k: str(v) for k, v in places.items()}) for a in args])
    assert proc.returncode == 2 and message in proc.stderr, proc.stderr
    assert not (tmp_path / "out").exists()


def test_the_quality_preset_reaches_every_run(folder, references, tmp_path):
    helmet = folder["root"] / "helmet.off"
    draft = tmp_path / "draft_by_cli.off"
    r = subprocess.run([str(BUILD / "bin" / "esr-remesh"), str(helmet), str(draft), *OPTIONS,
                        "--quality", "draft"], capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "out"
    proc = batch(helmet, out, *OPTIONS, "--quality", "draft")
    assert proc.returncode == 0, proc.stderr
    made = (out / "helmet.off").read_bytes()
    assert made == draft.read_bytes() and made != references[helmet]


def test_globs_and_list_files_choose_the_inputs(folder, references, tmp_path):
    root = folder["root"]
    listed = tmp_path / "inputs.txt"
    listed.write_text(f"# two files\n{root / 'helmet.off'}\n\n{root / 'scaled' / 'rotor_x3.stl'}\n")
    out = tmp_path / "from_list"
    assert batch(listed, out, *OPTIONS).returncode == 0
    # the common folder of the listed files is the root of the outputs
    assert (out / "helmet.off").read_bytes() == references[root / "helmet.off"]
    assert (out / "scaled" / "rotor_x3.stl").read_bytes() == references[root / "scaled" / "rotor_x3.stl"]
    out = tmp_path / "from_glob"
    proc = batch(f"{root}/scaled/*.obj", out, *OPTIONS)
    assert proc.returncode == 0, proc.stderr
    assert files_in(out) == [pathlib.Path("cow_x10.obj"), pathlib.Path("knot1_x0.5.obj"),
                             pathlib.Path("manifest.jsonl")]
