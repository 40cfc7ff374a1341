"""Renders the README's pictures of Keep Attributes into docs/images/: the textured cow sample
before and after remeshing, its checker read through the original and the carried UV map, and
the rigged limb sample posed, the original and the result deformed by the same rig.

    blender -b --factory-startup -noaudio -P scripts/render_attribute_pictures.py [-- OUT_DIR]

Each object is remeshed with the add-on (api.remesh_object at the input's vertex count, Apply
Modifiers off so the result keeps the Armature modifier) and drawn as scripts/render_pictures.py
draws its meshes (Cycles on the CPU, emission shading with a headlight, every edge drawn), here
with the sample's checker as the surface colour of the cow. Nothing is built: the add-on is
staged from addon/ with build/python's module.
"""
import math
import pathlib
import sys

import bpy

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from render_pictures import (ROOT, SURFACE, frame_camera, headlight_material,  # noqa: E402
                             open_sample, render, run_script, setup_render, staged_addon)

RESOLUTION = (400, 300)        # small: the four pictures together stay a few hundred KB
COW_VIEW = (0.45, -1.0, 0.35)  # as render_pictures.py's cow
LIMB_VIEW = (0.25, -0.45, 1.0)  # from above the plane the joint bends in
LIMB_BEND = math.radians(60)   # the lower bone turned about z, as the Blender rig test poses it


def remeshed(api, obj):
    return api.remesh_object(obj, target_vertices=len(obj.data.vertices), apply_modifiers=False)


def textured_material(image, key):
    """render_pictures.py's headlight material with wire, its colour read from `image` through
    the mesh's active UV map instead of a constant."""
    material = headlight_material("esr_textured", SURFACE, key, wire=True)
    tree = material.node_tree
    shaded = next(n for n in tree.nodes if n.type == 'MIX_RGB' and n.blend_type == 'MULTIPLY')
    texture = tree.nodes.new("ShaderNodeTexImage")
    texture.image = image
    texture.interpolation = 'Closest'  # the checker's squares stay sharp
    tree.links.new(texture.outputs["Color"], shaded.inputs["Color1"])
    return material


def render_pair(scene, original, result, material, stem):
    """Renders each of the two alone in `material` to STEM_before.png and STEM_after.png;
    returns them as (path, vertex count)."""
    pictures = []
    for label, obj in (("before", original), ("after", result)):
        obj.data.materials.clear()
        obj.data.materials.append(material)
        path = stem.with_name(f"{stem.name}_{label}.png")
        render(scene, path, [obj])
        pictures.append((path, len(obj.data.vertices)))
    return pictures


def start_render(scene, camera):
    setup_render(scene, camera)
    scene.render.resolution_x, scene.render.resolution_y = RESOLUTION


def new_camera(scene):
    camera = bpy.data.objects.new("esr_camera", bpy.data.cameras.new("esr_camera"))
    scene.collection.objects.link(camera)
    return camera


def picture_textured_cow(api, conversion, out_dir):
    """The two pictures of the cow, each as (path, vertex count)."""
    obj = open_sample("textured_cow", "cow")
    image = next(n.image for n in obj.material_slots[0].material.node_tree.nodes
                 if n.type == 'TEX_IMAGE')
    new = remeshed(api, obj)
    scene = bpy.context.scene
    camera = new_camera(scene)
    material = textured_material(image, frame_camera(camera, obj, COW_VIEW, conversion))
    start_render(scene, camera)
    return render_pair(scene, obj, new, material, out_dir / "textured_cow")


def posed_frame(obj):
    """A mesh object of `obj`'s deformed (evaluated) surface, linked but not rendered, for the
    camera to frame the posed limb rather than its rest shape."""
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    frame = bpy.data.objects.new("esr_frame", bpy.data.meshes.new_from_object(evaluated))
    bpy.context.scene.collection.objects.link(frame)
    frame.matrix_world = obj.matrix_world.copy()
    frame.hide_render = True
    return frame


def picture_posed_limb(api, native, conversion, out_dir):
    """The two pictures of the posed limb, each as (path, vertex count)."""
    obj = open_sample("rigged_limb", "limb")
    new = remeshed(api, obj)
    bone = bpy.data.objects["rig"].pose.bones["lower"]
    bone.rotation_mode = 'XYZ'
    bone.rotation_euler = (0.0, 0.0, LIMB_BEND)
    bpy.context.view_layer.update()
    scene = bpy.context.scene
    camera = new_camera(scene)
    frame, frame_new = posed_frame(obj), posed_frame(new)
    posed = native.mesh_stats(*(f(m.data) for m in (frame, frame_new)
                                for f in (conversion.read_positions, conversion.read_triangles)))
    print("render_attribute_pictures: posed limb, result to original: Hausdorff "
          f"{posed['distance']['hausdorff_over_bbox_diag']:.2e} of the bbox diagonal")
    material = headlight_material("esr_surface", SURFACE,
                                  frame_camera(camera, frame, LIMB_VIEW, conversion), wire=True)
    start_render(scene, camera)
    return render_pair(scene, obj, new, material, out_dir / "rigged_limb_posed")


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    out_dir = pathlib.Path(args[0]).resolve() if args else ROOT / "docs" / "images"
    out_dir.mkdir(parents=True, exist_ok=True)
    with staged_addon() as native:
        from explicit_remesh import api, conversion
        paths = [*picture_textured_cow(api, conversion, out_dir),
                 *picture_posed_limb(api, native, conversion, out_dir)]
    for path, vertices in paths:
        print(f"render_attribute_pictures: {path} ({path.stat().st_size / 1024:.0f} KiB): "
              f"{vertices} vertices")


if __name__ == "__main__":
    run_script(main, "render_attribute_pictures")
