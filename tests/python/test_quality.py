"""The quality presets (native/esr/core/quality.h) through the CLI (--quality NAME) and the
module (esr_native.remesh(quality=...), RemeshOptions.with_quality): Balanced is the defaults
byte for byte, Draft is its values, explicit options override a preset, bad names are refused."""
import subprocess

import numpy as np
import pytest

from test_native_module import grid, read_off

TARGET = 800  # the helmet, small enough for a few runs


def run(cli, *args):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=300)


def preset(native, name):
    return next(p for p in native.quality_presets() if p["name"] == name)


def sets(values):
    return [a for field, value in values.items() for a in ("--set", f"{field}={value}")]


@pytest.fixture
def helmet_default(cli, models, tmp_path):
    out = tmp_path / "default.off"
    r = run(cli, models / "helmet.off", out, "--target-vertices", TARGET)
    assert r.returncode == 0, r.stderr
    return out.read_bytes()


def remeshed(cli, models, tmp_path, name, *args):
    out = tmp_path / name
    r = run(cli, models / "helmet.off", out, "--target-vertices", TARGET, *args)
    assert r.returncode == 0, r.stderr
    return out.read_bytes()


def test_the_presets_are_listed_with_balanced_the_default(native, cli):
    presets = native.quality_presets()
    assert [p["name"] for p in presets] == ["draft", "balanced", "best"]
    assert [p["name"] for p in presets if p["default"]] == ["balanced"]
    defaults = native.RemeshOptions()
    assert preset(native, "balanced")["options"] == {f: getattr(defaults, f) for f in presets[0]["options"]}
    usage = run(cli, "--help").stdout
    assert "--quality NAME" in usage
    for p in presets:
        assert p["name"] in usage and p["description"].split()[0] in usage


def test_balanced_is_byte_identical_to_no_preset(cli, models, tmp_path, helmet_default):
    assert remeshed(cli, models, tmp_path, "balanced.off", "--quality", "balanced") == helmet_default


def test_draft_is_its_values_and_explicit_options_override_it(native, cli, models, tmp_path, helmet_default):
    draft = preset(native, "draft")["options"]
    by_name = remeshed(cli, models, tmp_path, "draft.off", "--quality", "draft")
    assert by_name != helmet_default
    assert remeshed(cli, models, tmp_path, "draft_set.off", *sets(draft)) == by_name
    # every preset value set back to the default, before the flag and after it
    defaults = preset(native, "balanced")["options"]
    assert remeshed(cli, models, tmp_path, "before.off", *sets(defaults), "--quality", "draft") == helmet_default
    assert remeshed(cli, models, tmp_path, "after.off", "--quality", "draft", *sets(defaults)) == helmet_default


@pytest.mark.parametrize("args, expected", [
    (("--quality", "fast"), "--quality must be one of draft, balanced, best, got 'fast'"),
    (("--quality", "Draft"), "got 'Draft'"),
    (("--quality",), "--quality needs a value"),
])
def test_a_bad_quality_exits_2_naming_it(cli, tmp_path, args, expected):
    r = run(cli, "--check", "--target-vertices", 100, *args)
    assert r.returncode == 2 and expected in r.stderr, r.stderr
    r = run(cli, tmp_path / "in.off", tmp_path / "out.off", "--target-vertices", 100, *args)
    assert r.returncode == 2 and expected in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == []


def test_with_quality_keeps_what_differs_from_the_defaults(native):
    draft = preset(native, "draft")["options"]
    given = native.RemeshOptions()
    given.angle_iterations = 9
    given.random_seed = 5
    out = given.with_quality("draft")
    assert out.angle_iterations == 9 and out.random_seed == 5
    for field in ("area_steps", "area_iterations_per_step", "regularization_rounds"):
        assert getattr(out, field) == draft[field]
    assert given.area_steps == native.RemeshOptions().area_steps  # a copy: `given` unchanged
    with pytest.raises(ValueError, match="quality must be one of draft, balanced, best, got 'x'"):
        given.with_quality("x")


def test_the_module_keyword_reaches_the_core(native, models):
    v, f = read_off(models / "helmet.off")
    options = native.RemeshOptions()
    options.target_vertex_count = TARGET
    default = native.remesh(v, f, options=options)
    balanced = native.remesh(v, f, options=options, quality="balanced")
    assert np.array_equal(balanced["vertices"], default["vertices"])
    draft = native.remesh(v, f, options=options, quality="draft")
    explicit = native.remesh(v, f, options=options.with_quality("draft"))
    assert np.array_equal(draft["vertices"], explicit["vertices"])
    assert not (draft["vertices"].shape == default["vertices"].shape
                and np.array_equal(draft["vertices"], default["vertices"]))
    with pytest.raises(ValueError, match="quality must be one of .* got 'fastest'"):
        native.remesh(*grid(3), options=options, quality="fastest")
