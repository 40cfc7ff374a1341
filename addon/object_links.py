# SPDX-License-Identifier: GPL-3.0-or-later
"""What links an object to the rest of the scene, copied from the original to its remeshed
copy: the parent (so the copy moves with it) and the modifiers (so an Armature modifier, with
the vertex groups attribute_transfer carried, deforms the copy with the same rig).

Modifiers are copied only when they were not applied to the remeshed mesh (Apply Modifiers
off): applied ones are in the result already, and a second Subdivision or Armature would
apply them twice. Nothing here calls bpy.ops or changes the original.
"""

# Modifier properties that are not settings (Blender's bookkeeping, set by modifiers.new).
NOT_SETTINGS = {"rna_type", "name", "type", "is_override_data", "persistent_uid",
                "is_active", "is_override_data_editable"}


def copy_parent(original, obj):
    """Gives `obj` the parent of `original`, with the same parent inverse and local matrix,
    so it sits where `original` does."""
    if original.parent is None:
        return
    obj.parent = original.parent
    obj.parent_type = original.parent_type
    if original.parent_type == 'BONE':
        obj.parent_bone = original.parent_bone
    obj.matrix_parent_inverse = original.matrix_parent_inverse.copy()
    obj.matrix_basis = original.matrix_basis.copy()


def copy_modifiers(original, obj):
    """Adds `original`'s modifiers to `obj`, in order, with their settings (and a Geometry
    Nodes modifier's inputs). Returns the names of settings that could not be copied."""
    skipped = []
    for modifier in original.modifiers:
        copy = obj.modifiers.new(modifier.name, modifier.type)
        for prop in modifier.bl_rna.properties:
            name = prop.identifier
            if name in NOT_SETTINGS or prop.is_readonly:
                continue
            try:
                setattr(copy, name, getattr(modifier, name))
            except (AttributeError, TypeError, ValueError, RuntimeError):
                skipped.append(f"{modifier.name}.{name}")
        if modifier.type != 'NODES':
            continue
        for key in modifier.keys():  # a Geometry Nodes modifier's inputs are ID properties
            try:
                copy[key] = modifier[key]
            except (TypeError, ValueError):
                skipped.append(f"{modifier.name}[{key!r}]")
    return skipped
