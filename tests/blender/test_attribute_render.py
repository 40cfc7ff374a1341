"""The textured cow remeshed with Keep Attributes and Keep Island Borders renders like the
original: its checker, read through the carried UV map, matches the original's from three
views (Cycles on the CPU, small images), away from the silhouettes, where the two surfaces
differ by the remeshing error."""
import math

import bpy
import numpy as np

from test_addon_inprocess import _open_sample
from test_attribute_transfer import requires_map
from test_samples import addon  # noqa: F401  (the staged add-on, reused when registered)

RESOLUTION = 96          # pixels per side
SAMPLES = 4              # Cycles samples per pixel: an emission shader needs few
SILHOUETTE_PIXELS = 2    # pixels within this of either silhouette are left out
# Mean absolute difference per pixel over the colour range. Measured (Blender 3.4): 0.0078,
# 0.0085 and 0.0116 for the three views with the UV seam kept as a constraint curve (0.0071,
# 0.0080 and 0.0115 without); 0.34-0.35 when the result carries no UV map.
MEAN_DIFFERENCE = 0.02
# (azimuth, elevation) about the bounding box's centre: both sides and from above the head
VIEWS = ((math.radians(90), math.radians(10)), (math.radians(270), math.radians(-10)),
         (math.radians(30), math.radians(40)))
DISTANCE = 0.9  # the camera's distance over the bounding box diagonal


def emission_only(material):
    """The material's texture straight to the output: no lights, no shading, only the
    texture as read through the UV map."""
    tree = material.node_tree
    texture = next(n for n in tree.nodes if n.type == 'TEX_IMAGE')
    emission = tree.nodes.new("ShaderNodeEmission")
    output = next(n for n in tree.nodes if n.type == 'OUTPUT_MATERIAL')
    tree.links.new(texture.outputs["Color"], emission.inputs["Color"])
    tree.links.new(emission.outputs["Emission"], output.inputs["Surface"])


def render_setup(scene):
    scene.render.engine = 'CYCLES'
    scene.cycles.device = 'CPU'
    scene.cycles.samples = SAMPLES
    if hasattr(scene.cycles, "use_denoising"):
        scene.cycles.use_denoising = False
    scene.render.resolution_x = scene.render.resolution_y = RESOLUTION
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = True
    scene.view_settings.view_transform = 'Standard'
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    return camera


def aim(camera, target, azimuth, elevation):
    """The camera on a sphere around `target`'s bounding box, looking at its centre."""
    corners = np.array([target.matrix_world @ v.co for v in target.data.vertices])
    centre = 0.5 * (corners.min(axis=0) + corners.max(axis=0))
    radius = DISTANCE * float(np.linalg.norm(np.ptp(corners, axis=0)))
    direction = np.array([math.cos(elevation) * math.cos(azimuth),
                          math.cos(elevation) * math.sin(azimuth), math.sin(elevation)])
    camera.location = tuple(centre + radius * direction)
    look = camera.location - type(camera.location)(tuple(centre))
    camera.rotation_euler = look.to_track_quat('Z', 'Y').to_euler()


def render(scene, path):
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(str(path))
    try:
        pixels = np.array(image.pixels[:], dtype=np.float64).reshape(RESOLUTION, RESOLUTION, 4)
    finally:
        bpy.data.images.remove(image)
    return pixels


def inside(alpha, margin):
    """Pixels covered by the object and at least `margin` pixels from its silhouette."""
    covered = alpha > 0.99
    for _ in range(margin):
        shrunk = covered.copy()
        shrunk[1:] &= covered[:-1]
        shrunk[:-1] &= covered[1:]
        shrunk[:, 1:] &= covered[:, :-1]
        shrunk[:, :-1] &= covered[:, 1:]
        covered = shrunk
    return covered


@requires_map
def test_textured_cow_renders_like_the_original_from_three_views(addon, api, tmp_path):
    _open_sample("textured_cow")
    obj = bpy.data.objects["cow"]
    new_obj = api.remesh_object(obj, apply_modifiers=False, keep_borders=True)
    emission_only(obj.material_slots[0].material)
    scene = bpy.context.scene
    camera = render_setup(scene)
    differences = []
    for index, (azimuth, elevation) in enumerate(VIEWS):
        aim(camera, obj, azimuth, elevation)
        images = []
        for shown, hidden in ((obj, new_obj), (new_obj, obj)):
            shown.hide_render, hidden.hide_render = False, True
            images.append(render(scene, tmp_path / f"{shown.name}_{index}.png"))
        original, result = images
        both = inside(original[..., 3], SILHOUETTE_PIXELS) & inside(result[..., 3],
                                                                      SILHOUETTE_PIXELS)
        assert both.mean() > 0.1  # the cow fills the view
        differences.append(float(np.abs(original[..., :3] - result[..., :3])[both].mean()))
    assert max(differences) <= MEAN_DIFFERENCE, differences
