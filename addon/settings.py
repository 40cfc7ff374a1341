# SPDX-License-Identifier: GPL-3.0-or-later
"""Every setting of the add-on as data, without bpy: the core's options and the add-on's own.

The core's options are esr_native.RemeshOptions.field_info(), one dict per field, defined once
in native/esr/core/options.h. The add-on's own settings (how the target is given, which Blender
data feed the remesher) are ADDON_SETTINGS below, in the same shape. properties.py makes the
Blender properties of the scene and of the operator from these dicts, panels.py lays them out,
and scripts/settings_table.py writes the README's settings table from them.

Each dict: keyword (the Blender property, the bpy.ops and api.remesh_object keyword), label,
description, type ('bool', 'int', 'float', 'enum', 'string'), unit ('plain', 'count', 'angle',
'length', 'factor'), level ('basic', 'advanced'), default, min, max, soft_min, soft_max; a
core option has `name` (its RemeshOptions field), an enum has `items`. A setting that names
data of one object (a vertex group) has `names`, the object's collection it names an item of:
it is kept on each object (Object.esr_settings), not on the scene, so that it follows the
object it was chosen for. Angles are radians, as everywhere in Blender's Python API;
interfaces show them in degrees.
"""
import math

INT32_MAX = 2**31 - 1  # Blender's IntProperty is 32-bit

# A closed surface of V vertices has about 2V faces; equilateral ones of edge L cover
# (sqrt(3) / 4) L^2 each, so V = 2 A / (sqrt(3) L^2) for a surface of area A.
EQUILATERAL_AREA_PER_VERTEX = math.sqrt(3.0) / 2.0

TARGET_MODES = (
    ('RATIO', "Ratio", "The input's vertex count times a ratio, and at least Min Vertices"),
    ('COUNT', "Vertex Count", "A number of output vertices"),
    ('EDGE_LENGTH', "Edge Length", "An edge length in scene units, turned into a vertex count "
                                   "by the surface's area (object scale applied)"),
)
# The setting that gives the target in each mode; a script that passes one of them alone
# chooses its mode.
TARGET_VALUE = {'RATIO': "target_ratio", 'COUNT': "target_vertices",
                'EDGE_LENGTH': "target_edge_length"}

# The default target: the input's count, and at least this many vertices, so that what a
# newcomer clicks first (Blender's cube: 8 vertices) gives a useful mesh and a dense scan keeps
# its resolution (docs/DESIGN.md, "The default target").
DEFAULT_MIN_VERTICES = 2000

# How the target is given (target_vertices, the count itself, is the core's option), which
# Blender data feed the remesher, and what the result keeps of the input.
TARGET_SETTINGS = (
    dict(keyword="target_mode", label="Target", type="enum", unit="plain", level="basic",
         items=TARGET_MODES, default='RATIO',
         description="How the number of output vertices is given"),
    dict(keyword="target_ratio", label="Ratio", type="float", unit="plain", level="basic",
         default=1.0, min=0.001, max=100.0, soft_min=0.05, soft_max=4.0,
         description="Output vertices over input vertices (after modifiers, if applied)"),
    dict(keyword="min_vertices", label="Min Vertices", type="int", unit="count", level="basic",
         default=DEFAULT_MIN_VERTICES, min=0, max=INT32_MAX, soft_min=0, soft_max=100_000,
         description="In Ratio mode, at least this many output vertices, so low-poly objects "
                     "get a useful result; 0 for none"),
    dict(keyword="target_edge_length", label="Edge Length", type="float", unit="length",
         level="basic", default=0.1, min=1e-6, max=1e6, soft_min=0.001, soft_max=1.0,
         description="Edge length of the result in scene units (like Voxel Remesh's voxel "
                     "size), object scale applied: a closed surface of area A gets "
                     "2A / (sqrt(3) L^2) vertices"),
)

INPUT_SETTINGS = (
    dict(keyword="use_sharp_edges", label="Sharp Edges as Features", type="bool", unit="plain",
         level="basic", default=True,
         description="Keep the edges marked sharp as feature curves, in addition to the creases "
                     "found by the feature angle"),
    dict(keyword="density_group", label="Density Group", type="string", unit="plain",
         level="basic", default="", names="vertex_groups",
         description="Vertex group whose weights ask for more vertices (weight 1 = Painted "
                     "Density times denser); empty for none. Each object keeps its own"),
    dict(keyword="density_strength", label="Strength", type="float", unit="factor",
         level="basic", default=1.0, min=0.0, max=1.0, soft_min=0.0, soft_max=1.0,
         description="Scales the density group's weights"),
    dict(keyword="apply_modifiers", label="Apply Modifiers", type="bool", unit="plain",
         level="basic", default=True,
         description="Remesh the mesh with its modifiers applied (as displayed), not the "
                     "original data"),
)
# What happens in the scene once the result is made. The result lies exactly on the original,
# so with both shown the viewport mixes the two meshes (z-fighting).
OUTPUT_SETTINGS = (
    dict(keyword="hide_original", label="Hide Original", type="bool", unit="plain",
         level="basic", default=True,
         description="Hide each original once its result is made (it stays in the outliner, "
                     "where its eye shows it again; undo brings it back)"),
)

