# SPDX-License-Identifier: GPL-3.0-or-later
"""VIEW3D_OT_esr_show_irregular: shows the irregular vertices of remeshed objects in a 3D view,
and goes back.

A result carries the color attribute conversion.VALENCE_ATTRIBUTE (black below the optimal
valence, white above, grey when regular: the paper's Fig. 5), made its active color. Blender
shows it only when the viewport's solid shading colors by attribute; this toggle switches that
on (Solid shading, Color: Attribute) and back to the shading the view had. It changes how one
view draws, not the scene, so it makes no undo step.
"""
import bpy

SHOWN = ('SOLID', 'VERTEX')    # (shading.type, shading.color_type); 'VERTEX' is "Attribute"
BLENDER_DEFAULT = ('SOLID', 'MATERIAL')

# The shading each view had before the toggle switched it, by the view's address; a view the
# toggle did not switch (or one of a file loaded since) goes back to Blender's default.
_previous = {}


def showing(shading):
    """True when `shading` (a View3DShading) colors solid shading by attribute."""
    return (shading.type, shading.color_type) == SHOWN


def toggle(space):
    """Switches `space` (a SpaceView3D) to SHOWN, or back to what it had; returns whether
    the irregular vertices are shown now."""
    shading, key = space.shading, space.as_pointer()
    if showing(shading):
        kind, color = _previous.pop(key, BLENDER_DEFAULT)
        shading.color_type = color  # the color first: it is solid shading's own setting
        shading.type = kind
        return False
    _previous[key] = (shading.type, shading.color_type)
    shading.type, shading.color_type = SHOWN
    return True


class VIEW3D_OT_esr_show_irregular(bpy.types.Operator):
    """Color this viewport's solid shading by the remeshed objects' valence attribute
    (black: fewer than 6 neighbours, white: more), or go back to its shading"""
    bl_idname = "view3d.esr_show_irregular"
    bl_label = "Show Irregular Vertices"
    bl_options = {'INTERNAL'}

    @classmethod
    def poll(cls, context):
        space = context.space_data
        return space is not None and space.type == 'VIEW_3D'

    def execute(self, context):
        toggle(context.space_data)
        return {'FINISHED'}


def register():
    bpy.utils.register_class(VIEW3D_OT_esr_show_irregular)


def unregister():
    bpy.utils.unregister_class(VIEW3D_OT_esr_show_irregular)
    _previous.clear()
