"""Builds the sample scenes of blend_samples/ from the paper's models, in Blender's window.

    xvfb-run -a -s "-screen 0 1280x800x24" \
        blender --factory-startup --python blend_samples/make_samples.py [-- OUT_DIR]

Reads OFF files from ../shared/models (beside the repository; ESR_MODELS_DIR overrides) and
writes, compressed, into blend_samples/ (or OUT_DIR):

- cow.blend: the cow with a vertex group "density" painted on its head (weight 1 on the head,
  a ramp over the neck, vertices elsewhere are not in the group); the cow's Explicit Remesh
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

Each is saved as a newcomer should find it: the object selected and active, framed in the 3D
view, the sidebar open on the Remesh tab. A file keeps its open tab by name, and only a click
(or Ctrl+Tab) opens a tab in Blender 3.4, so this runs in a window (an X server: Xvfb, with
xdotool and xwd) and clicks it, with a stand-in panel giving the tab while the add-on is not
loaded (scripts/blender_window.py drives the window).
"""
import importlib.util
import math
import os
import pathlib
import sys

import bpy
import numpy as np
from bpy_extras import view3d_utils
from mathutils import Vector

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
MODELS = pathlib.Path(os.environ.get("ESR_MODELS_DIR", ROOT.parent / "shared" / "models"))
sys.path.insert(0, str(ROOT / "scripts"))
import blender_window  # noqa: E402
from blender_window import Until  # noqa: E402

REMESH_TAB = "Remesh"  # the add-on's sidebar tab: VIEW3D_PT_esr.bl_category (addon/panels.py)
# The object's bounding box fills this much of the part of the 3D view the sidebar leaves
# free (the sidebar is drawn over the view); reached by a few steps of pan and zoom.
FILL = 0.75
FIT_STEPS = 8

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
    """A mesh object of the file's data, the scene's active and only selected object."""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices.tolist(), [], faces)
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    scene.collection.objects.link(obj)
    if y_up:  # Y-up file, Z-up Blender: stand it upright without touching the mesh data
        obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
    layer = bpy.context.view_layer
    for other in list(layer.objects.selected):
        other.select_set(False)
    obj.select_set(True)
    layer.objects.active = obj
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
    """An empty scene in the factory startup's screens (the preferences stay as they are)."""
    bpy.ops.wm.read_homefile(use_empty=True, use_factory_startup=True)
    return bpy.context.scene


class VIEW3D_PT_esr_sample_tab(bpy.types.Panel):
    """Stands in for the add-on's panel while the samples are made, so that its tab exists and
    can be opened; it counts its draws, which tell that its tab is the open one."""
    bl_label = "Explicit Remesh"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = REMESH_TAB
    draws = 0

    def draw(self, context):
        VIEW3D_PT_esr_sample_tab.draws += 1
        self.layout.label(text="Install the Explicit Remesh add-on")


def frame_beside_the_sidebar(window, area, obj):
    """Pans and zooms the 3D view of `area` until `obj`'s bounding box is centred in the part
    the sidebar leaves free and fills FILL of it (view_selected centres it in the whole view,
    partly under the sidebar). The view's matrices are those of its last draw, so each step
    waits for one. Yield from it."""
    region = window.region(area, 'WINDOW')
    sidebar = window.region(area, 'UI')
    view = area.spaces.active.region_3d
    free = Vector((region.width - sidebar.width, region.height))
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    for _ in range(FIT_STEPS):
        region.tag_redraw()
        yield from window.redrawn("VIEW_3D WINDOW", "moving the view")
        points = [view3d_utils.location_3d_to_region_2d(region, view, c) for c in corners]
        if any(p is None for p in points):  # a corner behind the eye: step back first
            view.view_distance *= 2.0
            continue
        low = Vector((min(p.x for p in points), min(p.y for p in points)))
        high = Vector((max(p.x for p in points), max(p.y for p in points)))
        here = view3d_utils.region_2d_to_location_3d(region, view, (low + high) / 2,
                                                     view.view_location)
        there = view3d_utils.region_2d_to_location_3d(region, view, free / 2, view.view_location)
        view.view_location += here - there
        size = high - low
        view.view_distance *= max(size.x / (FILL * free.x), size.y / (FILL * free.y))


def as_found(window, obj):
    """Frames `obj` in the 3D view and opens the sidebar on the Remesh tab, by clicking each
    tab until the stand-in panel is drawn. Yield from it."""
    area = window.area('VIEW_3D')
    space = area.spaces.active
    space.show_region_ui = True
    with window.context(area, window.region(area, 'WINDOW')):
        bpy.ops.view3d.view_selected()
    yield from frame_beside_the_sidebar(window, area, obj)
    sidebar = window.region(area, 'UI')
    yield from window.redrawn("VIEW_3D UI", "opening the sidebar")
    tabs = window.tabs(sidebar)
    for tab in reversed(tabs):  # an add-on's tab comes after Blender's own
        drawn = VIEW3D_PT_esr_sample_tab.draws
        window.click(*blender_window.tab_center(tab))
        yield from window.sync("clicking a tab")
        yield from window.redrawn("VIEW_3D UI", "clicking a tab")
        if VIEW3D_PT_esr_sample_tab.draws > drawn:
            return
    raise RuntimeError(f"no tab of the {len(tabs)} found ({tabs}) opens the {REMESH_TAB} tab")


