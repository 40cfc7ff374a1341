"""Inside `blender -b`: reads an OFF file into a new bpy mesh, measures it with the native
module and prints the report. Usage: blender -b --python scripts/blender_stats.py -- FILE.off"""
import json
import pathlib
import sys

import bpy
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build" / "python"))
import esr_native  # noqa: E402


def read_off(path):
    tokens = [t for line in open(path) for t in line.split("#")[0].split()]
    nv, nf = int(tokens[1]), int(tokens[2])
    v = np.array(tokens[4:4 + 3 * nv], dtype=np.float64).reshape(nv, 3)
    rest, faces, i = tokens[4 + 3 * nv:], [], 0
    for _ in range(nf):
        k = int(rest[i])
        faces.append([int(x) for x in rest[i + 1:i + 1 + k]])
        i += 1 + k
    return v, faces


path = sys.argv[sys.argv.index("--") + 1]
v, faces = read_off(path)
mesh = bpy.data.meshes.new(pathlib.Path(path).stem)
mesh.from_pydata(v.tolist(), [], faces)
mesh.calc_loop_triangles()
co = np.empty(len(mesh.vertices) * 3)
mesh.vertices.foreach_get("co", co)
tris = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
mesh.loop_triangles.foreach_get("vertices", tris)
stats = esr_native.mesh_stats(co.reshape(-1, 3), tris.reshape(-1, 3))
keys = ("vertices", "faces", "irregular_percent", "min_angle_deg", "mean_min_angle_deg",
        "percent_min_angle_below_30", "max_angle_deg", "topology")
print(json.dumps({k: stats[k] for k in keys}, indent=2))
