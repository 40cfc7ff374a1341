"""One file in its own process: the job runner that every pool (this machine's, Dask's workers)
calls, for the core's formats (esr-remesh) and Blender's (batch_remesh.py in `blender -b`).

A crash, a memory blow-up or a hang of one file ends its process, never the caller: the
process is killed at the time limit, its peak memory read from the kernel (wait4), and its
output written beside the final name and renamed only once the run succeeded, so OUT never
holds half a file. Killed children never outlive the caller either: each run starts under
`setpriv --pdeathsig KILL` when the system has it, so a worker that dies takes its run along.

The programs are found, on the machine that runs the job:
  esr-remesh    $ESR_REMESH, else bin/esr-remesh of the build this package sits in
                (build/python/esr_batch -> build/bin), else esr-remesh on PATH;
  Blender       $ESR_BLENDER, else blender on PATH;
  the script    $ESR_BLENDER_SCRIPT: addon/batch_remesh.py (build/bin/esr-batch sets it).
"""
import json
import os
import pathlib
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import uuid
import dataclasses
from dataclasses import dataclass

HERE = pathlib.Path(__file__).resolve().parent
# A failure's message: the last line on stderr from esr-remesh or batch_remesh.py (Blender
# prints its own lines around it), else the last few lines
MESSAGE_PREFIXES = ("esr-remesh:", "batch_remesh:")
MESSAGE_LINES = 3


@dataclass(frozen=True)
class Job:
    input: str            # absolute paths: Dask workers see the same storage
    output: str
    options: tuple        # passed unchanged to esr-remesh (or batch_remesh.py)
    time_limit_s: float
    uses_blender: bool = False
    attempt: int = 1


def again(job):
    """The next attempt of `job` (after its process was killed by someone else)."""
    return dataclasses.replace(job, attempt=job.attempt + 1)


@dataclass
class Outcome:
    """What one run gave: a manifest record, and whether the pool may run it again (its process
    was killed by a signal nobody here sent: a lost worker, the kernel's out-of-memory killer)."""
    record: dict
    may_retry: bool = False


def esr_remesh_program():
    given = os.environ.get("ESR_REMESH")
    if given:
        return given
    beside = HERE.parents[1] / "bin" / "esr-remesh"
    if beside.exists():
        return str(beside)
    return shutil.which("esr-remesh") or "esr-remesh"


def blender_command(script):
    blender = os.environ.get("ESR_BLENDER") or shutil.which("blender") or "blender"
    return [blender, "-b", "--factory-startup", "-noaudio", "--python", script, "--"]


def partial_path(output):
    """A hidden name beside `output`, with its extension (the writers choose the format by it)."""
    output = pathlib.Path(output)
    return output.with_name(f".{output.name}.{uuid.uuid4().hex[:12]}.partial{output.suffix}")


def command(job, partial, stats_path):
    if job.uses_blender:
        script = os.environ.get("ESR_BLENDER_SCRIPT")
        if not script:
            raise FileNotFoundError("set ESR_BLENDER_SCRIPT to addon/batch_remesh.py to remesh "
                                    f"{pathlib.Path(job.input).suffix} files")
        head = blender_command(script)
    else:
        head = [esr_remesh_program()]
    run = [*head, job.input, str(partial), *job.options, "--stats-json", str(stats_path)]
    setpriv = shutil.which("setpriv")
    return [setpriv, "--pdeathsig", "KILL", "--", *run] if setpriv else run


def _quality(stats):
    """The quality columns of a stats dict (its histogram and input report left out)."""
    return {k: v for k, v in stats.items() if k not in ("valence_histogram", "input")}


