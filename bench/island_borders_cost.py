"""What Keep Island Borders costs in regularity on a real UV map, through the add-on
(docs/DESIGN.md#carrying-attributes): the textured cow sample remeshed with the option on and
off, with its own cylindrical UV map (few islands) and with Smart UV Project's (many).

    blender -b --factory-startup -noaudio -P bench/island_borders_cost.py [-- --seeds 1,2,3]

Each run is api.remesh_object at the input's vertex count, Apply Modifiers off, the given
random seed; the numbers are the result's own stats (quality_after). One line per UV map,
option and seed (the map's islands, the constraint edges sent, irregular vertices %, min
angle, mean min angle), then per UV map the means over the seeds and the difference of the
irregular share. The add-on is staged from addon/ with build/python's module
(scripts/render_pictures.py's staged_addon).
"""
import argparse
import pathlib
import sys

import bpy
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from render_pictures import open_sample, run_script, staged_addon  # noqa: E402  (scripts/)

SAMPLE, OBJECT = "textured_cow", "cow"
COLUMNS = ("irregular_percent", "min_angle_deg", "mean_min_angle_deg")


def smart_project(obj):
    """The active UV map replaced by Smart UV Project's islands (its defaults)."""
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.uv.smart_project()
    bpy.ops.object.mode_set(mode='OBJECT')


def island_count(faces, constraint_edges):
    """Connected sets of triangles across edges that are not constraint edges."""
    faces = np.asarray(faces, dtype=np.int64)
    pairs = np.sort(np.asarray(constraint_edges, dtype=np.int64).reshape(-1, 2), axis=1)
    blocked = {tuple(e) for e in pairs.tolist()}
    parent = list(range(len(faces)))

    def root(i):
        while parent[i] != i:  # each step halves the path: bounded by the face count
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    first_use = {}
    for t, tri in enumerate(faces.tolist()):
        for k in range(3):
            edge = tuple(sorted((tri[k], tri[(k + 1) % 3])))
            if edge in blocked:
                continue
            if edge in first_use:
                parent[root(t)] = root(first_use[edge])
            else:
                first_use[edge] = t
    return len({root(t) for t in range(len(faces))})


def measure(api, layout, keep_borders, seed):
    obj = open_sample(SAMPLE, OBJECT)
    if layout == "smart_uv_project":
        smart_project(obj)
    settings = dict(target_vertices=len(obj.data.vertices), apply_modifiers=False,
                    keep_borders=keep_borders, random_seed=seed)
    job = api.prepare(obj, api.resolve_settings(**dict(settings, keep_borders=True)))
    borders = job.constraint_edges if job.constraint_edges is not None else np.empty((0, 2))
    islands = island_count(job.mesh_input.faces, borders)
    after = api.stored_stats(api.remesh_object(obj, **settings))["quality_after"]
    return dict(islands=islands, edges=len(borders) if keep_borders else 0,
                **{c: float(after[c]) for c in COLUMNS})


LAYOUTS = ("cylindrical", "smart_uv_project")


def measure_all(api, seeds):
    """Prints a line per run; returns {(layout, keep_borders): means over the seeds}."""
    means = {}
    for layout in LAYOUTS:
        for keep in (True, False):
            rows = [measure(api, layout, keep, seed) for seed in seeds]
            for seed, row in zip(seeds, rows):
                print(f"{layout:17s} keep_borders={'on ' if keep else 'off'} seed {seed}: "
                      f"{row['islands']} islands, {row['edges']} constraint edges, "
                      f"irregular {row['irregular_percent']:.2f} %, "
                      f"min angle {row['min_angle_deg']:.2f}, "
                      f"mean min angle {row['mean_min_angle_deg']:.2f}", flush=True)
            means[layout, keep] = {c: float(np.mean([r[c] for r in rows])) for c in COLUMNS}
            means[layout, keep]["worst_min_angle"] = min(r["min_angle_deg"] for r in rows)
    return means


def print_means(means, seeds):
    print(f"means over seeds {','.join(map(str, seeds))}:")
    for layout in LAYOUTS:
        on, off = means[layout, True], means[layout, False]
        for keep, m in ((True, on), (False, off)):
            print(f"  {layout:17s} keep_borders={'on ' if keep else 'off'}: "
                  f"irregular {m['irregular_percent']:.2f} %, min angle (worst seed) "
                  f"{m['worst_min_angle']:.2f}, mean min angle {m['mean_min_angle_deg']:.2f}")
        print(f"  {layout:17s} irregular on - off: "
              f"{on['irregular_percent'] - off['irregular_percent']:+.2f} points")


def main():
    parser = argparse.ArgumentParser(prog="island_borders_cost.py")
    parser.add_argument("--seeds", default="1,2,3")
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    seeds = [int(s) for s in parser.parse_args(argv).seeds.split(",")]
    with staged_addon():
        from explicit_remesh import api
        print_means(measure_all(api, seeds), seeds)


if __name__ == "__main__":
    run_script(main, "island_borders_cost")
