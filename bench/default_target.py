"""The default target measured: Blender's primitives and the samples at their own vertex count
and at floors of Min Vertices, with the quality and the distance to the input of each result.

    python3 build_addon.py      # stages the add-on in build-addon/staging
    blender -b --factory-startup -noaudio --python bench/default_target.py -- \
        [--floors 0,1000] [--seeds 1,2,3]

One line per object and floor, over the seeds: input and target vertex counts, the results'
counts, the mean irregular vertices %, the worst smallest angle, the mean smallest angle, the
worst two-sided Hausdorff distance to the input over its bounding-box diagonal, and whether
the topology (components, boundary loops, genus) was kept. docs/DESIGN.md ("The default
target") gives the run that chose the default.
"""
import argparse
import importlib.util
import pathlib
import sys

import bpy

ROOT = pathlib.Path(__file__).resolve().parents[1]
STAGED = ROOT / "build-addon" / "staging" / "explicit_remesh"
SAMPLES = {"cow": "cow", "fandisk": "fandisk", "open_mushroom": "mushroom"}
# Blender's primitives with the operators' own defaults: what a newcomer clicks first.
PRIMITIVES = {
    "cube": lambda: bpy.ops.mesh.primitive_cube_add(),
    "uv_sphere": lambda: bpy.ops.mesh.primitive_uv_sphere_add(),
    "ico_sphere": lambda: bpy.ops.mesh.primitive_ico_sphere_add(),
    "cylinder": lambda: bpy.ops.mesh.primitive_cylinder_add(),
    "cone": lambda: bpy.ops.mesh.primitive_cone_add(),
    "torus": lambda: bpy.ops.mesh.primitive_torus_add(),
    "monkey": lambda: bpy.ops.mesh.primitive_monkey_add(),
}


def load_addon():
    if not (STAGED / "__init__.py").exists():
        raise SystemExit(f"{STAGED} is missing: run `python3 build_addon.py` first")
    spec = importlib.util.spec_from_file_location(
        "explicit_remesh", STAGED / "__init__.py", submodule_search_locations=[str(STAGED)])
    package = importlib.util.module_from_spec(spec)
    sys.modules["explicit_remesh"] = package
    spec.loader.exec_module(package)
    package.register()
    return package


def objects_to_measure():
    """(label, make) pairs; make() leaves the scene with that one object active."""
    def primitive(add):
        def make():
            bpy.ops.wm.read_homefile(use_empty=True)
            add()
            return bpy.context.active_object
        return make

    def sample(file_name, object_name):
        def make():
            bpy.ops.wm.open_mainfile(filepath=str(ROOT / "blend_samples" / f"{file_name}.blend"))
            return bpy.data.objects[object_name]
        return make

    return ([(name, primitive(add)) for name, add in PRIMITIVES.items()]
            + [(name, sample(name, obj)) for name, obj in SAMPLES.items()])


def measure(package, obj, floor, seed):
    """The result's count, irregular %, smallest and mean smallest angle, Hausdorff distance
    over the bbox diagonal, and whether the topology was kept."""
    from explicit_remesh import api, conversion
    v0, f0 = conversion.read_positions(obj.data), conversion.read_triangles(obj.data)
    group = bpy.context.scene.esr_settings.density_group  # the cow's painted head, as the panel
    new = package.remesh_object(obj, target_vertices=max(len(v0), floor), density_group=group,
                                random_seed=seed)
    v1, f1 = conversion.read_positions(new.data), conversion.read_triangles(new.data)
    stats = api.native.mesh_stats(v0, f0, v1, f1)
    after, before = stats["other"], stats["original"]
    kept = all(after["topology"][k] == before["topology"][k]
               for k in ("components", "boundary_loops", "genus"))
    return (len(v1), after["irregular_percent"], after["min_angle_deg"],
            after["mean_min_angle_deg"], stats["distance"]["hausdorff_over_bbox_diag"], kept)


def summary_line(n, floor, runs):
    """Over the seeds: the results' counts, mean irregular %, worst smallest angle, mean of the
    mean smallest angles, worst Hausdorff distance, and the topology kept in every run."""
    counts = "/".join(str(r[0]) for r in runs)
    mean = lambda i: sum(r[i] for r in runs) / len(runs)  # noqa: E731
    return (f"{n:6d} {max(n, floor):6d} {counts:>16s} {mean(1):6.1f} "
            f"{min(r[2] for r in runs):6.1f} {mean(3):6.1f} {max(r[4] for r in runs):9.2e}  "
            f"{'yes' if all(r[5] for r in runs) else 'NO'}")


def main(argv):
    parser = argparse.ArgumentParser(prog="blender -b --python bench/default_target.py --")
    parser.add_argument("--floors", default="0,250,500,1000,2000,4000",
                        help="Min Vertices values to measure, comma-separated (0: the input's "
                             "count alone)")
    parser.add_argument("--seeds", default="42", help="random seeds, comma-separated")
    args = parser.parse_args(argv)
    floors = [int(x) for x in args.floors.split(",")]
    seeds = [int(x) for x in args.seeds.split(",")]
    package = load_addon()
    print(f"seeds {', '.join(map(str, seeds))}")
    print(f"{'object':13s} {'floor':>5s} {'input':>6s} {'target':>6s} {'results':>16s} "
          f"{'irr%':>6s} {'min':>6s} {'mean':>6s} {'hausdorff':>9s}  topology kept")
    for label, make in objects_to_measure():
        for floor in floors:
            obj = make()
            n = len(obj.data.vertices)
            if 0 < floor <= n:
                continue  # the floor does not act: the same run as at the input's count
            try:
                runs = [measure(package, make(), floor, seed) for seed in seeds]
                line = summary_line(n, floor, runs)
            except Exception as exc:  # reported, and the others go on
                line = f"FAILED: {type(exc).__name__}: {exc}"
            print(f"{label:13s} {floor:5d} {line}", flush=True)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
