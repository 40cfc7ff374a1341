"""The command line of esr-batch: IN and OUT first, then esr-batch's own options (below), then
any of esr-remesh's, which go unchanged to every file's run. Before anything runs, esr-remesh
--check judges those options, so a bad one stops the batch at once (exit 2) with esr-remesh's
own message, and an option esr-remesh gains is one esr-batch has.

Exit status: 0 every file remeshed (now or by an earlier run), 1 some failed (the summary names
each with its reason), 2 bad arguments, 130 interrupted."""
import argparse
import os
import subprocess
import sys
import time

from esr_batch import dask_pool, inputs, job as job_runner, local_pool, manifest, mesh_size
from esr_batch.progress import Progress, duration

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130
DEFAULT_TIME_LIMIT_S = 3600.0
DEFAULT_RETRIES = 2
# esr-remesh options that name one file's side files: they mean nothing for a whole batch
PER_FILE_OPTIONS = ("--stats-json", "--features-out", "--density-weights", "--stats", "--check",
                    "--samples", "--compact")

USAGE = "esr-batch IN OUT [esr-batch options] [esr-remesh options: --target-vertices N ...]"
DESCRIPTION = """\
Remeshes every mesh file of IN into OUT, each file in its own process. IN is a folder
(searched recursively), a glob pattern ("lib/**/*.obj", quoted), a list file (one path a line)
or one mesh. Results keep their path relative to IN and their format (OFF, OBJ, PLY, STL by
esr-remesh; .blend, .glb, .gltf as .glb, .fbx by Blender). A manifest (JSON lines) records each
file; a rerun skips the files it already did and those that failed (see --force,
--retry-failed). Every option not listed here is esr-remesh's (esr-remesh --help)."""


class UsageError(ValueError):
    pass


def parser():
    p = argparse.ArgumentParser(prog="esr-batch", usage=USAGE, description=DESCRIPTION,
                                allow_abbrev=False, add_help=False,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--help", "-h", action="store_true", help="this text")
    p.add_argument("--workers", type=int, metavar="N",
                   help="files at once on this machine (default: one per core, fewer while the "
                        "core's memory estimates of the running files would not fit)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on Dask: tcp://HOST:8786 (a running scheduler) or local:N (a "
                        "LocalCluster of N workers here)")
    p.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT_S, metavar="S",
                   help=f"seconds one file may take before it is killed and failed "
                        f"(default {DEFAULT_TIME_LIMIT_S:g})")
    p.add_argument("--retries", type=int, default=DEFAULT_RETRIES, metavar="K",
                   help="runs again of a file whose process someone else killed (a lost "
                        f"worker, the out-of-memory killer; default {DEFAULT_RETRIES})")
    p.add_argument("--force", action="store_true", help="run every file, done or not")
    p.add_argument("--retry-failed", action="store_true",
                   help="run again the files that failed before (the done ones stay skipped)")
    p.add_argument("--manifest", metavar="FILE",
                   help=f"the manifest to append to (default OUT/{manifest.NAME})")
    return p


def parse(argv):
    """(namespace, pass-through options); raises UsageError."""
    p = parser()
    if any(a in ("--help", "-h") for a in argv):
        return None, p.format_help()
    if len(argv) < 2 or argv[0].startswith("-") or argv[1].startswith("-"):
        raise UsageError("give IN and OUT first")
    try:
        args, rest = p.parse_known_args(argv[2:])
    except SystemExit:  # argparse has printed its message
        raise UsageError("see esr-batch --help")
    args.source, args.out = argv[0], argv[1]
    for option in rest:
        if option.split("=", 1)[0] in PER_FILE_OPTIONS:
            raise UsageError(f"{option} names one file's side file: esr-batch writes the "
                             "statistics of every file into its manifest")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers needs a number >= 1, got {args.workers}")
    if args.workers is not None and args.scheduler:
        raise UsageError("--workers is for this machine; with --scheduler give local:N")
    if not args.time_limit > 0:
        raise UsageError(f"--time-limit needs seconds > 0, got {args.time_limit:g}")
    if args.retries < 0:
        raise UsageError(f"--retries needs a number >= 0, got {args.retries}")
    if args.scheduler:
        dask_pool.parse(args.scheduler)  # SchedulerError is a ValueError: exit 2
    return args, tuple(rest)


