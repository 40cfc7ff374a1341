#!/usr/bin/env python3
"""Writes the README's table of settings from the settings' own definitions.

    python3 scripts/settings_table.py            # prints the tables
    python3 scripts/settings_table.py --write    # puts them into README.md

The core's options and quality presets come from esr_native.RemeshOptions.field_info() and
esr_native.quality_presets() (the module in
build/python, or in $ESR_BUILD_DIR/python), the add-on's own settings from addon/settings.py.
Run it with the Python the module was built for (scripts/blender_python.sh names it).
tests/python/test_settings.py fails when README.md holds other tables than these.
"""
import importlib.util
import math
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
BEGIN = "<!-- settings table: made by scripts/settings_table.py from the definitions -->"
END = "<!-- end of the settings table -->"
LEVELS = (("basic", "In the panel"), ("advanced", "Advanced (a sub-panel, closed at first)"))


def load_settings_module():
    """addon/settings.py, which needs neither bpy nor the native module."""
    spec = importlib.util.spec_from_file_location("esr_addon_settings",
                                                  ROOT / "addon" / "settings.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _number(setting, value):
    if setting["unit"] == "angle":
        return f"{math.degrees(value):.4g}°"
    if setting["type"] == "float":
        return f"{value:g}"
    return f"{value:,}".replace(",", " ") if abs(value) >= 10_000 else str(value)


def default_text(setting):
    value = setting["default"]
    if setting["type"] == "bool":
        return "on" if value else "off"
    if setting["type"] == "enum":
        return next(label for key, label, _ in setting["items"] if key == value)
    if setting["type"] == "string":
        return "(none)" if value == "" else value
    text = _number(setting, value)
    return f"{text} scene units" if setting["unit"] == "length" else text


def range_text(setting):
    kind = setting["type"]
    if kind == "bool":
        return "on, off"
    if kind == "enum":
        return ", ".join(label for _, label, _ in setting["items"])
    if kind == "string":
        return "a vertex group"
    low, high = setting["min"], setting["max"]
    if kind == "int" and high >= 2**31 - 1:
        return f"≥ {_number(setting, low)}"
    return f"{_number(setting, low)} to {_number(setting, high)}"


def _cell(text):
    return str(text).replace("|", "\\|")


def tables(field_info, presets, settings_module):
    """The Markdown tables, one per level, in the panels' order of definition (`presets`:
    esr_native.quality_presets())."""
    lines = []
    for level, title in LEVELS:
        lines += [f"**{title}**", "",
                  "| Setting | Keyword | Default | Range | What it does |",
                  "|---|---|---|---|---|"]
        for s in settings_module.all_settings(field_info, presets):
            if s["level"] != level:
                continue
            keyword = f"`{s['keyword']}`"
            if "name" in s and s["name"] != s["keyword"]:
                keyword += f" (field `{s['name']}`)"
            lines.append("| " + " | ".join(_cell(c) for c in (
                s["label"], keyword, default_text(s), range_text(s), s["description"])) + " |")
        lines.append("")
    return "\n".join(lines).rstrip("\n") + "\n"


def native_module():
    build = pathlib.Path(os.environ.get("ESR_BUILD_DIR", ROOT / "build"))
    sys.path.insert(0, str(build / "python"))
    import esr_native
    return esr_native


def replaced(readme_text, table_text):
    """`readme_text` with the text between BEGIN and END replaced by `table_text`."""
    start, end = readme_text.find(BEGIN), readme_text.find(END)
    if start < 0 or end < start:
        raise SystemExit(f"{README}: no '{BEGIN}' ... '{END}' block")
    return readme_text[:start + len(BEGIN)] + "\n" + table_text + readme_text[end:]


def main(argv):
    native = native_module()
    text = tables(native.RemeshOptions.field_info(), native.quality_presets(), load_settings_module())
    if argv == ["--write"]:
        README.write_text(replaced(README.read_text(encoding="utf-8"), text), encoding="utf-8")
        print(f"settings_table: wrote the tables into {README}")
    elif not argv:
        sys.stdout.write(text)
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
