"""Builds the sample scenes of blend_samples/ from the paper's models.

    blender -b --factory-startup --python blend_samples/make_samples.py [-- OUT_DIR]

Reads OFF files from ../shared/models (beside the repository; ESR_MODELS_DIR overrides) and
writes, compressed, into blend_samples/ (or OUT_DIR):

- cow.blend: the cow with a vertex group "density" painted on its head (weight 1 on the head,
  a ramp over the neck, vertices elsewhere are not in the group); the scene's Explicit Remesh
  settings already name that group;
- fandisk.blend: the fandisk with every edge whose face normals differ by more than 45 degrees
  marked sharp;
- open_mushroom.blend: mushroom.off, an open surface with one boundary loop.

The cow and the fandisk are Y-up in their files: those objects are rotated +90 degrees about X
so they stand upright in Blender (the mushroom is Z-up already). Mesh data keeps the files'
coordinates exactly.
"""
import importlib.util
import math
import os
import pathlib
import sys

import bpy
import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
MODELS = pathlib.Path(os.environ.get("ESR_MODELS_DIR", ROOT.parent / "shared" / "models"))

SHARP_ANGLE_DEG = 45.0            # fandisk: crease when face normals differ by more
HEAD_RAMP_X = (0.22, 0.30)        # cow: weight 0 -> 1 along +x (the long axis; head at +x)
DENSITY_GROUP = "density"


def _load_conversion():
    """addon/conversion.py, which holds the Blender 3.x/4.x differences (sharp edges)."""
    spec = importlib.util.spec_from_file_location("esr_conversion", ROOT / "addon" / "conversion.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


conversion = _load_conversion()


def read_off(path):
    """Vertices (n, 3) float64 and faces (list of index lists) of an ASCII OFF file."""
    tokens = [t for line in open(path, encoding="ascii") for t in line.split("#")[0].split()]
    if not tokens or tokens[0] != "OFF":
        raise ValueError(f"{path}: not an OFF file")
    nv, nf = int(tokens[1]), int(tokens[2])
    vertices = np.array(tokens[4:4 + 3 * nv], dtype=np.float64).reshape(nv, 3)
    faces, i, rest = [], 0, tokens[4 + 3 * nv:]
    for _ in range(nf):
        k = int(rest[i])
        faces.append([int(x) for x in rest[i + 1:i + 1 + k]])
        i += 1 + k
    return vertices, faces


def new_object(name, vertices, faces, scene, *, y_up):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices.tolist(), [], faces)
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(obj)
    if y_up:  # Y-up file, Z-up Blender: stand it upright without touching the mesh data
        obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
    return obj


def crease_mask(mesh, angle_deg):
    """(e,) bool over mesh.edges: the two faces' normals differ by more than angle_deg."""
    v = conversion.read_positions(mesh)
    t = conversion.read_triangles(mesh)
    normals = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    n = len(v)
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    face_of = np.tile(np.arange(len(t)), 3)
    key = np.sort(directed, axis=1) @ np.array([n, 1])
    order = np.argsort(key, kind="stable")
    key, face_of = key[order], face_of[order]
    # closed manifold mesh: every undirected edge appears exactly twice, consecutively
    if len(key) % 2 or np.any(key[0::2] != key[1::2]):
        raise ValueError("expected a closed manifold triangle mesh")
    cosine = np.einsum("ij,ij->i", normals[face_of[0::2]], normals[face_of[1::2]])
    sharp_keys = key[0::2][cosine < math.cos(math.radians(angle_deg))]
    edge_keys = np.sort(conversion.read_edges(mesh), axis=1) @ np.array([n, 1])
    return np.isin(edge_keys, sharp_keys)


def boundary_loop_count(triangles):
    edges = conversion.boundary_edges(triangles)
    parent = {}

    def find(a):
        while parent.setdefault(a, a) != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in edges.tolist():
        parent[find(a)] = find(b)
    return len({find(a) for a in parent})


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return bpy.context.scene


def save(out_dir, name):
    path = out_dir / f"{name}.blend"
    bpy.context.preferences.filepaths.save_version = 0  # no .blend1 backups beside the samples
    bpy.ops.wm.save_as_mainfile(filepath=str(path), compress=True, copy=False)
    print(f"make_samples: wrote {path} ({path.stat().st_size / 1024:.0f} KiB)")


def make_cow(out_dir):
    scene = reset()
    v, f = read_off(MODELS / "cow.off")
    obj = new_object("cow", v, f, scene, y_up=True)
    weights = np.clip((v[:, 0] - HEAD_RAMP_X[0]) / (HEAD_RAMP_X[1] - HEAD_RAMP_X[0]), 0.0, 1.0)
    group = obj.vertex_groups.new(name=DENSITY_GROUP)
    for value in np.unique(weights[weights > 0]):
        group.add(np.flatnonzero(weights == value).tolist(), float(value), 'REPLACE')
    # The add-on's settings (Scene.esr_settings) read this ID property group once registered.
    scene["esr_settings"] = {"density_group": DENSITY_GROUP}
    print(f"make_samples: cow: {int((weights > 0).sum())} of {len(v)} vertices in "
          f"'{DENSITY_GROUP}', {int((weights == 1).sum())} at weight 1")
    save(out_dir, "cow")


def make_fandisk(out_dir):
    scene = reset()
    v, f = read_off(MODELS / "fandisk.off")
    obj = new_object("fandisk", v, f, scene, y_up=True)
    mask = crease_mask(obj.data, SHARP_ANGLE_DEG)
    conversion.write_sharp_edges(obj.data, mask)
    print(f"make_samples: fandisk: {int(mask.sum())} of {len(mask)} edges marked sharp")
    save(out_dir, "fandisk")


def make_open_mushroom(out_dir):
    scene = reset()
    v, f = read_off(MODELS / "mushroom.off")
    obj = new_object("mushroom", v, f, scene, y_up=False)
    loops = boundary_loop_count(conversion.read_triangles(obj.data))
    if loops != 1:
        raise ValueError(f"mushroom.off: expected one boundary loop, found {loops}")
    print(f"make_samples: mushroom: {len(v)} vertices, {loops} boundary loop")
    save(out_dir, "open_mushroom")


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    out_dir = pathlib.Path(args[0]).resolve() if args else HERE
    out_dir.mkdir(parents=True, exist_ok=True)
    if not (MODELS / "cow.off").exists():
        raise SystemExit(f"make_samples: models not found in {MODELS}")
    make_cow(out_dir)
    make_fandisk(out_dir)
    make_open_mushroom(out_dir)


if __name__ == "__main__":
    try:
        main()
    except Exception as exc:  # Blender would exit 0 on an exception in --python
        import traceback
        traceback.print_exc()
        print(f"make_samples: error: {exc}", file=sys.stderr)
        sys.exit(1)
