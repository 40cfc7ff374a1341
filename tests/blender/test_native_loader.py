"""native_loader picks the build for this Blender's Python among the ABI folders of the
add-on, and says which Python runs and which builds the add-on holds when none matches.

A separate copy of native_loader.py is loaded for each test (its `native`/`error` are module
state), over folders with stand-in files: one process cannot load a second esr_native build
(pybind11 registers its C++ types once), so the real pick is tested in a fresh Blender by
test_addon_package.py (the installed module is this Python's build), and the panel showing
`error` in full by test_addon_inprocess.py.
"""
import importlib.machinery
import sys

import pytest

import source_files

THIS_ABI = f"cp{sys.version_info[0]}{sys.version_info[1]}"
THIS_PYTHON = f"{sys.version_info[0]}.{sys.version_info[1]}"
OTHER_ABI = "cp311" if THIS_ABI != "cp311" else "cp313"


@pytest.fixture
def loader():
    return source_files.load("esr_native_loader_under_test", "addon/native_loader.py")


def _fake_build(folder, tag, content=b"not an ELF file" * 64):
    build = folder / tag
    build.mkdir(parents=True)
    suffix = f".cpython-{tag[2:]}-x86_64-linux-gnu.so"
    (build / f"esr_native{suffix}").write_bytes(content)
    return build


def test_abi_tags_name_the_python(loader):
    assert loader.abi_tag((3, 11, 2)) == "cp311" and loader.abi_tag((3, 13, 5)) == "cp313"
    assert loader.python_of("cp313") == "3.13" and loader.python_of("cp39") == "3.9"
    assert loader.abi_tag() == THIS_ABI


def test_no_build_for_this_python_names_it_and_the_builds_held(loader, tmp_path):
    _fake_build(tmp_path, OTHER_ABI)
    assert loader.builds(tmp_path) == [OTHER_ABI]
    assert loader.load(tmp_path, "esr_probe_pkg") is None
    assert loader.error == (
        f"no build for this Blender's Python {THIS_PYTHON} ({THIS_ABI}); the add-on holds "
        f"builds for: Python {loader.python_of(OTHER_ABI)} ({OTHER_ABI})")
    assert "esr_probe_pkg.esr_native" not in sys.modules


def test_an_empty_add_on_says_it_holds_no_build(loader, tmp_path):
    assert loader.load(tmp_path, "esr_probe_pkg") is None
    assert loader.error.endswith("the add-on holds builds for: none")


def test_the_matching_build_is_the_one_tried(loader, tmp_path):
    """Both folders hold a file; only this Python's is opened (and refused: it is no ELF)."""
    _fake_build(tmp_path, OTHER_ABI)
    _fake_build(tmp_path, THIS_ABI)
    assert loader.builds(tmp_path) == sorted([OTHER_ABI, THIS_ABI])
    assert loader.load(tmp_path, "esr_probe_pkg") is None
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    assert loader.error.startswith(f"{THIS_ABI}/esr_native{suffix}: ImportError: ")
    assert "ELF header" in loader.error
    assert "esr_probe_pkg.esr_native" not in sys.modules


def test_a_module_already_imported_under_the_name_is_used(loader, tmp_path, monkeypatch):
    stand_in = type(sys)("esr_probe_pkg.esr_native")
    monkeypatch.setitem(sys.modules, "esr_probe_pkg.esr_native", stand_in)
    assert loader.load(tmp_path, "esr_probe_pkg") is stand_in and loader.error is None
