"""Runs pytest inside Blender and exits with pytest's code (Blender itself would exit 0).

    blender -b --factory-startup -P tests/blender/run.py -- tests/blender [pytest args]

Exit code 5 ("no tests collected") is turned into 1 so an empty run cannot pass.
"""
import sys

import pytest

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else ["tests/blender"]
code = int(pytest.main(["-p", "no:cacheprovider", *args]))
if code == pytest.ExitCode.NO_TESTS_COLLECTED:
    print("run.py: no Blender tests were collected", file=sys.stderr)
    code = 1
sys.exit(code)