def new_record(job, started=None):
    """A failed record of `job` with nothing measured yet (run_job fills it in)."""
    path = pathlib.Path(job.input)
    stat = path.stat() if path.exists() else None
    return {"input": job.input, "output": job.output, "status": "failed", "message": "",
            "vertices_before": None, "vertices_after": None,
            "quality_before": None, "quality_after": None,
            "seconds": None, "peak_memory_bytes": None, "attempt": job.attempt,
            "options": list(job.options), "time_limit_s": job.time_limit_s,
            "input_size": stat.st_size if stat else None,
            "input_mtime_ns": stat.st_mtime_ns if stat else None,
            "output_size": None, "started": started}


def _read_stats(stats_path, record):
    stats = json.loads(pathlib.Path(stats_path).read_text())
    objects = stats.get("objects")  # batch_remesh.py: one entry per mesh object of the file
    if objects is None:
        before, after = stats["quality_before"], stats["quality_after"]
        record["vertices_before"], record["vertices_after"] = before["vertices"], after["vertices"]
        record["quality_before"], record["quality_after"] = _quality(before), _quality(after)
        return
    record["vertices_before"] = sum(o["quality_before"]["vertices"] for o in objects.values())
    record["vertices_after"] = sum(o["quality_after"]["vertices"] for o in objects.values())
    record["quality_before"] = {n: _quality(o["quality_before"]) for n, o in objects.items()}
    record["quality_after"] = {n: _quality(o["quality_after"]) for n, o in objects.items()}


def _message(stderr_file):
    stderr_file.seek(0)
    lines = [line.strip() for line in stderr_file.read().decode("utf-8", "replace").splitlines()]
    lines = [line for line in lines if line and not line.startswith("usage:")]
    ours = [line for line in lines if line.startswith(MESSAGE_PREFIXES)]
    return ours[-1] if ours else " / ".join(lines[-MESSAGE_LINES:])


def _wait(process, time_limit_s):
    """Waits for `process`, killing it at the time limit: (status, rusage, timed_out)."""
    timed_out = threading.Event()

    def kill():
        timed_out.set()
        try:
            process.kill()
        except ProcessLookupError:
            pass

    timer = threading.Timer(time_limit_s, kill)
    timer.start()
    try:
        _, status, usage = os.wait4(process.pid, 0)  # Python retries it after a signal (PEP 475)
    finally:
        timer.cancel()
    process.returncode = os.waitstatus_to_exitcode(status)  # Popen must not wait again
    return process.returncode, usage, timed_out.is_set()


def run_job(job):
    """Runs one file; returns an Outcome (never raises for anything the file or run did)."""
    started = time.time()
    record = new_record(job, started)
    output = pathlib.Path(job.output)
    partial = partial_path(output)
    clock = time.monotonic()
    try:
        output.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(prefix="esr-batch-") as scratch, \
                tempfile.TemporaryFile() as stderr:
            stats_path = pathlib.Path(scratch) / "stats.json"
            process = subprocess.Popen(command(job, partial, stats_path), stdin=subprocess.DEVNULL,
                                       stdout=subprocess.DEVNULL, stderr=stderr)
            code, usage, timed_out = _wait(process, job.time_limit_s)
            record["seconds"] = round(time.monotonic() - clock, 3)
            record["peak_memory_bytes"] = usage.ru_maxrss * 1024  # kB on Linux
            if timed_out:
                record["message"] = f"exceeded the time limit of {job.time_limit_s:g} s"
                return Outcome(record)
            if code < 0:
                name = signal.Signals(-code).name
                record["message"] = f"its process was killed by {name}"
                return Outcome(record, may_retry=True)
            if code != 0:
                record["message"] = _message(stderr) or f"exit status {code}"
                return Outcome(record)
            if not partial.exists() or partial.stat().st_size == 0:
                record["message"] = "the run succeeded but wrote no output"
                return Outcome(record)
            _read_stats(stats_path, record)
            record["output_size"] = partial.stat().st_size
            os.replace(partial, output)
            record["status"] = "ok"
            return Outcome(record)
    except (OSError, ValueError, KeyError) as exc:
        record["message"] = f"{type(exc).__name__}: {exc}"
        return Outcome(record)
    finally:
        partial.unlink(missing_ok=True)
