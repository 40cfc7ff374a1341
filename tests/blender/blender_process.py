"""Which Blender runs the tests, and how to start a fresh one of the same kind.

Blender comes as a program (`blender -b`, Debian's 3.4 and 4.3) or as a Python module (PyPI's
`bpy`, 4.5 and 5.2), where bpy.app.binary_path is empty: a second Blender is then the same
Python running the script, which imports bpy itself.
"""
import os
import platform
import subprocess
import sys

import bpy

IS_MODULE = not bpy.app.binary_path
KIND = "module" if IS_MODULE else "program"
VERSION = tuple(bpy.app.version)
# Blender 4.2 turned add-ons into extensions: installed by `extension install-file` (program)
# or bpy.ops.extensions.package_install_files (module), imported as bl_ext.<repo>.<id>.
HAS_EXTENSIONS = VERSION >= (4, 2, 0)
EXTENSION_REPO = "user_default"
TIMEOUT_S = 600  # a whole Blender run, remeshing included; generous for 2 cores


def describe():
    """e.g. "Blender 4.3.2 (program /usr/bin/blender, Python 3.13.5)", or for PyPI's bpy
    "Blender 4.5.18 LTS (module in VENV, Python 3.11.2)"."""
    where = f"in {sys.prefix}" if IS_MODULE else bpy.app.binary_path
    return f"Blender {bpy.app.version_string} ({KIND} {where}, Python {platform.python_version()})"


def script_command(script, args=(), user_preferences=False):
    """The command that runs `script` in a fresh background Blender, with `args` after "--";
    the program starts from factory settings unless `user_preferences` (then it loads the
    preferences of BLENDER_USER_CONFIG, with the add-ons enabled there)."""
    tail = ["--", *map(str, args)]
    if IS_MODULE:
        return [sys.executable, str(script), *tail]
    startup = [] if user_preferences else ["--factory-startup"]
    return [bpy.app.binary_path, "-b", *startup, "-noaudio", "--python", str(script), *tail]


def program_command(args):
    """`blender <args>` for the program (its --command sub-commands have no module form)."""
    assert not IS_MODULE, "the bpy module has no command line"
    return [bpy.app.binary_path, *map(str, args)]


def run(command, env=None, timeout=TIMEOUT_S):
    """Runs `command` with `env` added to this environment; stdout and stderr together."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run(command, env=full_env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=timeout)
