#!/usr/bin/python3
"""Benchmark esr-remesh against CGAL's isotropic remeshing at the same vertex count.

For every model both remeshers run as whole processes (read, remesh, write), and both outputs are
measured by the same code: ``esr-remesh --stats ORIGINAL OUTPUT`` (the paper's Table 1 measures). The paper's
Table 1 row is printed beside them where it exists. See bench/README.md.

    /usr/bin/python3 bench/run_benchmark.py [--models cow,feline] [--json results.json]
"""

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections import namedtuple
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_MODELS_DIR = REPO_ROOT.parent / "shared" / "models"
DEFAULT_ESR = REPO_ROOT / "build" / "bin" / "esr-remesh"
BENCH_BUILD_DIR = REPO_ROOT / "build-bench"
DEFAULT_CGAL = BENCH_BUILD_DIR / "esr-cgal-remesh"
PAPER_MODEL_SECONDS = 1.0  # the speed target: each paper model in under 1 s (whole process)

# (model, target vertex count); None = the input's own vertex count.
# The first six are the paper's Table 1 targets.
MODELS = [
    ("cow", 4551),
    ("helmet", 2728),
    ("triceratops", 2758),
    ("fandisk", 5135),
    ("horse", 5695),
    ("feline", 10825),
    ("camel", None),
    ("elephant", None),
    ("mushroom", None),             # open: one boundary loop
    ("elephant-with-holes", None),  # open: 106 boundary loops
    ("blobby_3cc", None),           # 3 components, open
]

# Surazhsky & Gotsman 2003, Table 1: vertices, irregular %, min angle, mean min angle,
# Hausdorff / bbox diagonal (x 1e-3), seconds (their 2003 machine, not comparable in time).
PAPER_TABLE1 = {
    "cow": (4551, 9.5, 8.1, 48.8, 5.8, 8.2),          # "Cow (a)"
    "feline": (10825, 13.8, 7.4, 48.3, 6.4, 74.0),
    "horse": (5695, 10.3, 9.1, 50.1, 6.1, 28.4),
    "triceratops": (2758, 13.3, 5.6, 42.2, 8.4, 12.3),
    "fandisk": (5135, 8.43, 16.8, 49.1, 0.4, 17.3),   # paper's input had 5,051 V, ours 6,475
    "helmet": (2728, 6.08, 14.8, 47.8, 8.9, 17.7),
}

VERTEX_TOLERANCE_RATIO = 0.01  # CGAL's count must be within 1 % of the target
MAX_CALIBRATION_RUNS = 8


# ---------------------------------------------------------------------------------------------
# input


def read_off(path):
    """Vertices (n, 3) and triangles (m, 3) of an ASCII OFF file; polygons are fanned."""
    with open(path, "r", encoding="ascii", errors="replace") as f:
        tokens_per_line = []
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                tokens_per_line.append(line.split())
    if not tokens_per_line or not tokens_per_line[0][0].endswith("OFF"):
        raise ValueError(f"{path}: not an OFF file")
    header = tokens_per_line[0][1:]  # counts may follow "OFF" on the same line
    rows = iter(tokens_per_line[1:])
    if not header:
        header = next(rows)
    vertex_count, face_count = int(header[0]), int(header[1])
    points = np.array([[float(t) for t in next(rows)[:3]] for _ in range(vertex_count)])
    triangles = []
    for _ in range(face_count):
        row = next(rows)
        k = int(row[0])
        ids = [int(t) for t in row[1:1 + k]]
        triangles.extend((ids[0], ids[i], ids[i + 1]) for i in range(1, k - 1))
    return points, np.array(triangles, dtype=np.int64).reshape(-1, 3)


def surface_area(points, triangles):
    a, b, c = (points[triangles[:, i]] for i in range(3))
    return 0.5 * float(np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())


# ---------------------------------------------------------------------------------------------
# processes


Run = namedtuple("Run", "returncode stdout stderr seconds cpu_seconds")


def children_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_timed(cmd, timeout_s):
    """One whole process: exit status (None if it never ran to the end), output, wall-clock
    seconds, and its user + system CPU seconds (which a busy machine inflates less)."""
    cpu_start = children_cpu_seconds()
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return Run(None, "", f"timed out after {timeout_s:g} s", time.perf_counter() - start, 0.0)
    except OSError as err:  # missing or not executable
        return Run(None, "", f"{cmd[0]}: {err.strerror}", time.perf_counter() - start, 0.0)
    seconds = time.perf_counter() - start
    return Run(proc.returncode, proc.stdout, proc.stderr, seconds,
               children_cpu_seconds() - cpu_start)


