# SPDX-License-Identifier: GPL-3.0-or-later
"""VIEW3D_PT_esr: the sidebar's "Remesh" tab, and the Object menu entry.

The settings are laid out from their definitions (settings.py): draw_basic and draw_advanced
serve the sidebar and the operator's redo panel alike. When the native module failed to load,
only VIEW3D_PT_esr is registered and it shows the reason instead of the settings and the
operator.
"""
import json
import textwrap

import bpy

from . import native_loader, settings as spec

OPERATOR_IDNAME = "object.explicit_remesh"  # OBJECT_OT_esr_remesh.bl_idname
REASON_WRAP = 42                             # characters per label line of the failure reason


def unavailable_lines(reason):
    """The panel's text when esr_native could not be loaded."""
    lines = ["The native module could not be loaded:"]
    lines += textwrap.wrap(reason or "unknown reason", REASON_WRAP) or ["unknown reason"]
    lines.append("Reinstall the add-on built for this platform.")
    return lines


def draw_unavailable(layout, reason):
    box = layout.box()
    for i, line in enumerate(unavailable_lines(reason)):
        box.label(text=line, icon='ERROR' if i == 0 else 'NONE')

def draw_stats(layout, text):
    try:
        stats = json.loads(text)
        after = stats["quality_after"]
    except (ValueError, KeyError, TypeError):
        return
    box = layout.box()
    box.label(text="Result", icon='INFO')
    box.label(text=f"{after.get('vertices', '?')} vertices, "
                   f"{after.get('irregular_percent', 0.0):.1f}% irregular")
    box.label(text=f"min angle {after.get('min_angle_deg', 0.0):.1f}°, "
                   f"mean min {after.get('mean_min_angle_deg', 0.0):.1f}°")


# The sidebar's layout, by keyword. The target block shows the value of the chosen target mode;
# the basic settings follow in these groups, and any basic setting not named here (a new
# option of the core) after them; the advanced ones are shown in their definition order.
TARGET_EXTRA = {'RATIO': ("min_vertices",)}  # shown below the mode's own value
BASIC_GROUPS = (
    ("feature_angle", "use_sharp_edges", "keep_boundaries", "apply_modifiers"),
    ("density_group", "density_strength", "painted_density_ratio", "density_contrast"),
)
NEEDS_DENSITY_GROUP = {"density_strength", "painted_density_ratio"}


def basic_groups():
    """BASIC_GROUPS, and a last group of the basic settings they do not name."""
    from . import properties
    named = set(spec.TARGET_VALUE.values()) | {"target_mode", "min_vertices"}
    named.update(*BASIC_GROUPS)
    rest = tuple(s["keyword"] for s in properties.SETTINGS
                 if s["level"] == "basic" and s["keyword"] not in named)
    return BASIC_GROUPS + ((rest,) if rest else ())


def advanced_keywords():
    from . import properties
    return tuple(s["keyword"] for s in properties.SETTINGS if s["level"] == "advanced")


def draw_target(layout, data):
    col = layout.column(align=True)
    col.prop(data, "target_mode", text="")
    col.prop(data, spec.TARGET_VALUE[data.target_mode])
    for keyword in TARGET_EXTRA.get(data.target_mode, ()):
        col.prop(data, keyword)


def draw_basic(layout, data, obj):
    """The target and the basic settings of `data` (Scene.esr_settings or the operator)."""
    draw_target(layout, data)
    for group in basic_groups():
        col = layout.column(align=True)
        for keyword in group:
            row = col.row(align=True)
            row.active = keyword not in NEEDS_DENSITY_GROUP or bool(data.density_group)
            if keyword == "density_group" and obj is not None and obj.type == 'MESH':
                row.prop_search(data, keyword, obj, "vertex_groups", text="Density")
            else:
                row.prop(data, keyword)


def draw_advanced(layout, data):
    col = layout.column(align=True)
    for keyword in advanced_keywords():
        col.prop(data, keyword)


def draw_settings(layout, data, obj, *, advanced):
    """The operator's redo panel: the sidebar's settings, the advanced ones below a label."""
    draw_basic(layout, data, obj)
    if advanced:
        layout.label(text="Advanced")
        draw_advanced(layout, data)


class VIEW3D_PT_esr(bpy.types.Panel):
    bl_idname = "VIEW3D_PT_esr"
    bl_label = "Explicit Remesh"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Remesh"

    def draw(self, context):
        layout = self.layout
        if native_loader.native is None:
            draw_unavailable(layout, native_loader.error)
            return
        obj = context.active_object
        draw_basic(layout, context.scene.esr_settings, obj)
        layout.operator(OPERATOR_IDNAME, icon='MOD_REMESH')
        if obj is not None and "esr_stats" in obj:
            draw_stats(layout, obj["esr_stats"])


class VIEW3D_PT_esr_advanced(bpy.types.Panel):
    bl_idname = "VIEW3D_PT_esr_advanced"
    bl_label = "Advanced"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Remesh"
    bl_parent_id = "VIEW3D_PT_esr"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        draw_advanced(layout, context.scene.esr_settings)


def menu_entry(self, context):
    self.layout.operator(OPERATOR_IDNAME, icon='MOD_REMESH')


_registered_classes = []
_menu_added = False


def register():
    global _menu_added
    # Only the main panel when the native module is missing: it shows why.
    classes = [VIEW3D_PT_esr]
    if native_loader.native is not None:
        classes.append(VIEW3D_PT_esr_advanced)
    for cls in classes:
        bpy.utils.register_class(cls)
        _registered_classes.append(cls)
    if native_loader.native is not None:
        bpy.types.VIEW3D_MT_object.append(menu_entry)
        _menu_added = True


def unregister():
    global _menu_added
    if _menu_added:
        bpy.types.VIEW3D_MT_object.remove(menu_entry)
        _menu_added = False
    while _registered_classes:
        bpy.utils.unregister_class(_registered_classes.pop())
