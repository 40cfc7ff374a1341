"""The main job, inside `blender -b SAMPLE.blend`: installs and enables the add-on zip made by
build_addon.py as a user would in this Blender (scripts/blender_install.py; demo.sh points
BLENDER_USER_* at a scratch profile, so the user's own profile is not touched), remeshes the
active object with the scene's settings, prints the quality report with the time split into
conversion, native remesh and writing the result, and runs bpy.ops.object.explicit_remesh once
more as a user would.

    blender -b blend_samples/cow.blend --python scripts/demo_blender.py -- ZIP [--target-vertices N]
"""
import argparse
import json
import pathlib
import sys
import time

import bpy

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
parser = argparse.ArgumentParser(prog="demo_blender.py")
parser.add_argument("zip", help="dist/explicit_remesh-<version>.zip")
parser.add_argument("--target-vertices", type=int, default=None)
args = parser.parse_args(argv)

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import blender_install  # noqa: E402

print("install:", blender_install.install(pathlib.Path(args.zip).resolve()))
api = blender_install.enabled_package().api  # the installed copy
obj = bpy.context.view_layer.objects.active
if obj is None or obj.type != 'MESH':
    obj = next(o for o in bpy.context.scene.objects if o.type == 'MESH')
bpy.context.view_layer.objects.active = obj
settings = bpy.context.scene.esr_settings
if args.target_vertices:
    settings.target_mode = 'COUNT'
    settings.target_vertices = args.target_vertices

# the three steps the operator runs, timed one by one
resolved = api.properties.settings_from(settings)
t0 = time.perf_counter()
job = api.prepare(obj, resolved)
t1 = time.perf_counter()
result = api.run(job)
t2 = time.perf_counter()
new_obj = api.finish(job, result, original=obj)
t3 = time.perf_counter()

native = api.native
stats = result["stats"]
before = native.mesh_stats(job.mesh_input.vertices, job.mesh_input.faces,
                           result["vertices"], result["faces"])
print(f"sample: {bpy.data.filepath}  object: {obj.name} -> {new_obj.name}")
print(f"settings: target {job.options.target_vertex_count} vertices, density group "
      f"'{settings.density_group}', sharp edges {'used' if settings.use_sharp_edges else 'ignored'}")
print("report:", api.summary(stats))
report = {
    "vertices": before["other"]["vertices"],
    "irregular_percent": round(before["other"]["irregular_percent"], 2),
    "min_angle_deg": round(before["other"]["min_angle_deg"], 2),
    "mean_min_angle_deg": round(before["other"]["mean_min_angle_deg"], 2),
    "hausdorff_over_bbox_diag": before["distance"]["hausdorff_over_bbox_diag"],
    "topology_before": before["original"]["topology"],
    "topology_after": before["other"]["topology"],
    "seconds": {"conversion": round(t1 - t0, 3), "native_remesh": round(t2 - t1, 3),
                "writing_result": round(t3 - t2, 3)},
}
print(json.dumps(report, indent=2))
# the operator itself, headless (execute() runs synchronously), on the same object
bpy.context.view_layer.objects.active = obj
for o in bpy.context.selected_objects:
    o.select_set(False)
obj.select_set(True)
print("operator:", bpy.ops.object.explicit_remesh())