def run_best_of(cmd, timeout_s, repeats):
    """The fastest of `repeats` runs, stopping at the first failure."""
    best = None
    for _ in range(repeats):
        run = run_timed(cmd, timeout_s)
        if run.returncode != 0:
            return run
        if best is None or run.seconds < best.seconds:
            best = run
    return best


def set_arguments(args):
    """--quality NAME when given, and --set NAME=VALUE for every --set given to the benchmark
    (options and tuning values, which override the preset's)."""
    quality = ["--quality", args.quality] if args.quality else []
    return quality + [a for item in args.set for a in ("--set", item)]


def first_line(text, fallback="no message"):
    for line in text.splitlines():
        if line.strip():
            return line.strip()
    return fallback


def ensure_cgal_tool(cgal_path):
    """Builds esr-cgal-remesh into build-bench when the default binary is missing."""
    if cgal_path.exists():
        return
    if cgal_path != DEFAULT_CGAL:
        sys.exit(f"run_benchmark: {cgal_path} does not exist")
    print(f"building {cgal_path} (cmake -S bench -B {BENCH_BUILD_DIR.name}) ...", flush=True)
    configure = ["cmake", "-S", str(REPO_ROOT / "bench"), "-B", str(BENCH_BUILD_DIR),
                 "-DCMAKE_BUILD_TYPE=Release"]
    try:
        subprocess.run(["ninja", "--version"], capture_output=True, check=True)
        configure += ["-G", "Ninja"]
    except (OSError, subprocess.CalledProcessError):
        pass
    subprocess.run(configure, check=True)
    # two jobs at most: the machine is shared
    subprocess.run(["cmake", "--build", str(BENCH_BUILD_DIR), "-j", "2"], check=True)


def tool_version(path):
    run = run_timed([str(path), "--version"], 30)
    return first_line(run.stdout) if run.returncode == 0 else f"unknown ({first_line(run.stderr)})"


# ---------------------------------------------------------------------------------------------
# CGAL: calibrate L, then one timed run


def run_cgal(args, model_path, output_path, edge_length, repeats=1):
    cmd = [str(args.cgal), str(model_path), str(output_path),
           "--edge-length", repr(edge_length),
           "--iterations", str(args.cgal_iterations),
           "--feature-angle", str(args.cgal_feature_angle)]
    run = run_best_of(cmd, args.timeout, repeats)
    if run.returncode != 0:
        raise RuntimeError(first_line(run.stderr, f"exit status {run.returncode}"))
    report = json.loads(first_line(run.stdout))
    report["seconds_wall"] = run.seconds
    report["cpu_seconds"] = run.cpu_seconds
    return report


def calibrate_edge_length(args, model_path, target, area, scratch_path):
    """Edge length L whose CGAL output has target +- 1 % vertices, and the runs it took.

    Starts from the equilateral estimate (a mesh of N vertices has ~2N triangles of area
    sqrt(3)/4 L^2) and rescales by sqrt(V/N), since V ~ 1/L^2. The count is not exactly
    monotone in L, so once the target is bracketed a step that leaves the bracket is replaced by
    the bracket's geometric mean.
    """
    edge_length = math.sqrt(2.0 * area / (math.sqrt(3.0) * target))
    too_short, too_long = 0.0, math.inf  # L giving too many / too few vertices
    runs = []
    for _ in range(MAX_CALIBRATION_RUNS):
        vertex_count = run_cgal(args, model_path, scratch_path, edge_length)["vertices"]
        runs.append({"edge_length": edge_length, "vertices": vertex_count})
        if abs(vertex_count - target) <= VERTEX_TOLERANCE_RATIO * target:
            break
        if vertex_count > target:
            too_short = max(too_short, edge_length)
        else:
            too_long = min(too_long, edge_length)
        proposal = edge_length * math.sqrt(vertex_count / target)
        if not too_short < proposal < too_long:
            proposal = math.sqrt(too_short * too_long)
        edge_length = proposal
    best = min(runs, key=lambda r: abs(r["vertices"] - target))
    within = abs(best["vertices"] - target) <= VERTEX_TOLERANCE_RATIO * target
    return best["edge_length"], runs, within


