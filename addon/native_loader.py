# SPDX-License-Identifier: GPL-3.0-or-later
"""Loads the native core `esr_native` built for the Python this Blender runs.

The add-on holds one build per CPython ABI, each in a folder named by its tag with the shared
libraries it needs beside it (found through its $ORIGIN runpath):

    explicit_remesh/cp311/esr_native.cpython-311-x86_64-linux-gnu.so   Blender 3.4, 4.1 - 5.0
    explicit_remesh/cp311/libOpenMeshCore.so.9.0
    explicit_remesh/cp313/esr_native.cpython-313-x86_64-linux-gnu.so   Blender 5.1+
    explicit_remesh/cp313/libOpenMeshCore.so.11.0

`load()` imports the one matching `sys.version_info`. A failed import is not an error of the
add-on's registration: the reason is kept in `error` and the sidebar panel shows it instead of
the operator (no build for this Python, a missing library, another platform...). Nothing here
touches bpy.
"""
import importlib.machinery
import importlib.util
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
MODULE = "esr_native"

native = None  # the module once loaded
error = None   # why it could not be loaded, as a one-line string


def abi_tag(version_info=sys.version_info):
    """The folder of the build for a CPython version: (3, 13) -> "cp313"."""
    return f"cp{version_info[0]}{version_info[1]}"


def python_of(tag):
    """ "cp313" -> "3.13", the Python version a build folder is for."""
    return f"{tag[2]}.{tag[3:]}"


def builds(folder=HERE):
    """The ABI tags of the builds the add-on holds, sorted."""
    return sorted(p.parent.name for p in folder.glob(f"cp3*/{MODULE}.*")
                  if _is_extension(p.name))


def _is_extension(filename):
    return any(filename.endswith(s) for s in importlib.machinery.EXTENSION_SUFFIXES)


def _module_file(folder):
    """The extension module in `folder` that this interpreter can import, or None."""
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / f"{MODULE}{suffix}"
        if path.is_file():
            return path
    return None


def _import(name, path):
    """The extension module at `path`, imported as `name` (in sys.modules once it loaded)."""
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)  # the dynamic loader runs here
    spec.loader.exec_module(module)
    sys.modules[name] = module
    return module


def load(folder=HERE, package=__package__):
    """Imports `<package>.esr_native` once from `folder`'s build for this Python; returns the
    module, or None with `error` set. A module already in sys.modules under that name (a test
    may put one there) is used as it is."""
    global native, error
    if native is not None:
        return native
    name = f"{package}.{MODULE}"
    if name in sys.modules:
        native, error = sys.modules[name], None
        return native
    tag = abi_tag()
    path = _module_file(folder / tag)
    if path is None:
        held = ", ".join(f"Python {python_of(t)} ({t})" for t in builds(folder)) or "none"
        native, error = None, (f"no build for this Blender's Python {python_of(tag)} ({tag}); "
                               f"the add-on holds builds for: {held}")
        return None
    try:
        module = _import(name, path)
    except Exception as exc:  # ImportError, OSError from the dynamic loader, ...
        native, error = None, f"{tag}/{path.name}: {_describe(exc)}"
        return None
    native, error = module, None
    return native


def _describe(exc):
    text = " ".join(str(exc).split()) or "no message"
    return f"{type(exc).__name__}: {text}"
