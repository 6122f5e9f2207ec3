"""The gallery scripts in examples/ run, in their quick mode, as a user would run them.

Each script runs in its own interpreter (``sys.executable``) with
``OSMOFILM_EXAMPLES_QUICK=1`` (short runs) and the headless matplotlib backend,
in a temporary working directory, so that a script that wrote into its working
directory would not touch the repository.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(EXAMPLES.glob("plot_*.py"))


def test_the_gallery_has_examples():
    assert SCRIPTS, f"no plot_*.py scripts in {EXAMPLES}"
    assert (EXAMPLES / "GALLERY_HEADER.rst").is_file()


@pytest.mark.parametrize("script", SCRIPTS, ids=[p.stem for p in SCRIPTS])
def test_example_runs(script, tmp_path):
    pytest.importorskip("matplotlib")
    env = dict(os.environ, OSMOFILM_EXAMPLES_QUICK="1", MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, str(script)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, (
        f"{script.name} exited with code {proc.returncode}\n"
        f"--- stdout (tail) ---\n{proc.stdout[-3000:]}\n"
        f"--- stderr ---\n{proc.stderr[-6000:]}"
    )
    assert not list(tmp_path.iterdir()), f"{script.name} wrote into its working directory"