# ---------------------------------------------------------------------------------------------
# metrics (the same code for both outputs)


def measure(args, model_path, output_path):
    """The esr-remesh --stats JSON of output_path against model_path."""
    cmd = [str(args.esr), "--stats", str(model_path), str(output_path), "--compact"]
    run = run_timed(cmd, args.timeout)
    if run.returncode != 0:
        raise RuntimeError(
            f"--stats failed: {first_line(run.stderr, f'exit status {run.returncode}')}")
    return json.loads(run.stdout)


TOPOLOGY_KEYS = ("genus", "components", "boundary_loops")
SEED_AVERAGED = ("irregular_percent", "min_angle_deg", "mean_min_angle_deg", "hausdorff_1e3")


def summarize(stats):
    other = stats["other"]
    return {
        "vertices": other["vertices"],
        "irregular_percent": other["irregular_percent"],
        "min_angle_deg": other["min_angle_deg"],
        "mean_min_angle_deg": other["mean_min_angle_deg"],
        "hausdorff_1e3": 1e3 * stats["distance"]["hausdorff_over_bbox_diag"],
        "topology": other["topology"],
        "topology_changes": {
            k: [stats["original"]["topology"][k], other["topology"][k]]
            for k in TOPOLOGY_KEYS
            if stats["original"]["topology"][k] != other["topology"][k]
        },
    }


# ---------------------------------------------------------------------------------------------
# one model


def bench_model(args, name, target, out_dir):
    model_path = args.models_dir / f"{name}.off"
    row = {"model": name, "target_vertices": target, "paper": None, "ours": None, "cgal": None}
    points, triangles = read_off(model_path)
    if target is None:
        target = len(points)
        row["target_vertices"] = target
    row["input_vertices"] = len(points)
    if name in PAPER_TABLE1:
        keys = ("vertices", "irregular_percent", "min_angle_deg", "mean_min_angle_deg",
                "hausdorff_1e3", "seconds")
        row["paper"] = dict(zip(keys, PAPER_TABLE1[name]))

    # ours: one whole-process run per seed; the quality columns are the means over the seeds,
    # the spread is kept beside them. Times come from the alternating runs below.
    ours_path = out_dir / f"{name}.ours.off"
    per_seed = []
    for seed in args.seeds:
        ours_path.unlink(missing_ok=True)  # a kept file from an earlier run must not be measured
        cmd = [str(args.esr), str(model_path), str(ours_path),
               "--target-vertices", str(target), "--seed", str(seed), *set_arguments(args)]
        run = run_timed(cmd, args.timeout)
        if run.returncode != 0 or not ours_path.exists():
            reason = (first_line(run.stderr, f"exit status {run.returncode}")
                      if run.returncode != 0 else "no output written")
            row["ours"] = {"available": False, "error": f"seed {seed}: {reason}"}
            break
        try:
            per_seed.append({"seed": seed, "seconds": run.seconds, "cpu_seconds": run.cpu_seconds,
                             **summarize(measure(args, model_path, ours_path))})
        except (RuntimeError, ValueError, KeyError) as exc:
            row["ours"] = {"available": False, "error": f"seed {seed}: output not measurable: {exc}"}
            break
    else:
        first = per_seed[0]
        ours = {"available": True, "seconds": first["seconds"], "cpu_seconds": first["cpu_seconds"],
                "topology": first["topology"], "per_seed": per_seed,
                "vertices": round(sum(r["vertices"] for r in per_seed) / len(per_seed)),
                "topology_changes": {k: v for r in per_seed for k, v in r["topology_changes"].items()}}
        for key in SEED_AVERAGED:
            ours[key] = sum(r[key] for r in per_seed) / len(per_seed)
        row["ours"] = ours

    # CGAL: calibration, then a run with the chosen L for the quality columns
    try:
        scratch_path = out_dir / f"{name}.cgal-calibration.off"
        edge_length, runs, within = calibrate_edge_length(
            args, model_path, target, surface_area(points, triangles), scratch_path)
        scratch_path.unlink(missing_ok=True)
        cgal_path = out_dir / f"{name}.cgal.off"
        report = run_cgal(args, model_path, cgal_path, edge_length)
        row["cgal"] = {"available": True, "edge_length": edge_length,
                       "calibration_runs": runs, "within_1_percent": within,
                       "seconds": report["seconds_wall"],
                       "cpu_seconds": report["cpu_seconds"],
                       "seconds_remesh_in_process": report["seconds_remesh"],
                       "sharp_edges": report.get("sharp_edges")}
        try:
            row["cgal"].update(summarize(measure(args, model_path, cgal_path)))
        except (RuntimeError, ValueError, KeyError) as exc:
            row["cgal"].update({"vertices": report["vertices"], "error": str(exc)})
    except (RuntimeError, ValueError, KeyError) as exc:
        row["cgal"] = {"available": False, "error": str(exc)}

    ours, cgal = row["ours"], row["cgal"]
    if ours.get("available") and cgal.get("available"):
        # the timed runs alternate, ours then CGAL, --repeats times, each keeping its fastest:
        # this machine's speed drifts by tens of percent within minutes, and both then drift
        # together
        timing_path = out_dir / f"{name}.timing.off"
        ours_cmd = [str(args.esr), str(model_path), str(timing_path),
                    "--target-vertices", str(target), "--seed", str(args.seeds[0]), *set_arguments(args)]
        ours_runs, cgal_runs = [], []
        try:
            for _ in range(args.repeats):
                run = run_timed(ours_cmd, args.timeout)
                if run.returncode != 0:
                    raise RuntimeError(first_line(run.stderr, f"exit status {run.returncode}"))
                ours_runs.append(run)
                cgal_runs.append(run_cgal(args, model_path, timing_path, cgal["edge_length"]))
        except (RuntimeError, ValueError, KeyError) as exc:
            row["timing_error"] = str(exc)
        timing_path.unlink(missing_ok=True)
        if ours_runs and len(cgal_runs) == len(ours_runs):
            fastest = min(ours_runs, key=lambda r: r.seconds)
            ours["seconds"], ours["cpu_seconds"] = fastest.seconds, fastest.cpu_seconds
            quick = min(cgal_runs, key=lambda r: r["seconds_wall"])
            cgal["seconds"], cgal["cpu_seconds"] = quick["seconds_wall"], quick["cpu_seconds"]
            cgal["seconds_remesh_in_process"] = quick["seconds_remesh"]
    row["time_ratio_ours_over_cgal"] = (
        ours["seconds"] / cgal["seconds"]
        if ours.get("available") and cgal.get("available") and cgal["seconds"] > 0 else None)
    return row


