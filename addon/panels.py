# SPDX-License-Identifier: GPL-3.0-or-later
"""VIEW3D_PT_esr: the sidebar's "Remesh" tab, and the Object menu entry.

The settings are laid out from their definitions (settings.py): draw_target, draw_groups and
draw_advanced serve the sidebar and the operator's redo panel alike. The sidebar adds, for the
active object, the vertex count the settings give (preview.py) and, for a result, its quality
and the toggle that shows its irregular vertices (viewport.py). When the native module failed
to load, only VIEW3D_PT_esr is registered and it shows the reason instead of the settings and
the operator.

A new basic setting gets its row by its keyword in BASIC_GROUPS (or, unnamed there, in a last
group of its own).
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
    # one short line each: the sidebar is about 30 characters wide by default
    layout.label(text="Result", icon='INFO')
    layout.label(text=f"{after.get('vertices', '?')} vertices, "
                      f"{after.get('irregular_percent', 0.0):.1f}% irregular")
    layout.label(text=f"Min angle: {after.get('min_angle_deg', 0.0):.1f}°")
    layout.label(text=f"Mean min angle: {after.get('mean_min_angle_deg', 0.0):.1f}°")


# The sidebar's layout, by keyword. The target block shows the value of the chosen target mode;
# the basic settings follow in these groups, and any basic setting not named here (a new
# option of the core) after them; the advanced ones are shown in their definition order.
TARGET_EXTRA = {'RATIO': ("min_vertices",)}  # shown below the mode's own value
BASIC_GROUPS = (
    ("quality",),
    ("feature_angle", "use_sharp_edges", "keep_boundaries", "apply_modifiers"),  # the input
    ("density_group", "density_strength", "painted_density_ratio", "density_contrast"),
    ("keep_attributes", "keep_borders"),  # what the result keeps of the input
    ("hide_original",),  # what is done with the result, just above the button
)
NEEDS_DENSITY_GROUP = {"density_strength", "painted_density_ratio"}
# The icon beside a setting that names an object's data (settings.py: `names`).
NAMES_ICON = {"vertex_groups": 'GROUP_VERTEX'}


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


def draw_groups(layout, data, own):
    """The basic settings other than the target. `own(keyword)` gives, for a setting that
    names an object's data, (the data holding it, the object it names data of); the object is
    None where the name is typed (the redo panel), and the row is left out when there is no
    data (the sidebar without an active mesh)."""
    from . import properties
    holder, _ = own("density_group")
    has_density_group = holder is not None and bool(holder.density_group)
    for group in basic_groups():
        col = layout.column(align=True)
        for keyword in group:
            setting = properties.BY_KEYWORD[keyword]
            if "names" in setting:
                draw_object_data_name(col, setting, *own(keyword))
                continue
            row = col.row(align=True)
            row.active = keyword not in NEEDS_DENSITY_GROUP or has_density_group
            row.prop(data, keyword)


def draw_object_data_name(col, setting, holder, obj):
    """A setting naming an item of `obj`'s `setting["names"]` (a vertex group): searched in
    `obj`, the object that keeps the setting, so that the field shows red only when that
    object lost the item; typed when `obj` is None (the operator's, which says when each
    object used its own). The label gets a row of its own: beside the field it is cut short
    in the sidebar's default width."""
    if holder is None:
        return
    icon = NAMES_ICON.get(setting["names"], 'NONE')
    if obj is None and not holder.properties.is_property_set(setting["keyword"]):
        col.label(text=f"{setting['label']}: each object's own", icon=icon)
        return
    col.label(text=setting["label"])
    if obj is None:
        col.prop(holder, setting["keyword"], text="", icon=icon)
    else:
        col.prop_search(holder, setting["keyword"], obj, setting["names"], text="", icon=icon)


def in_object(obj):
    """draw_groups' `own` for the sidebar: the settings an object keeps are the active object
    `obj`'s own (none without an active mesh)."""
    def own(keyword):
        if obj is None or obj.type != 'MESH':
            return None, None
        return obj.esr_settings, obj
    return own


def draw_advanced(layout, data):
    col = layout.column(align=True)
    for keyword in advanced_keywords():
        col.prop(data, keyword)


def draw_settings(layout, operator, *, advanced):
    """The operator's redo panel: the sidebar's settings, all of them the operator's own (a
    density group typed: the active object is the result, which has none), the advanced ones
    below a label."""
    draw_target(layout, operator)
    draw_groups(layout, operator, lambda keyword: (operator, None))
    if advanced:
        layout.label(text="Advanced")
        draw_advanced(layout, operator)


def draw_expected_count(layout, context, obj):
    """The input's vertex count and the count the settings ask for (preview.py)."""
    from . import preview, properties
    if obj is None or obj.type != 'MESH' or obj.mode != 'OBJECT':
        return
    settings = properties.sidebar_settings(context.scene, obj)
    measure = preview.measure(obj, context.evaluated_depsgraph_get(),
                              settings["apply_modifiers"])
    col = layout.column(align=True)
    col.label(text=f"Input: {measure.vertex_count:,} vertices")
    col.label(text=f"Result: about {preview.expected_vertex_count(settings, measure):,}")


def draw_result(layout, context, obj):
    """The active result's quality, and the toggle that shows its irregular vertices (also
    when another object is active, so that the view can be switched back)."""
    from . import conversion, viewport
    space = context.space_data
    shown = space is not None and space.type == 'VIEW_3D' and viewport.showing(space.shading)
    is_result = obj is not None and "esr_stats" in obj
    if not (is_result or shown):
        return
    box = layout.box()
    if is_result:
        draw_stats(box, obj["esr_stats"])
    can_show = is_result and obj.type == 'MESH' and \
        obj.data.color_attributes.get(conversion.VALENCE_ATTRIBUTE) is not None
    if can_show or shown:
        box.operator(viewport.VIEW3D_OT_esr_show_irregular.bl_idname, icon='VERTEXSEL',
                     depress=shown)


def draw_sidebar(layout, context, obj):
    """The Remesh tab for the active object `obj`: the target and the count it gives, the
    basic settings (Scene.esr_settings, and `obj`'s own), the button, the result."""
    data = context.scene.esr_settings
    draw_target(layout, data)
    draw_expected_count(layout, context, obj)
    draw_groups(layout, data, in_object(obj))
    layout.operator(OPERATOR_IDNAME, icon='MOD_REMESH')
    draw_result(layout, context, obj)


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
        draw_sidebar(layout, context, context.active_object)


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