def save(out_dir, name):
    path = out_dir / f"{name}.blend"
    bpy.context.preferences.filepaths.save_version = 0  # no .blend1 backups beside the samples
    bpy.ops.wm.save_as_mainfile(filepath=str(path), compress=True, copy=False)
    print(f"make_samples: wrote {path} ({path.stat().st_size / 1024:.0f} KiB)")


def make_cow(scene):
    v, f = read_off(MODELS / "cow.off")
    obj = new_object("cow", v, f, scene, y_up=True)
    weights = np.clip((v[:, 0] - HEAD_RAMP_X[0]) / (HEAD_RAMP_X[1] - HEAD_RAMP_X[0]), 0.0, 1.0)
    group = obj.vertex_groups.new(name=DENSITY_GROUP)
    for value in np.unique(weights[weights > 0]):
        group.add(np.flatnonzero(weights == value).tolist(), float(value), 'REPLACE')
    # The add-on's settings of the object (Object.esr_settings) read this ID property group
    # once registered.
    obj["esr_settings"] = {"density_group": DENSITY_GROUP}
    print(f"make_samples: cow: {int((weights > 0).sum())} of {len(v)} vertices in "
          f"'{DENSITY_GROUP}', {int((weights == 1).sum())} at weight 1")


def make_fandisk(scene):
    v, f = read_off(MODELS / "fandisk.off")
    obj = new_object("fandisk", v, f, scene, y_up=True)
    mask = crease_mask(obj.data, SHARP_ANGLE_DEG)
    conversion.write_sharp_edges(obj.data, mask)
    print(f"make_samples: fandisk: {int(mask.sum())} of {len(mask)} edges marked sharp")


def make_open_mushroom(scene):
    v, f = read_off(MODELS / "mushroom.off")
    obj = new_object("mushroom", v, f, scene, y_up=False)
    loops = boundary_loop_count(conversion.read_triangles(obj.data))
    if loops != 1:
        raise ValueError(f"mushroom.off: expected one boundary loop, found {loops}")
    print(f"make_samples: mushroom: {len(v)} vertices, {loops} boundary loop")


def steps(out_dir):
    blender_window.install()
    bpy.utils.register_class(VIEW3D_PT_esr_sample_tab)
    for name, make in SAMPLES.items():
        scene = reset()
        # a redraw of the new file first: only then does the context know its scene and view
        # layer (the rig's bones are made in edit mode, an operator that asks the context)
        window = blender_window.Window()
        yield from window.redrawn("VIEW_3D WINDOW", f"opening an empty file for {name}")
        make(scene)
        yield from window.redrawn("VIEW_3D WINDOW", f"making the {name} scene")
        yield from as_found(window, bpy.context.view_layer.objects.active)
        save(out_dir, name)


def finish(error):
    if error is not None:
        import traceback
        traceback.print_exception(error)
        print(f"make_samples: error: {error}", file=sys.stderr, flush=True)
        os._exit(1)  # quit_blender would exit 0
    bpy.ops.wm.quit_blender()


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


def make_textured_cow(scene):
    v, f = read_off(MODELS / "cow.off")
    obj = new_object("cow", v, f, scene, y_up=True)
    long_axis = int(np.argmax(np.ptp(v, axis=0)))
    cylindrical_uvs(obj, long_axis)
    obj.data.materials.append(checker_material("checker"))
    print(f"make_samples: textured cow: UV map 'Cylinder' around axis {long_axis}, "
          f"a {CHECKER_PIXELS}-pixel checker")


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
    bpy.ops.object.mode_set(mode='EDIT')  # bones are made in edit mode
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


def make_rigged_limb(scene):
    obj, rig = rig_limb(scene)
    bpy.context.view_layer.objects.active = obj  # the mesh to remesh, not the armature
    print(f"make_samples: rigged limb: {len(obj.data.vertices)} vertices, bones "
          f"{', '.join(b.name for b in rig.data.bones)}")


SAMPLES = {"cow": make_cow, "fandisk": make_fandisk, "open_mushroom": make_open_mushroom,
           "textured_cow": make_textured_cow, "rigged_limb": make_rigged_limb}


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    out_dir = pathlib.Path(args[0]).resolve() if args else HERE
    out_dir.mkdir(parents=True, exist_ok=True)
    if not (MODELS / "cow.off").exists():
        raise SystemExit(f"make_samples: models not found in {MODELS}")
    if bpy.app.background:
        raise SystemExit("make_samples: needs Blender's window (the Remesh tab is opened by a "
                         "click): run it under xvfb-run, as the docstring says")
    bpy.context.preferences.view.show_splash = False
    bpy.context.preferences.view.smooth_view = 0  # framing at once, not animated
    blender_window.run_steps(steps(out_dir), finish)


if __name__ == "__main__":
    try:
        main()
    except BaseException as exc:  # Blender would go on, and exit 0, after an error in --python
        import traceback
        traceback.print_exc()
        print(f"make_samples: error: {exc}", file=sys.stderr, flush=True)
        os._exit(1)
