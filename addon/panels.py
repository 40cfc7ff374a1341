# SPDX-License-Identifier: GPL-3.0-or-later
"""VIEW3D_PT_esr: the sidebar's "Remesh" tab, and the Object menu entry.

When the native module failed to load, only VIEW3D_PT_esr is registered and it shows the
reason instead of the settings and the operator.
"""
import json
import textwrap

import bpy

from . import native_loader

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
        settings = context.scene.esr_settings
        obj = context.active_object

        col = layout.column(align=True)
        col.prop(settings, "target_mode", text="")
        if settings.target_mode == 'RATIO':
            col.prop(settings, "target_ratio")
        else:
            col.prop(settings, "target_vertex_count")

        col = layout.column(align=True)
        col.prop(settings, "feature_angle_rad")
        col.prop(settings, "use_sharp_edges")
        col.prop(settings, "keep_boundaries")
        col.prop(settings, "apply_modifiers")

        col = layout.column(align=True)
        if obj is not None and obj.type == 'MESH':
            col.prop_search(settings, "density_group", obj, "vertex_groups", text="Density")
        else:
            col.prop(settings, "density_group", text="Density")
        sub = col.column(align=True)
        sub.active = bool(settings.density_group)
        sub.prop(settings, "density_strength")
        sub.prop(settings, "painted_density_ratio")
        col.prop(settings, "density_contrast")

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
        settings = context.scene.esr_settings
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        col = layout.column(align=True)
        col.prop(settings, "smoothness_angle_rad")
        col.prop(settings, "distance_angle_rad")
        col = layout.column(align=True)
        col.prop(settings, "curvature_alpha")
        col.prop(settings, "density_smoothing_iterations")
        col = layout.column(align=True)
        col.prop(settings, "area_steps")
        col.prop(settings, "area_iterations_per_step")
        col.prop(settings, "regularize")
        col.prop(settings, "regularization_rounds")
        col.prop(settings, "angle_iterations")
        col = layout.column(align=True)
        col.prop(settings, "patch_lifetime_factor")
        col.prop(settings, "random_seed")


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
