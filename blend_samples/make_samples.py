"""Builds the sample scenes of blend_samples/ from the paper's models.

    blender -b --factory-startup --python blend_samples/make_samples.py [-- OUT_DIR]

Reads OFF files from ../shared/models (beside the repository; ESR_MODELS_DIR overrides) and
writes, compressed, into blend_samples/ (or OUT_DIR):

- cow.blend: the cow with a vertex group "density" painted on its head (weight 1 on the head,
  a ramp over the neck, vertices elsewhere are not in the group); the scene's Explicit Remesh
  settings already name that group;
- fandisk.blend: the fandisk with every edge whose face normals differ by more than 45 degrees
  marked sharp;
- open_mushroom.blend: mushroom.off, an open surface with one boundary loop;
- textured_cow.blend: the cow with a cylindrical UV map "Cylinder" around its long axis (one
  seam where the angle wraps, caps at the ends) and a material showing a checker image made
  here, packed into the file;
- rigged_limb.blend: a closed tube along x, skinned to a two-bone armature "rig" (weights
  blend over the joint at x = 0), its Armature modifier and parent set.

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
CHECKER_PIXELS, CHECKER_SQUARES = 256, 16  # the textured cow's image: 16 x 16 squares
LIMB_RINGS, LIMB_SEGMENTS = 41, 24        # the rigged limb's tube
LIMB_LENGTH, LIMB_RADIUS = 4.0, 0.5
LIMB_JOINT_WIDTH = 1.0                    # the skin weights blend over this length at x = 0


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


def cylindrical_uvs(obj, axis, name="Cylinder"):
    """A UV map `name` projected around `axis` through the bounding box's centre: u the angle,
    v the position along the axis. A polygon across the angle's wrap gets u + 1 on its low
    side, so the map has few islands, split by one seam."""
    mesh = obj.data
    co = conversion.read_positions(mesh)
    centre = 0.5 * (co.min(axis=0) + co.max(axis=0))
    first, second = [k for k in range(3) if k != axis]
    u = np.arctan2(co[:, second] - centre[second], co[:, first] - centre[first])
    u = u / (2.0 * math.pi) + 0.5
    v = (co[:, axis] - co[:, axis].min()) / np.ptp(co[:, axis])
    loop_vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", loop_vertex)
    starts = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    polygon_of_loop = np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(loop_vertex))))
    loop_u = u[loop_vertex]
    spread = np.zeros(len(starts))
    np.maximum.at(spread, polygon_of_loop, loop_u)
    low = np.ones(len(starts))
    np.minimum.at(low, polygon_of_loop, loop_u)
    wraps = (spread - low)[polygon_of_loop] > 0.5
    loop_u = np.where(wraps & (loop_u < 0.5), loop_u + 1.0, loop_u)
    layer = mesh.uv_layers.new(name=name)
    layer.data.foreach_set("uv", np.column_stack([loop_u, v[loop_vertex]]).astype(
        np.float32).ravel())
    mesh.uv_layers.active = layer
    return layer


def checker_material(name):
    """A material showing a checker image (made here and packed) through the active UV map."""
    i, j = np.meshgrid(np.arange(CHECKER_PIXELS), np.arange(CHECKER_PIXELS))
    square = CHECKER_PIXELS // CHECKER_SQUARES
    light = ((i // square + j // square) % 2).astype(np.float32)
    rgba = np.stack([0.1 + 0.8 * light, 0.2 + 0.6 * light, 0.8 - 0.6 * light,
                     np.ones_like(light)], axis=-1)
    image = bpy.data.images.new(f"{name}_checker", CHECKER_PIXELS, CHECKER_PIXELS)
    image.pixels.foreach_set(rgba.ravel())
    image.pack()
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    texture = nodes.new("ShaderNodeTexImage")
    texture.image = image
    texture.interpolation = 'Closest'
    shader = next(n for n in nodes if n.type == 'BSDF_PRINCIPLED')
    material.node_tree.links.new(texture.outputs["Color"], shader.inputs["Base Color"])
    return material


def make_textured_cow(out_dir):
    scene = reset()
    v, f = read_off(MODELS / "cow.off")
    obj = new_object("cow", v, f, scene, y_up=True)
    long_axis = int(np.argmax(np.ptp(v, axis=0)))
    cylindrical_uvs(obj, long_axis)
    obj.data.materials.append(checker_material("checker"))
    print(f"make_samples: textured cow: UV map 'Cylinder' around axis {long_axis}, "
          f"a {CHECKER_PIXELS}-pixel checker")
    save(out_dir, "textured_cow")


def limb_tube():
    """Vertices and quads (end caps as triangle fans) of a closed tube along x."""
    x = np.linspace(-LIMB_LENGTH / 2, LIMB_LENGTH / 2, LIMB_RINGS)
    angle = np.linspace(0.0, 2.0 * math.pi, LIMB_SEGMENTS, endpoint=False)
    ring = np.column_stack([LIMB_RADIUS * np.cos(angle), LIMB_RADIUS * np.sin(angle)])
    vertices = [(xi, y, z) for xi in x for y, z in ring] + [(x[0], 0, 0), (x[-1], 0, 0)]
    faces = []
    n = LIMB_SEGMENTS
    for r in range(LIMB_RINGS - 1):
        for s in range(n):
            i, j = r * n + s, r * n + (s + 1) % n
            faces.append((i, j, j + n, i + n))
    start, end, last = len(vertices) - 2, len(vertices) - 1, (LIMB_RINGS - 1) * n
    for s in range(n):
        faces.append((start, (s + 1) % n, s))
        faces.append((end, last + s, last + (s + 1) % n))
    return np.array(vertices, dtype=np.float64), faces


def rig_limb(scene):
    """The tube skinned to a two-bone armature: the object "limb" and the armature "rig"."""
    v, f = limb_tube()
    obj = new_object("limb", v, f, scene, y_up=False)
    rig = bpy.data.objects.new("rig", bpy.data.armatures.new("rig"))
    scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode='EDIT')
    bones = rig.data.edit_bones
    upper, lower = bones.new("upper"), bones.new("lower")
    upper.head, upper.tail = (-LIMB_LENGTH / 2, 0.0, 0.0), (0.0, 0.0, 0.0)
    lower.head, lower.tail = (0.0, 0.0, 0.0), (LIMB_LENGTH / 2, 0.0, 0.0)
    lower.parent, lower.use_connect = upper, True
    bpy.ops.object.mode_set(mode='OBJECT')
    lower_weight = np.clip(v[:, 0] / LIMB_JOINT_WIDTH + 0.5, 0.0, 1.0)
    for name, weights in (("upper", 1.0 - lower_weight), ("lower", lower_weight)):
        group = obj.vertex_groups.new(name=name)
        for value in np.unique(weights[weights > 0]):
            group.add(np.flatnonzero(weights == value).tolist(), float(value), 'REPLACE')
    obj.modifiers.new("Armature", 'ARMATURE').object = rig
    obj.parent = rig
    return obj, rig


def make_rigged_limb(out_dir):
    scene = reset()
    obj, rig = rig_limb(scene)
    print(f"make_samples: rigged limb: {len(obj.data.vertices)} vertices, bones "
          f"{', '.join(b.name for b in rig.data.bones)}")
    save(out_dir, "rigged_limb")


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    out_dir = pathlib.Path(args[0]).resolve() if args else HERE
    out_dir.mkdir(parents=True, exist_ok=True)
    if not (MODELS / "cow.off").exists():
        raise SystemExit(f"make_samples: models not found in {MODELS}")
    make_cow(out_dir)
    make_fandisk(out_dir)
    make_open_mushroom(out_dir)
    make_textured_cow(out_dir)
    make_rigged_limb(out_dir)


if __name__ == "__main__":
    try:
        main()
    except Exception as exc:  # Blender would exit 0 on an exception in --python
        import traceback
        traceback.print_exc()
        print(f"make_samples: error: {exc}", file=sys.stderr)
        sys.exit(1)
