# SPDX-License-Identifier: GPL-3.0-or-later
"""Explicit Remesh: remeshes triangle surfaces by the method of Surazhsky & Gotsman (2003).

Blender 3.x reads `bl_info` (it must stay a literal: Blender parses it without running this
file); 4.2+ extensions read `blender_manifest.toml`. `bl_info["version"]` is the one version:
`build_addon.py` refuses to build when the manifest says otherwise.

If the native module `esr_native` cannot be loaded, only the sidebar panel is registered, and
it shows why (see native_loader.py).

Scripts call `explicit_remesh.remesh_object(obj, target_vertices=5000, ...)` (api.py; in 4.2+
`bl_ext.<repo>.explicit_remesh.remesh_object`). It is looked up on first use, so importing the
package needs neither bpy's registration nor the native module.
"""

bl_info = {
    "name": "Explicit Remesh",
    "author": "Explicit Remesh contributors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Remesh, and Object > Explicit Remesh",
    "description": "Remesh triangle surfaces into near-equilateral, valence-6 meshes "
                   "(Surazhsky & Gotsman 2003)",
    "category": "Mesh",
}

from . import native_loader  # noqa: E402  (bl_info first, as Blender expects)

# Submodules registered in this order and unregistered in reverse; filled by register().
_registered = []


def register():
    from . import panels
    if native_loader.load() is None:
        modules = [panels]
    else:
        from . import properties, operators
        modules = [properties, operators, panels]
    try:
        for module in modules:
            module.register()
            _registered.append(module)
    except BaseException:
        # Undo the part that succeeded, then let the error reach Blender's add-on manager.
        unregister()
        raise


def __getattr__(name):
    """`remesh_object` of api.py, imported when first asked for."""
    if name == "remesh_object":
        from .api import remesh_object
        return remesh_object
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def unregister():
    while _registered:
        _registered.pop().unregister()