# What the result keeps of the input (attribute_transfer.py, attribute_borders.py).
KEEP_SETTINGS = (
    dict(keyword="keep_attributes", label="Keep Attributes", type="bool", unit="plain",
         level="basic", default=True,
         description="Carry UV maps, vertex groups, shape keys, colors, materials, shading, "
                     "edge marks and other attributes over to the result, exactly, by where "
                     "each new vertex lies on the original surface; copy the parent and, when "
                     "not applied, the modifiers"),
    dict(keyword="keep_borders", label="Keep Island Borders", type="bool",
         unit="plain", level="basic", default=True,
         description="Keep the borders of UV islands (every UV map), corner-color jumps, seams "
                     "and material borders as curves no new face crosses, so each face lies in "
                     "one island and one material (nothing to keep on a mesh without them)"),
)
ADDON_SETTINGS = TARGET_SETTINGS + INPUT_SETTINGS + KEEP_SETTINGS + OUTPUT_SETTINGS


def quality_setting(presets, field_info):
    """The Quality enum over the core's presets (`presets`: esr_native.quality_presets(),
    defined once in native/esr/core/quality.h); items are the preset names in capitals."""
    items = tuple((p["name"].upper(), p["label"], p["description"]) for p in presets)
    default = next(p["name"].upper() for p in presets if p["default"])
    label = {info["name"]: info["label"] for info in field_info}
    swept = ", ".join(label[name] for name in presets[0]["options"])
    return dict(keyword="quality", label="Quality", type="enum", unit="plain", level="basic",
                items=items, default=default,
                description="Few sweeps and fast, or more sweeps for better triangles: a preset "
                            f"of {swept}; any of these changed from its default under Advanced "
                            "overrides it")


def all_settings(field_info, presets):
    """Every setting: how the target is given, the quality preset (`presets`:
    esr_native.quality_presets()), the core's options (`field_info`:
    RemeshOptions.field_info()), the Blender data that feed the remesher, what the result
    keeps of the input, then what is done with the result."""
    return [dict(s) for s in (*TARGET_SETTINGS, quality_setting(presets, field_info), *field_info,
                              *INPUT_SETTINGS, *KEEP_SETTINGS, *OUTPUT_SETTINGS)]


def quality_name(settings):
    """The core's name of the chosen preset (settings["quality"] is its enum item)."""
    return settings["quality"].lower()


def target_mode_of(given, mode=None):
    """The target mode: `mode` when given, else the mode of the one target value in `given`
    (keywords a caller passed), else None. ValueError when several are given without a mode."""
    if mode is not None:
        return mode
    chosen = [m for m, keyword in TARGET_VALUE.items() if keyword in given]
    if len(chosen) > 1:
        names = ", ".join(TARGET_VALUE[m] for m in chosen)
        raise ValueError(f"{names} each give the target: pass one, or target_mode too")
    return chosen[0] if chosen else None


def target_vertex_count(settings, input_vertex_count, area):
    """N_target from the settings for an input of `input_vertex_count` used vertices and a
    surface of world-space `area` (0 keeps the input's count, as in RemeshOptions)."""
    mode = settings["target_mode"]
    if mode == 'RATIO':
        by_ratio = round(settings["target_ratio"] * input_vertex_count)
        return max(1, by_ratio, int(settings["min_vertices"]))
    if mode == 'COUNT':
        return int(settings["target_vertices"])
    if mode == 'EDGE_LENGTH':
        length = settings["target_edge_length"]
        return max(1, round(area / (EQUILATERAL_AREA_PER_VERTEX * length * length)))
    raise ValueError(f"target_mode must be one of {', '.join(TARGET_VALUE)}, got {mode!r}")


def _shown(setting, value):
    if setting["unit"] == "angle":
        return f"{math.degrees(value):g}°"
    return f"{value:g}" if isinstance(value, float) else str(value)


# Blender stores float properties as float32: a bound such as 180 degrees (pi) comes back up
# to one float32 step beyond it, and is taken as the bound itself.
FLOAT32_STEP = 2.0**-23


def checked_value(setting, value):
    """`value` if inside the setting's [min, max] (a float32 step beyond a bound counts as the
    bound); else ValueError naming the keyword, angles shown in degrees, with a hint when
    degrees were passed where radians belong."""
    low, high = setting.get("min"), setting.get("max")
    if low is None or high is None or low <= value <= high:
        return value
    for bound in (low, high):
        if isinstance(value, float) and abs(value - bound) <= FLOAT32_STEP * max(1.0, abs(bound)):
            return bound
    message = (f"{setting['keyword']} must be in [{_shown(setting, low)}, "
               f"{_shown(setting, high)}], got {_shown(setting, value)}")
    if setting["unit"] == "angle":
        message += (f" ({value:g} radians: angles are given in radians, "
                    f"e.g. math.radians({value:g}))")
    raise ValueError(message)
