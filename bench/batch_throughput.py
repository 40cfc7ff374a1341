#!/usr/bin/python3
"""Files per minute of esr-batch with 1 and 2 local workers (and, with --dask, a 2-worker Dask
LocalCluster) on the test folder of tests/python/batch_folder.py: 20 meshes, 16 good, 3 bad,
one stopped at the time limit, all at the test's target.

    /usr/bin/python3 bench/batch_throughput.py [--build build] [--repeats 1] [--dask]

Each run starts from an empty output folder; its time is the whole esr-batch process. Prints
one line per run, the ratio of the 2-worker rate to the 1-worker rate, and the load average
before and after: the rate counts wall-clock time, so it means something only on a machine
doing nothing else (a measurement, not a test).
"""
import argparse
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
import batch_folder  # noqa: E402


def load_average():
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def run(esr_batch, folder, out, extra):
    shutil.rmtree(out, ignore_errors=True)
    start = time.monotonic()
    proc = subprocess.run([str(esr_batch), str(folder), str(out), "--time-limit",
                           str(batch_folder.TIME_LIMIT_S), *extra, "--target-vertices",
                           str(batch_folder.TARGET)], capture_output=True, text=True)
    seconds = time.monotonic() - start
    if proc.returncode not in (0, 1):
        raise SystemExit(f"esr-batch failed ({proc.returncode}): {proc.stderr}")
    return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", type=pathlib.Path, default=ROOT / "build")
    parser.add_argument("--models", type=pathlib.Path, default=ROOT.parent / "shared" / "models")
    parser.add_argument("--repeats", type=int, default=1, help="runs of each; the fastest counts")
    parser.add_argument("--dask", action="store_true", help="also a 2-worker Dask LocalCluster")
    args = parser.parse_args()
    esr_batch = args.build / "bin" / "esr-batch"
    with tempfile.TemporaryDirectory(prefix="esr-batch-bench-") as scratch:
        folder = pathlib.Path(scratch) / "library"
        made = batch_folder.make(folder, args.models)
        files = len(made["good"]) + len(made["bad"]) + 1
        print(f"batch_throughput: {files} files ({len(made['good'])} good), target "
              f"{batch_folder.TARGET}, time limit {batch_folder.TIME_LIMIT_S:g} s; "
              f"load average {load_average()}")
        runs = [("1 worker", ["--workers", "1"]), ("2 workers", ["--workers", "2"])]
        if args.dask:
            runs.append(("Dask local:2", ["--scheduler", "local:2"]))
        rates = {}
        for name, extra in runs:
            best = min(run(esr_batch, folder, pathlib.Path(scratch) / "out", extra)
                       for _ in range(args.repeats))
            rates[name] = files / best * 60.0
            print(f"  {name:13s} {best:7.1f} s  {rates[name]:6.1f} files/min")
        print(f"  2 workers / 1 worker: {rates['2 workers'] / rates['1 worker']:.2f}; "
              f"load average {load_average()}")


if __name__ == "__main__":
    main()
