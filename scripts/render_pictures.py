"""Renders the README's before/after pictures of the sample scenes into docs/images/.

    blender -b --factory-startup -noaudio -P scripts/render_pictures.py [-- OUT_DIR]

Runs headless on the CPU (Cycles, no GPU, no display). For each scene of blend_samples/ the
object is remeshed with the add-on's operator (the scene's own settings, the input's vertex
count as target), then the original and the result are drawn the same way: a light grey
surface with every edge drawn, vertices of valence below the optimal one (6 inside, 4 on a
boundary; the paper's Fig. 5) as blue dots and above it as red dots. The irregular share and
the mean min angle of each mesh (esr_native.mesh_stats) are printed as the README's captions.

The add-on is staged from addon/ with the module of build/python (ESR_BUILD_DIR overrides),
as the Blender tests do; nothing is built. Shading is emission only (a headlight computed in
the material), so a few samples per pixel give clean antialiased lines.
"""
import contextlib
import os
import pathlib
import shutil
import sys
import tempfile
import time

import bmesh
import bpy
import numpy as np
from mathutils import Vector

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = pathlib.Path(os.environ.get("ESR_BUILD_DIR", ROOT / "build"))
SAMPLES = ROOT / "blend_samples"
PACKAGE = "explicit_remesh"

# sample file, object, view direction (world, from the object towards the camera)
SCENES = (
    ("cow", "cow", (0.45, -1.0, 0.35)),
    ("fandisk", "fandisk", (1.0, -0.8, 0.7)),
    ("open_mushroom", "mushroom", (0.5, -1.0, 0.45)),
)
RESOLUTION = (600, 450)
SAMPLES_PER_PIXEL = 16        # antialiasing only: every shader is an emission
FRAME_MARGIN = 1.06           # ortho frame over the object's projected extent
DOT_RADIUS_OVER_EDGE = 0.30   # dot radius over the mean length of the vertex's edges
DOT_RADIUS_MAX_OVER_DIAG = 0.005  # ... and at most this over the bbox diagonal (big triangles)
WIRE_PIXELS = 1.0

SURFACE = (0.80, 0.80, 0.78)
WIRE = (0.06, 0.06, 0.08)
LOW = (0.05, 0.25, 1.0)       # valence < optimal
HIGH = (1.0, 0.12, 0.05)      # valence > optimal
# brightness = HEADLIGHT (edge-on .. facing the camera) + KEY_LIGHT * max(0, n . key)
HEADLIGHT = (0.35, 0.75)
KEY_LIGHT = 0.25
KEY_FROM_VIEW = (-0.6, 0.8, 1.0)  # key light direction in (right, up, towards camera)


def load_addon():
    """The add-on package from addon/ with build/python's esr_native, registered."""
    sys.path.insert(0, str(BUILD / "python"))
    import esr_native
    root = pathlib.Path(tempfile.mkdtemp(prefix="esr_pictures_"))
    shutil.copytree(ROOT / "addon", root / PACKAGE, ignore=shutil.ignore_patterns("__pycache__"))
    sys.modules[f"{PACKAGE}.esr_native"] = esr_native
    sys.path.insert(0, str(root))
    import explicit_remesh
    explicit_remesh.register()
    return explicit_remesh, esr_native, root


@contextlib.contextmanager
def staged_addon():
    """load_addon() for a with block, which gets esr_native; the add-on is unregistered and
    its staged copy removed after it, whatever happened."""
    package, native, root = load_addon()
    try:
        yield native
    finally:
        package.unregister()
        shutil.rmtree(root, ignore_errors=True)


def run_script(main, name):
    """Runs main(); an exception is printed and exits 1 (Blender would exit 0 on one in -P)."""
    try:
        main()
    except Exception as exc:
        import traceback
        traceback.print_exc()
        print(f"{name}: error: {exc}", file=sys.stderr)
        sys.exit(1)


# -- materials --------------------------------------------------------------------------------

def _link(tree, out_node, out_socket, in_node, in_socket):
    tree.links.new(out_node.outputs[out_socket], in_node.inputs[in_socket])


