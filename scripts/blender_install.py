"""Installs and enables the add-on zip inside a running Blender as its own UI does, and finds
the enabled package; for scripts/demo_blender.py and the package tests (tests/blender).

Blender 3.x: Preferences > Add-ons > Install (preferences.addon_install, addon_enable), the
package is `explicit_remesh`. Blender 4.2+: Install from Disk into the "user_default"
extension repository (extensions.package_install_files, enabled on install), the package is
`bl_ext.user_default.explicit_remesh`.
"""
import importlib

import bpy

PACKAGE = "explicit_remesh"
EXTENSION_REPO = "user_default"


def has_extensions():
    return tuple(bpy.app.version) >= (4, 2, 0)


def install(zip_path):
    """Installs and enables `zip_path`; returns the operators' results, e.g.
    {"install": ["FINISHED"], "enable": ["FINISHED"]}."""
    if has_extensions():
        result = bpy.ops.extensions.package_install_files(
            filepath=str(zip_path), repo=EXTENSION_REPO, enable_on_install=True)
        return {"install": sorted(result), "enable": sorted(result)}
    install_result = bpy.ops.preferences.addon_install(filepath=str(zip_path), overwrite=True)
    return {"install": sorted(install_result),
            "enable": sorted(bpy.ops.preferences.addon_enable(module=PACKAGE))}


def enabled_module_name():
    """The name under which the add-on is enabled; LookupError when it is not."""
    for name in bpy.context.preferences.addons.keys():
        if name == PACKAGE or name.endswith("." + PACKAGE):
            return name
    raise LookupError(f"the add-on {PACKAGE} is not enabled (enabled: "
                      f"{sorted(bpy.context.preferences.addons.keys())})")


def enabled_package():
    """The enabled add-on's package."""
    return importlib.import_module(enabled_module_name())


def disable():
    """Disables the add-on; returns the operator's result."""
    return sorted(bpy.ops.preferences.addon_disable(module=enabled_module_name()))