# ---------------------------------------------------------------------------------------------
# table

COLUMNS = ("model", "N", "method", "verts", "irreg%", "min°", "mean°", "H 1e-3", "sec",
           "ours/CGAL", "topology")
WIDTHS = (20, 6, 6, 6, 7, 6, 6, 7, 8, 9, 0)  # 0: last column, not padded
LEFT_ALIGNED = 3  # model, N and method read as labels


def format_cells(cells):
    out = []
    for i, (cell, width) in enumerate(zip(cells, WIDTHS)):
        out.append(cell.ljust(width) if i < LEFT_ALIGNED else cell.rjust(width))
    return "  ".join(out).rstrip()


def method_cells(result, with_topology=True):
    if result is None:
        return None
    if not result.get("available", True):
        return [f"not available ({result['error']})"]
    if "irregular_percent" not in result:
        return [str(result.get("vertices", "?")), f"metrics unavailable ({result.get('error')})"]
    cells = [str(result["vertices"]),
             f"{result['irregular_percent']:.1f}",
             f"{result['min_angle_deg']:.1f}",
             f"{result['mean_min_angle_deg']:.1f}",
             f"{result['hausdorff_1e3']:.1f}",
             f"{result['seconds']:.2f}"]
    if with_topology:
        changes = result["topology_changes"]
        topo = "same" if not changes else ", ".join(
            f"{k} {a}->{b}" for k, (a, b) in changes.items())
        cells.append(topo)
    return cells


def print_header():
    line = format_cells(list(COLUMNS))
    print(line)
    print("-" * max(len(line), 100))


