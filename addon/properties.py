# SPDX-License-Identifier: GPL-3.0-or-later
"""The settings as Blender properties: ESR_PG_settings (Scene.esr_settings, what the sidebar
shows), ESR_PG_object_settings (Object.esr_settings: the settings that name data of one object,
such as its density group, which follow that object: docs/DESIGN.md#density-group-per-object)
and the operator's own properties (every setting), all made here from settings.all_settings().

Each setting is defined once (settings.py; the core's in native/esr/core/options.h): name,
label, description, default and range all come from there. The scene's properties are limited
to the core's range, so the sidebar cannot hold a value the core refuses. The operator's
properties have the range only as their slider's ends, not as a hard limit: Blender clamps a
value beyond a hard limit silently, so `feature_angle=60` (degrees where radians belong) would
become 180 degrees; this way it is refused with a message naming it. Angles are radians
(subtype 'ANGLE' shows degrees), as everywhere in Blender's Python API.
"""
import bpy
import numpy as np
from bpy.props import (BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty,
                       StringProperty)

from . import native_loader, settings as spec

native = native_loader.load()
if native is None:  # only imported once the module loaded; say why if not
    raise ImportError(f"esr_native is unavailable: {native_loader.error}")

SETTINGS = spec.all_settings(native.RemeshOptions.field_info(), native.quality_presets())
BY_KEYWORD = {s["keyword"]: s for s in SETTINGS}
KEYWORDS = tuple(BY_KEYWORD)
OPTIONS = tuple(s for s in SETTINGS if "name" in s)  # the RemeshOptions fields
# Kept on each object, as they name its data (settings.py: `names`); the others on the scene.
OBJECT_KEYWORDS = tuple(s["keyword"] for s in SETTINGS if "names" in s)
SCENE_KEYWORDS = tuple(k for k in KEYWORDS if k not in OBJECT_KEYWORDS)

_SUBTYPES = {"angle": 'ANGLE', "length": 'DISTANCE', "factor": 'FACTOR'}
_FLOAT32_MAX = float(np.finfo(np.float32).max)


def default_settings():
    """{keyword: default} of every setting."""
    return {s["keyword"]: s["default"] for s in SETTINGS}


def settings_from(data):
    """{keyword: value} of every setting, read from the operator."""
    return {keyword: getattr(data, keyword) for keyword in KEYWORDS}


def sidebar_settings(scene, obj=None):
    """{keyword: value} of every setting as the sidebar shows them for `obj`: the scene's, and
    the object's own (the defaults when `obj` is None)."""
    def value(keyword):
        if keyword in SCENE_KEYWORDS:
            return getattr(scene.esr_settings, keyword)
        return BY_KEYWORD[keyword]["default"] if obj is None else getattr(obj.esr_settings, keyword)
    return {keyword: value(keyword) for keyword in KEYWORDS}


def checked_settings(settings):
    """`settings` with every value inside its range; ValueError names the first that is not."""
    return {keyword: spec.checked_value(BY_KEYWORD[keyword], value)
            for keyword, value in settings.items()}


def options_from_settings(settings, input_vertex_count, area=0.0):
    """A validated native RemeshOptions from a {keyword: value} dict for an input of
    `input_vertex_count` used vertices and world-space surface `area` (for an edge-length
    target), with the Quality preset applied first (the options changed from their defaults
    override it). ValueError names the setting when a value is out of range."""
    settings = checked_settings(settings)
    options = native.RemeshOptions()
    for option in OPTIONS:
        setattr(options, option["name"], settings[option["keyword"]])
    options.target_vertex_count = spec.target_vertex_count(settings, input_vertex_count, area)
    options = options.with_quality(spec.quality_name(settings))
    options.validate()
    return options


def blender_range(setting, *, hard):
    """The property's (min, max, soft_min, soft_max) keyword arguments. With `hard`, the core's
    range is the hard limit; without, only the slider's (the type's own limits otherwise)."""
    if setting["type"] == "int":
        clip = lambda x: int(min(max(x, -spec.INT32_MAX - 1), spec.INT32_MAX))  # noqa: E731
        lo, hi = clip(setting["min"]), clip(setting["max"])
        soft_lo, soft_hi = clip(setting["soft_min"]), clip(setting["soft_max"])
        type_lo, type_hi = -spec.INT32_MAX - 1, spec.INT32_MAX
    else:  # float32 may round a bound outwards (pi): checked_value takes it as the bound
        lo, hi = float(setting["min"]), float(setting["max"])
        soft_lo, soft_hi = float(setting["soft_min"]), float(setting["soft_max"])
        type_lo, type_hi = -_FLOAT32_MAX, _FLOAT32_MAX
    if hard:
        return dict(min=lo, max=hi, soft_min=soft_lo, soft_max=soft_hi)
    return dict(min=type_lo, max=type_hi, soft_min=max(lo, soft_lo), soft_max=min(hi, soft_hi))


def blender_property(setting, *, hard_range, options=frozenset({'ANIMATABLE'})):
    """The bpy.props definition of one setting."""
    common = dict(name=setting["label"], description=setting["description"],
                  default=setting["default"], options=set(options))
    kind = setting["type"]
    if kind == "bool":
        return BoolProperty(**common)
    if kind == "string":
        return StringProperty(**common)
    if kind == "enum":
        return EnumProperty(items=setting["items"], **common)
    limits = blender_range(setting, hard=hard_range)
    if kind == "int":
        return IntProperty(**common, **limits)
    if kind == "float":
        return FloatProperty(subtype=_SUBTYPES.get(setting["unit"], 'NONE'), **common, **limits)
    raise ValueError(f"setting {setting['keyword']!r} has unknown type {kind!r}")


def scene_annotations():
    return {k: blender_property(BY_KEYWORD[k], hard_range=True) for k in SCENE_KEYWORDS}


def object_annotations():
    return {k: blender_property(BY_KEYWORD[k], hard_range=True) for k in OBJECT_KEYWORDS}


def operator_annotations():
    # SKIP_SAVE: Blender would otherwise reuse the last run's values as set by the caller, and
    # invoke() could not tell them from the sidebar's.
    return {s["keyword"]: blender_property(s, hard_range=False, options={'SKIP_SAVE'})
            for s in SETTINGS}


ESR_PG_settings = type("ESR_PG_settings", (bpy.types.PropertyGroup,), {
    "__doc__": "Parameters of Explicit Remesh, stored per scene",
    "__annotations__": scene_annotations(),
})

ESR_PG_object_settings = type("ESR_PG_object_settings", (bpy.types.PropertyGroup,), {
    "__doc__": "Parameters of Explicit Remesh that name data of one object, stored on it",
    "__annotations__": object_annotations(),
})

_classes = (ESR_PG_settings, ESR_PG_object_settings)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.esr_settings = PointerProperty(type=ESR_PG_settings)
    bpy.types.Object.esr_settings = PointerProperty(type=ESR_PG_object_settings)


def unregister():
    del bpy.types.Object.esr_settings
    del bpy.types.Scene.esr_settings
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
