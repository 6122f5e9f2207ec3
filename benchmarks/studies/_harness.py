"""What the studies share: the ``--quick`` flag, the headline/arrest timing loop, the code
of an earlier commit (``git archive``) and the stamp of a result.

Not a study: imported by the studies (``sys.path`` holds a script's own folder).
"""

from __future__ import annotations

import contextlib
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

#: The repository (the folder holding ``src/`` and ``benchmarks/``).
ROOT = Path(__file__).resolve().parents[2]


def quick_flag() -> bool:
    """Whether ``--quick`` is on the command line; it is removed from ``sys.argv``, so that
    the positional arguments keep their places.  A quick run takes seconds to a minute:
    short runs, few points, nothing written over the committed results."""
    if "--quick" in sys.argv:
        sys.argv.remove("--quick")
        return True
    return False


def taken_at() -> str:
    """The UTC time, as the results are labelled."""
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


def commit() -> str:
    """The short hash of the checked-out commit ('' outside a git checkout)."""
    return subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()


@contextlib.contextmanager
def source_of(rev: str):
    """The ``src/`` tree of commit ``rev`` (``git archive``) in a temporary folder; yields
    the path to put first on ``sys.path`` of a fresh process."""
    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(
            ["git", "-C", str(ROOT), "archive", rev, "src"], check=True, capture_output=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        yield str(Path(tmp) / "src")


def headline_and_arrest(quick: bool = False):
    """The two runs the step-count studies time, at s = 1e4: (g, t_end, times of the fronts
    to print): the headline run (g = 5.3e-6, 0 -> 4e7) and the arrest run (g = 1.3e-6,
    0 -> 1e9); both to 1e5 when quick."""
    if quick:
        return [(5.3e-6, 1e5, [1e5]), (1.3e-6, 1e5, [1e5])]
    return [(5.3e-6, 4e7, [1e7, 2e7, 4e7]), (1.3e-6, 1e9, [1e9])]


def timed_runs(quick: bool = False, digits: int = 4, **simulate_kwargs):
    """The headline and arrest runs, one after the other (``osmofilm.simulate`` with
    ``simulate_kwargs``); yields (g, dataset, wall seconds, the fronts at the times of
    :func:`headline_and_arrest` as ``'a / b / c'``)."""
    import osmofilm

    for g, t_end, marks in headline_and_arrest(quick):
        start = time.perf_counter()
        ds = osmofilm.simulate(
            osmofilm.Parameters(softness=1e4, growth_rate=g), t_end, **simulate_kwargs
        )
        wall = time.perf_counter() - start
        front = osmofilm.observables(ds).front_position
        times = front[front.dims[0]].values
        fronts = " / ".join(f"{np.interp(T, times, front.values):.{digits}f}" for T in marks)
        yield g, ds, wall, fronts
