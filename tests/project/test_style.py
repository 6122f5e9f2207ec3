"""Style: ruff's linter and formatter (configured in pyproject.toml) pass on the project."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PATHS = ["src", "tests", "benchmarks", "examples", "docs/conf.py"]


def _ruff() -> list[str]:
    if importlib.util.find_spec("ruff") is None:  # a missing linter fails, it does not skip
        pytest.fail("ruff is not installed: pip install '.[test]'")
    return [sys.executable, "-m", "ruff"]


@pytest.mark.parametrize("command", [["check"], ["format", "--check"]], ids=["lint", "format"])
def test_ruff_passes(command):
    out = subprocess.run([*_ruff(), *command, *PATHS], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-1000:]
