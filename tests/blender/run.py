"""Runs pytest inside Blender and exits with pytest's code (Blender itself would exit 0).

    blender -b --factory-startup -P tests/blender/run.py -- tests/blender [pytest args]
    VENV/bin/python tests/blender/run.py -- tests/blender [pytest args]     # PyPI's bpy

Exit code 5 ("no tests collected") is turned into 1 so an empty run cannot pass. The last line
names the Blender that ran the tests and their counts; with ESR_MATRIX_SUMMARY set, that line
is also appended to the file it names (scripts/test.sh prints them all at the end).
"""
import os
import pathlib
import sys

import bpy  # noqa: F401  (the module build: Blender starts here, before pytest imports)
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import blender_process  # noqa: E402

OUTCOMES = ("passed", "failed", "error", "skipped")


class Counts:
    """Keeps the outcome counts of the session for the summary line."""

    def __init__(self):
        self.counts = {}

    def pytest_terminal_summary(self, terminalreporter):
        for outcome in OUTCOMES:
            self.counts[outcome] = len(terminalreporter.stats.get(outcome, []))


args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else ["tests/blender"]
print(f"run.py: tests in {blender_process.describe()}", flush=True)
counts = Counts()
code = int(pytest.main(["-p", "no:cacheprovider", *args], plugins=[counts]))
if code == pytest.ExitCode.NO_TESTS_COLLECTED:
    print("run.py: no Blender tests were collected", file=sys.stderr)
    code = 1
line = (f"{blender_process.describe()}: "
        + ", ".join(f"{counts.counts.get(o, 0)} {o}" for o in OUTCOMES) + f" (exit {code})")
print(f"run.py: {line}", flush=True)
if os.environ.get("ESR_MATRIX_SUMMARY"):
    with open(os.environ["ESR_MATRIX_SUMMARY"], "a", encoding="utf-8") as summary:
        summary.write(line + "\n")
sys.exit(code)
