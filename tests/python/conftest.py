"""Shared fixtures for the module and CLI tests (run under Debian's python3, the interpreter
Blender uses). The build folder comes from ESR_BUILD_DIR (default: build/ beside tests/)."""
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ESR_BUILD_DIR", ROOT / "build"))
MODELS = pathlib.Path(os.environ.get("ESR_MODELS_DIR", ROOT.parent / "shared" / "models"))

sys.path.insert(0, str(BUILD / "python"))


@pytest.fixture(scope="session")
def native():
    import esr_native
    return esr_native


@pytest.fixture(scope="session")
def cli():
    path = BUILD / "bin" / "esr-remesh"
    assert path.exists(), f"{path} is missing: build first"
    return str(path)


@pytest.fixture
def models():
    if not (MODELS / "cow.off").exists():
        pytest.skip(f"models not found in {MODELS}")
    return MODELS
