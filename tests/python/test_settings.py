"""The settings' definitions outside Blender: addon/settings.py over the module's field_info(),
the targets they resolve, the range checks, and the README's table made from them."""
import importlib.util
import math

import pytest

from conftest import ROOT


def _load(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def settings():
    return _load("esr_addon_settings_under_test", ROOT / "addon" / "settings.py")


@pytest.fixture(scope="module")
def table_script():
    return _load("esr_settings_table_under_test", ROOT / "scripts" / "settings_table.py")


def _by_keyword(settings, native):
    return {s["keyword"]: s for s in settings.all_settings(native.RemeshOptions.field_info(), native.quality_presets())}


def test_every_setting_has_one_keyword_and_the_same_fields(settings, native):
    info = native.RemeshOptions.field_info()
    every = settings.all_settings(info, native.quality_presets())
    keywords = [s["keyword"] for s in every]
    assert len(keywords) == len(set(keywords)) == len(info) + len(settings.ADDON_SETTINGS) + 1  # + quality
    required = {"keyword", "label", "description", "type", "unit", "level", "default"}
    for s in every:
        assert required <= set(s), s["keyword"]
        assert s["level"] in ("basic", "advanced"), s["keyword"]
        if s["type"] in ("int", "float"):
            assert s["min"] <= s["soft_min"] < s["soft_max"] <= s["max"], s["keyword"]
            assert s["min"] <= s["default"] <= s["max"], s["keyword"]
        if s["type"] == "enum":
            assert s["default"] in [key for key, _, _ in s["items"]]
    modes = [key for key, _, _ in _by_keyword(settings, native)["target_mode"]["items"]]
    assert modes == list(settings.TARGET_VALUE)
    assert set(settings.TARGET_VALUE.values()) <= set(keywords)


def test_targets_by_ratio_count_and_edge_length(settings, native):
    base = {s["keyword"]: s["default"] for s in
            settings.all_settings(native.RemeshOptions.field_info(), native.quality_presets())}
    ratio = dict(base, target_mode='RATIO', target_ratio=0.5)
    assert settings.target_vertex_count(ratio, 10_000, 0.0) == 5000
    assert settings.target_vertex_count(ratio, 8, 0.0) == settings.DEFAULT_MIN_VERTICES
    assert settings.target_vertex_count(dict(ratio, min_vertices=0), 1, 0.0) == 1
    count = dict(base, target_mode='COUNT', target_vertices=1234)
    assert settings.target_vertex_count(count, 8, 0.0) == 1234
    # the unit sphere's area 4 pi at edge 0.1: 2 A / (sqrt 3 L^2) = 1451 vertices
    edge = dict(base, target_mode='EDGE_LENGTH', target_edge_length=0.1)
    assert settings.target_vertex_count(edge, 8, 4 * math.pi) == \
        round(2 * 4 * math.pi / (math.sqrt(3) * 0.01)) == 1451
    with pytest.raises(ValueError, match="target_mode must be one of RATIO, COUNT, EDGE_LENGTH"):
        settings.target_vertex_count(dict(base, target_mode='VOXELS'), 8, 1.0)


def test_a_target_value_given_alone_chooses_its_mode(settings):
    assert settings.target_mode_of({"target_vertices", "feature_angle"}) == 'COUNT'
    assert settings.target_mode_of({"target_edge_length"}) == 'EDGE_LENGTH'
    assert settings.target_mode_of({"feature_angle"}) is None
    assert settings.target_mode_of({"target_ratio", "target_vertices"}, 'COUNT') == 'COUNT'
    with pytest.raises(ValueError, match="target_ratio, target_vertices each give the target"):
        settings.target_mode_of({"target_ratio", "target_vertices"})


def test_checked_value_names_the_keyword_and_says_degrees(settings, native):
    by_keyword = _by_keyword(settings, native)
    angle = by_keyword["feature_angle"]
    assert settings.checked_value(angle, 1.0) == 1.0
    with pytest.raises(ValueError) as refused:
        settings.checked_value(angle, 60.0)
    assert str(refused.value) == ("feature_angle must be in [1°, 180°], got 3437.75° (60 radians:"
                                  " angles are given in radians, e.g. math.radians(60))")
    # one float32 step beyond a bound is the bound: Blender stores pi as 3.1415927410125732
    assert settings.checked_value(angle, 3.1415927410125732) == angle["max"]
    with pytest.raises(ValueError, match=r"^area_steps must be in \[1, 1000\], got 0$"):
        settings.checked_value(by_keyword["area_steps"], 0)
    assert settings.checked_value(by_keyword["density_group"], "anything") == "anything"


def test_readme_settings_table_is_the_one_the_definitions_make(table_script, settings, native):
    made = table_script.tables(native.RemeshOptions.field_info(), native.quality_presets(), settings)
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert table_script.replaced(readme, made) == readme, \
        "README.md's settings table is out of date: run scripts/settings_table.py --write"
    for s in settings.all_settings(native.RemeshOptions.field_info(), native.quality_presets()):
        assert f"`{s['keyword']}`" in made and s["description"] in made.replace("\\|", "|")
