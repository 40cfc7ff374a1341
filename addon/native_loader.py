# SPDX-License-Identifier: GPL-3.0-or-later
"""Loads the native core `esr_native` that ships inside the add-on folder.

A failed import is not an error of the add-on's registration: the reason is kept in `error`
and the sidebar panel shows it instead of the operator (a missing library, a module built for
another Python, another platform...). Nothing here touches bpy.
"""

native = None  # the module once loaded
error = None   # why it could not be loaded, as a one-line string


def load():
    """Imports `.esr_native` once; returns the module, or None with `error` set."""
    global native, error
    if native is not None:
        return native
    try:
        from . import esr_native as module
    except Exception as exc:  # ImportError, OSError from the dynamic loader, ...
        native, error = None, _describe(exc)
        return None
    native, error = module, None
    return native


def _describe(exc):
    text = " ".join(str(exc).split()) or "no message"
    return f"{type(exc).__name__}: {text}"