def headlight_material(name, color, key, wire=False):
    """Emission of `color` darkened where the face turns away from the camera and from the
    world direction `key`; with `wire`, every edge is drawn WIRE_PIXELS wide in WIRE."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    geometry = tree.nodes.new("ShaderNodeNewGeometry")
    facing = tree.nodes.new("ShaderNodeVectorMath")
    facing.operation = 'DOT_PRODUCT'
    _link(tree, geometry, "True Normal", facing, 0)  # flat, whatever the shading flag
    _link(tree, geometry, "Incoming", facing, 1)
    absolute = tree.nodes.new("ShaderNodeMath")
    absolute.operation = 'ABSOLUTE'
    _link(tree, facing, "Value", absolute, 0)
    head = tree.nodes.new("ShaderNodeMapRange")
    head.inputs["To Min"].default_value, head.inputs["To Max"].default_value = HEADLIGHT
    _link(tree, absolute, "Value", head, "Value")
    towards_key = tree.nodes.new("ShaderNodeVectorMath")
    towards_key.operation = 'DOT_PRODUCT'
    _link(tree, geometry, "True Normal", towards_key, 0)
    towards_key.inputs[1].default_value = tuple(key)
    lit = tree.nodes.new("ShaderNodeMath")
    lit.operation = 'MAXIMUM'
    _link(tree, towards_key, "Value", lit, 0)
    lit.inputs[1].default_value = 0.0
    light = tree.nodes.new("ShaderNodeMath")
    light.operation = 'MULTIPLY_ADD'  # lit * KEY_LIGHT + head
    _link(tree, lit, "Value", light, 0)
    light.inputs[1].default_value = KEY_LIGHT
    _link(tree, head, "Result", light, 2)
    shaded = tree.nodes.new("ShaderNodeMixRGB")
    shaded.blend_type = 'MULTIPLY'
    shaded.inputs["Fac"].default_value = 1.0
    shaded.inputs["Color1"].default_value = (*color, 1.0)
    _link(tree, light, "Value", shaded, "Color2")
    last = shaded
    if wire:
        wireframe = tree.nodes.new("ShaderNodeWireframe")
        wireframe.use_pixel_size = True
        wireframe.inputs["Size"].default_value = WIRE_PIXELS
        lines = tree.nodes.new("ShaderNodeMixRGB")
        _link(tree, wireframe, "Fac", lines, "Fac")
        _link(tree, shaded, "Color", lines, "Color1")
        lines.inputs["Color2"].default_value = (*WIRE, 1.0)
        last = lines
    emission = tree.nodes.new("ShaderNodeEmission")
    _link(tree, last, "Color", emission, "Color")
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    _link(tree, emission, "Emission", output, "Surface")
    return material


# -- the picture of one mesh ------------------------------------------------------------------

def _icosphere():
    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=1, radius=1.0)
    v = np.array([tuple(x.co) for x in bm.verts])
    f = np.array([[x.index for x in face.verts] for face in bm.faces])
    bm.free()
    return v, f


def dots_object(name, centres, radii, material, conversion, matrix_world):
    """One mesh of small spheres at `centres` (object space of the drawn mesh)."""
    sphere_v, sphere_f = _icosphere()
    vertices = (centres[:, None, :] + radii[:, None, None] * sphere_v[None]).reshape(-1, 3)
    faces = (sphere_f[None] + len(sphere_v) * np.arange(len(centres))[:, None, None])
    mesh = bpy.data.meshes.new(name)
    conversion.write_mesh(mesh, vertices, faces.reshape(-1, 3))
    mesh.materials.append(material)
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    obj.matrix_world = matrix_world
    return obj


def valence_dots(obj, conversion, materials):
    """Dot objects for the irregular vertices of `obj`; returns them."""
    v = conversion.read_positions(obj.data)
    f = conversion.read_triangles(obj.data)
    classes = conversion.vertex_valence_classes(len(v), f)
    edges, _ = conversion.triangle_edges(f)
    length = np.linalg.norm(v[edges[:, 0]] - v[edges[:, 1]], axis=1)
    total = np.bincount(edges.ravel(), np.repeat(length, 2), len(v))
    count = np.maximum(np.bincount(edges.ravel(), minlength=len(v)), 1)
    diag = np.linalg.norm(np.ptp(v, axis=0))
    radii = np.minimum(DOT_RADIUS_OVER_EDGE * total / count, DOT_RADIUS_MAX_OVER_DIAG * diag)
    made = []
    for value, material in ((-1, materials["low"]), (1, materials["high"])):
        chosen = np.flatnonzero(classes == value)
        if len(chosen):
            made.append(dots_object(f"{obj.name}_dots{value:+d}", v[chosen], radii[chosen],
                                    material, conversion, obj.matrix_world.copy()))
    return made


def frame_camera(camera, obj, direction, conversion):
    """Orthographic camera looking at `obj` along -direction, Z up, framing its vertices;
    returns the world direction of the key light."""
    d = Vector(direction).normalized()
    right = d.cross(Vector((0.0, 0.0, 1.0))).normalized() * -1.0
    up = right.cross(-d).normalized()
    matrix = np.array(obj.matrix_world)
    local = conversion.read_positions(obj.data)
    world = local @ matrix[:3, :3].T + matrix[:3, 3]
    xs, ys, zs = (world @ np.array(axis) for axis in (right, up, d))
    width, height = xs.max() - xs.min(), ys.max() - ys.min()
    aspect = RESOLUTION[0] / RESOLUTION[1]
    centre = right * (xs.max() + xs.min()) / 2 + up * (ys.max() + ys.min()) / 2
    diag = (Vector(obj.dimensions)).length or 1.0
    camera.data.type = 'ORTHO'
    camera.data.ortho_scale = FRAME_MARGIN * max(width, height * aspect)
    camera.data.clip_start = diag * 1e-3
    camera.data.clip_end = diag * 10.0
    camera.location = centre + d * (zs.max() + 2.0 * diag)
    camera.rotation_mode = 'QUATERNION'
    camera.rotation_quaternion = (-d).to_track_quat('-Z', 'Y')
    a, b, c = KEY_FROM_VIEW
    return (a * right + b * up + c * d).normalized()


def setup_render(scene, camera):
    scene.camera = camera
    scene.render.engine = 'CYCLES'
    scene.cycles.device = 'CPU'
    scene.cycles.samples = SAMPLES_PER_PIXEL
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 0
    scene.render.threads_mode = 'FIXED'
    scene.render.threads = 2  # the machine is shared; Cycles on 2 threads is a few seconds
    scene.render.resolution_x, scene.render.resolution_y = RESOLUTION
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.view_settings.view_transform = 'Standard'
    scene.view_settings.look = 'None'
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_mode = 'RGB'
    scene.render.image_settings.color_depth = '8'
    scene.render.image_settings.compression = 100
    world = scene.world or bpy.data.worlds.new("World")
    scene.world = world
    world.use_nodes = True
    background = world.node_tree.nodes.get("Background")
    background.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    background.inputs["Strength"].default_value = 1.0


def render(scene, path, shown):
    for obj in scene.objects:
        if obj.type == 'MESH':
            obj.hide_render = obj not in shown
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)


def caption(stats):
    return (f"{stats['vertices']} vertices, {stats['irregular_percent']:.1f} % irregular, "
            f"mean min angle {stats['mean_min_angle_deg']:.1f}°")


def open_sample(sample, object_name):
    """Opens blend_samples/SAMPLE.blend with `object_name` alone selected and active; returns it."""
    bpy.ops.wm.open_mainfile(filepath=str(SAMPLES / f"{sample}.blend"))
    obj = bpy.data.objects[object_name]
    for other in list(bpy.context.view_layer.objects.selected):
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    return obj


def picture_sample(sample, object_name, direction, out_dir, native, conversion):
    obj = open_sample(sample, object_name)
    scene = bpy.context.scene
    settings = scene.esr_settings
    settings.target_mode = 'COUNT'
    settings.target_vertices = len(obj.data.vertices)
    if bpy.ops.object.explicit_remesh() != {'FINISHED'}:
        raise RuntimeError(f"remeshing {sample} failed")
    new = bpy.context.view_layer.objects.active

    camera = bpy.data.objects.new("esr_camera", bpy.data.cameras.new("esr_camera"))
    scene.collection.objects.link(camera)
    key = frame_camera(camera, obj, direction, conversion)
    materials = {"surface": headlight_material("esr_surface", SURFACE, key, wire=True),
                 "low": headlight_material("esr_low", LOW, key),
                 "high": headlight_material("esr_high", HIGH, key)}
    setup_render(scene, camera)
    rows = []
    for label, mesh_obj in (("before", obj), ("after", new)):
        mesh_obj.data.materials.clear()
        mesh_obj.data.materials.append(materials["surface"])
        dots = valence_dots(mesh_obj, conversion, materials)
        path = out_dir / f"{sample}_{label}.png"
        t0 = time.perf_counter()
        render(scene, path, [mesh_obj, *dots])
        stats = native.mesh_stats(conversion.read_positions(mesh_obj.data),
                                  conversion.read_triangles(mesh_obj.data))
        rows.append((label, path, stats))
        print(f"render_pictures: {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}"
              f" ({path.stat().st_size / 1024:.0f} KiB, {time.perf_counter() - t0:.1f} s): "
              f"{caption(stats)}")
    return rows


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    out_dir = pathlib.Path(args[0]).resolve() if args else ROOT / "docs" / "images"
    out_dir.mkdir(parents=True, exist_ok=True)
    with staged_addon() as native:
        from explicit_remesh import conversion
        table = [(sample, picture_sample(sample, name, direction, out_dir, native, conversion))
                 for sample, name, direction in SCENES]
    print("render_pictures: captions")
    for sample, rows in table:
        print(f"  {sample}: " + " | ".join(f"{label}: {caption(s)}" for label, _, s in rows))


if __name__ == "__main__":
    run_script(main, "render_pictures")