def check_options(options):
    """esr-remesh --check on the pass-through options: its message when they are bad."""
    program = job_runner.esr_remesh_program()
    try:
        r = subprocess.run([program, "--check", *options], capture_output=True, text=True,
                           timeout=60)
    except OSError as exc:
        return f"cannot run {program}: {exc} (set ESR_REMESH)"
    if r.returncode == 0:
        return None
    return r.stderr.strip().splitlines()[0] if r.stderr.strip() else f"exit status {r.returncode}"


def target_of(options):
    """The --target-vertices value among the options, or 0 (for the memory estimate)."""
    for flag, value in zip(options, options[1:]):
        if flag == "--target-vertices" and value.isdigit():
            return int(value)
    return 0


def estimates(jobs, options):
    """The core's memory estimate of each job in bytes (0 when unknown: Blender's formats, or
    without esr_native, when only the core count limits what runs at once)."""
    try:
        import esr_native
    except ImportError:
        return [0] * len(jobs), "esr_native is not importable: files are not held back by memory"
    target = target_of(options)
    out = []
    for job in jobs:
        size = None if job.uses_blender else mesh_size.estimate(job.input)
        out.append(esr_native.memory_estimate(size.triangles, max(target, size.vertices))
                   if size else 0)
    return out, None


def summary(out, records, skipped_done, skipped_failed, seconds):
    ran_ok = sum(r["status"] == "ok" for r in records)
    failed = [r for r in records if r["status"] != "ok"] + skipped_failed
    lines = []
    if records:
        rate = len(records) / max(seconds, 1e-9) * 60.0
        lines.append(f"esr-batch: {ran_ok} of {len(records)} files remeshed into {out} in "
                     f"{duration(seconds)} ({rate:.1f} files/min)")
    else:
        lines.append(f"esr-batch: nothing to do in {out}")
    if skipped_done or skipped_failed:
        lines.append(f"esr-batch: skipped {len(skipped_done)} done and {len(skipped_failed)} "
                     "failed by an earlier run (--force runs all, --retry-failed the failed)")
    if failed:
        lines.append(f"esr-batch: {len(failed)} failed:")
        lines += [f"  {r['input']}: {r['message']}" for r in failed]
    return "\n".join(lines)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        args, options = parse(argv)
        if args is None:
            print(options)
            return EXIT_OK
        items = inputs.find(args.source, args.out)
        if any(not item.uses_blender for item in items):
            problem = check_options(options)
            if problem:
                raise UsageError(f"bad esr-remesh options: {problem}")
    except (UsageError, ValueError) as exc:
        print(f"esr-batch: {exc}", file=sys.stderr)
        return EXIT_USAGE

    out = os.path.abspath(args.out)
    manifest_path = args.manifest or os.path.join(out, manifest.NAME)
    earlier = manifest.read(manifest_path)
    jobs, skipped_done, skipped_failed = [], [], []
    for item in items:
        job = job_runner.Job(str(item.input), str(item.output), options, args.time_limit,
                             item.uses_blender)
        before = None if args.force else manifest.previous_outcome(earlier, job)
        if before == "done":
            skipped_done.append(earlier[job.output])
        elif before == "failed" and not args.retry_failed:
            skipped_failed.append(earlier[job.output])
        else:
            jobs.append(job)

    records = []
    start = time.monotonic()
    if jobs:
        writer = manifest.Writer(manifest_path)
        progress = Progress(len(jobs))

        def on_record(record):
            writer.write(record)
            records.append(record)
            progress.file_done(record)

        try:
            if args.scheduler:
                dask_pool.run(jobs, args.scheduler, args.retries, on_record, progress.note)
            else:
                sizes, note = estimates(jobs, options)
                if note:
                    progress.note(f"esr-batch: {note}")
                workers = args.workers or local_pool.cores()
                local_pool.run(jobs, sizes, workers, args.retries, on_record, progress.note)
        except KeyboardInterrupt:
            progress.close()
            print(f"esr-batch: interrupted after {len(records)} of {len(jobs)} files; "
                  "a rerun goes on from there", file=sys.stderr)
            return EXIT_INTERRUPTED
        finally:
            writer.close()
        progress.close()
    print(summary(out, records, skipped_done, skipped_failed, time.monotonic() - start))
    failed = skipped_failed or any(r["status"] != "ok" for r in records)
    return EXIT_FAILED if failed else EXIT_OK