def print_row(row):
    lines = []
    first = [row["model"], str(row["target_vertices"])]
    blank = ["", ""]
    for label, key in (("paper", "paper"), ("ours", "ours"), ("CGAL", "cgal")):
        result = row[key]
        if result is None:
            continue
        cells = method_cells(result, with_topology=(key != "paper"))
        lead = first if not lines else blank
        if len(cells) < 6:  # a message instead of numbers: "ours: not available (...)"
            prefix = "  ".join(c.ljust(w) for c, w in zip(lead, WIDTHS))
            lines.append(f"{prefix}  {label}: {' '.join(cells)}")
            continue
        ratio = ""
        if key == "ours" and row["time_ratio_ours_over_cgal"] is not None:
            ratio = f"{row['time_ratio_ours_over_cgal']:.2f}"
        topo = cells[6] if len(cells) > 6 else ""
        lines.append(format_cells(lead + [label] + cells[:6] + [ratio, topo]))
    ours = row["ours"]
    if ours and len(ours.get("per_seed", ())) > 1:
        seeds = ours["per_seed"]
        span = lambda k, f: f"{f.format(min(r[k] for r in seeds))}-{f.format(max(r[k] for r in seeds))}"
        lines.append(" " * (sum(WIDTHS[:LEFT_ALIGNED]) + 2 * LEFT_ALIGNED) +
                     f"ours: means of {len(seeds)} seeds; irreg {span('irregular_percent', '{:.1f}')}, "
                     f"min {span('min_angle_deg', '{:.1f}')}, mean {span('mean_min_angle_deg', '{:.1f}')}, "
                     f"H {span('hausdorff_1e3', '{:.1f}')}")
    cgal = row["cgal"]
    if cgal and cgal.get("available"):
        runs = cgal["calibration_runs"]
        note = (f"L = {cgal['edge_length']:.6g} after {len(runs)} calibration run(s)"
                f"{'' if cgal['within_1_percent'] else ' -- NOT within 1 % of N'}")
        lines.append(" " * (sum(WIDTHS[:LEFT_ALIGNED]) + 2 * LEFT_ALIGNED) + note)
    print("\n".join(lines), flush=True)


def target_checks(row):
    """The project's targets for one row, as (name, holds) pairs: the paper's columns met,
    half CGAL's irregular share, its mean min angle, 1.1 times its error, its time."""
    ours, paper, cgal = row["ours"], row["paper"], row["cgal"]
    have = lambda r: bool(r) and r.get("available", True) and "irregular_percent" in r
    checks = []
    if have(ours) and have(paper):
        checks += [("irr<=paper", ours["irregular_percent"] <= paper["irregular_percent"]),
                   ("min>=paper", ours["min_angle_deg"] >= paper["min_angle_deg"]),
                   ("mean>=paper", ours["mean_min_angle_deg"] >= paper["mean_min_angle_deg"]),
                   ("H<=paper", ours["hausdorff_1e3"] <= paper["hausdorff_1e3"]),
                   ("time<1s", ours["seconds"] < PAPER_MODEL_SECONDS)]
    if have(ours) and have(cgal):
        checks += [("irr<=CGAL/2", ours["irregular_percent"] <= 0.5 * cgal["irregular_percent"]),
                   ("mean>=CGAL", ours["mean_min_angle_deg"] >= cgal["mean_min_angle_deg"]),
                   ("H<=1.1CGAL", ours["hausdorff_1e3"] <= 1.1 * cgal["hausdorff_1e3"]),
                   ("time<=CGAL", row["time_ratio_ours_over_cgal"] is not None
                    and row["time_ratio_ours_over_cgal"] <= 1.0)]
    if have(ours):
        checks.append(("topology", not ours["topology_changes"]))
    return checks


def print_target_summary(rows):
    """One line per model: the targets that fail (paper columns only for the paper's models;
    fandisk's paper H is of another file)."""
    print("\ntargets: failing comparisons per model")
    for row in rows:
        checks = target_checks(row)
        if row["model"] == "fandisk":
            checks = [(n, ok) for n, ok in checks if n != "H<=paper"]
        failing = [n for n, ok in checks if not ok]
        held = len(checks) - len(failing)
        print(f"  {row['model']:<20} {held}/{len(checks)} hold"
              f"{'' if not failing else '; failing: ' + ', '.join(failing)}")


