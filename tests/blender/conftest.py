"""Fixtures for tests that run inside `blender -b` (see run.py)."""
import os
import pathlib
import sys

import bpy
import pytest

import blender_process

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ESR_BUILD_DIR", ROOT / "build"))


def pytest_report_header(config):
    return f"blender: {blender_process.describe()}"


@pytest.fixture(autouse=True)
def fresh_scene():
    """Every test starts from the factory scene and leaves nothing behind."""
    bpy.ops.wm.read_homefile(use_empty=False, app_template="")
    yield
    bpy.ops.wm.read_homefile(use_empty=False, app_template="")


@pytest.fixture(scope="session")
def native():
    sys.path.insert(0, str(BUILD / "python"))
    import esr_native
    return esr_native


# Both need an `addon` fixture, which each test module defines for itself (staging the add-on
# package its own way); these resolve to the requesting module's.
@pytest.fixture
def conversion(addon):
    from explicit_remesh import conversion
    return conversion


@pytest.fixture
def api(addon):
    from explicit_remesh import api
    return api