# ---------------------------------------------------------------------------------------------


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--models", help="comma-separated subset, e.g. cow,feline "
                        f"(default: all of {', '.join(n for n, _ in MODELS)})")
    parser.add_argument("--models-dir", type=Path, default=DEFAULT_MODELS_DIR)
    parser.add_argument("--esr", type=Path, default=DEFAULT_ESR, help="esr-remesh binary")
    parser.add_argument("--cgal", type=Path, default=DEFAULT_CGAL,
                        help="esr-cgal-remesh binary (built into build-bench if the default is "
                             "missing)")
    parser.add_argument("--json", type=Path, help="also write the rows as JSON to this file")
    parser.add_argument("--keep-outputs", type=Path,
                        help="write remeshed meshes here instead of a temporary directory")
    parser.add_argument("--cgal-iterations", type=int, default=5)
    parser.add_argument("--cgal-feature-angle", type=float, default=60.0, help="degrees")
    parser.add_argument("--repeats", type=int, default=1,
                        help="timed runs per remesher, alternating ours and CGAL's; the fastest "
                             "of each counts (default 1)")
    parser.add_argument("--timeout", type=float, default=1800.0, help="seconds per process")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="passed to every run of ours: an option or a tuning value "
                             "(native/esr/core/tuning.h), e.g. --set best_angle_passes=3")
    parser.add_argument("--quality", metavar="NAME",
                        help="passed to every run of ours: a preset of the sweep counts, draft, "
                             "balanced (the default) or best (esr-remesh --help)")
    parser.add_argument("--seeds", default="1,2,3,4,5,6,7,8",
                        help="our runs, one per seed; quality is their mean (default 1-8: a run "
                             "depends on its visiting order, which the seed picks, by up to a "
                             "point of irregular share, and min angle and Hausdorff error are one "
                             "face's and one point's: a change of one ulp in atan2 moved their "
                             "3-seed means by up to 3 deg and 0.4e-3)")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error(f"--repeats must be >= 1, got {args.repeats}")
    try:
        args.seeds = [int(x) for x in args.seeds.split(",") if x.strip()]
    except ValueError:
        parser.error(f"--seeds takes comma-separated integers, got {args.seeds!r}")
    if not args.seeds or min(args.seeds) < 0:
        parser.error("--seeds needs at least one seed >= 0")

    known = dict(MODELS)
    if args.models:
        names = [n.strip() for n in args.models.split(",") if n.strip()]
        unknown = [n for n in names if n not in known]
        if unknown:
            parser.error(f"unknown model(s) {', '.join(unknown)}; known: {', '.join(known)}")
        args.selected = [(n, known[n]) for n in names]
    else:
        args.selected = list(MODELS)
    missing = [n for n, _ in args.selected if not (args.models_dir / f"{n}.off").exists()]
    if missing:
        parser.error(f"not in {args.models_dir}: {', '.join(f'{n}.off' for n in missing)}")
    return args


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    ensure_cgal_tool(args.cgal)
    if not args.esr.exists():
        print(f"warning: {args.esr} not found: no metrics and no 'ours' column", file=sys.stderr)

    print(f"ours: {args.esr} ({tool_version(args.esr)}), quality {args.quality or 'balanced'}")
    print(f"CGAL: {args.cgal} ({tool_version(args.cgal)}), {args.cgal_iterations} iterations, "
          f"feature angle {args.cgal_feature_angle:g} deg, borders and sharp edges protected")
    print(f"models: {args.models_dir}; seconds = wall clock of one whole process "
          f"(read + remesh + write), fastest of {args.repeats} alternating runs (ours, CGAL, ...); "
          f"metrics by esr-remesh --stats for both")
    load = os.getloadavg()[0]
    if load > 0.5:
        print(f"note: load average {load:.2f} on {os.cpu_count()} CPUs before starting; "
              f"wall-clock times are inflated (the JSON also has CPU seconds)")
    print()
    print_header()

    rows = []
    with tempfile.TemporaryDirectory(prefix="esr-bench-") as tmp:
        out_dir = args.keep_outputs or Path(tmp)
        out_dir.mkdir(parents=True, exist_ok=True)
        for name, target in args.selected:
            row = bench_model(args, name, target, out_dir)
            rows.append(row)
            print_row(row)

    print_target_summary(rows)

    if args.json:
        args.json.write_text(json.dumps(
            {"esr": str(args.esr), "esr_version": tool_version(args.esr),
             "cgal": str(args.cgal), "cgal_version": tool_version(args.cgal),
             "cgal_iterations": args.cgal_iterations,
             "cgal_feature_angle_deg": args.cgal_feature_angle,
             "quality": args.quality or "balanced",
             "repeats": args.repeats, "cpu_count": os.cpu_count(),
             "load_average_at_start": load,
             "rows": rows}, indent=2) + "\n")
        print(f"\nwrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
