"""Run-time hooks of the integration driver (in the spirit of py-pde's trackers).

A tracker sees the run between steps and at output times and may end it or act
on it; new run behaviour (a stop rule, a checkpoint policy, a progress display,
front following) is a new tracker, not an edit of the step loop.  The driver
calls, in the order the trackers were given:

- ``start(run)`` once, before the first step;
- ``check(run, front)`` every ``check_every`` internal steps with the front
  position on the current mesh (NaN without a film);
- ``output(run, t)`` after the output at time ``t`` was recorded;
- ``finish(run, status)`` once, with the final status.

``check`` and ``output`` return None to go on or ``(status, message)`` to end
the run with that status.  Trackers that modify the run (regrid, band motion)
use its public methods only.
"""

from __future__ import annotations

import math
import sys
import time as _time
from typing import Callable

import numpy as np

from .front import stationary_front
from .mesh import BandController
from .regrid import RegridPolicy

__all__ = ["Tracker", "ProgressTracker", "TqdmProgress", "CheckpointTracker", "ArrestTracker",
           "StopDistanceTracker", "RegridTracker", "BandTracker"]


class Tracker:
    """Base class: every hook does nothing."""

    def start(self, run) -> None:
        pass

    def check(self, run, front: float):
        return None

    def output(self, run, t: float):
        return None

    def finish(self, run, status: str) -> None:
        pass


class ProgressTracker(Tracker):
    """Calls ``callback(t, t_end, steps)`` after every output time."""

    def __init__(self, callback: Callable[[float, float, int], None]):
        self.callback = callback

    def output(self, run, t):
        self.callback(float(t), run.config.t_end, run.counts()[0])

    def finish(self, run, status):
        close = getattr(self.callback, "close", None)
        if close is not None:
            close()


class TqdmProgress:
    """``simulate(progress=True)``: a tqdm bar over simulated time with a wall-clock
    ETA (late times of these runs cost about the same per unit time, so linear time
    is a better proxy for the cost than log time)."""

    def __init__(self):
        self.bar = None

    def __call__(self, t: float, t_end: float, steps: int) -> None:
        from tqdm.auto import tqdm

        if self.bar is None:
            self.bar = tqdm(total=t_end, unit="T", unit_scale=True, desc="osmofilm",
                            mininterval=0.5, file=sys.stderr,
                            bar_format="{l_bar}{bar}| t = {n:.3g}/{total:.3g} "
                                       "[{elapsed}<{remaining}]{postfix}")
        self.bar.set_postfix_str(f"{steps} steps", refresh=False)
        self.bar.update(min(t, t_end) - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class CheckpointTracker(Tracker):
    """Writes the result so far (status 'running') to ``path`` at the first output
    time and then at most every ``every`` wall-clock seconds."""

    def __init__(self, path, every: float, save: Callable):
        self.path, self.every, self.save = path, every, save
        self.last = -math.inf

    def output(self, run, t):
        now = _time.perf_counter()
        if now - self.last >= self.every:
            self.save(run.dataset("running", f"checkpoint at t = {float(t):.6g}"), self.path)
            self.last = _time.perf_counter()


class ArrestTracker(Tracker):
    """Ends the run ('arrested') once the front has been stationary to ``tolerance``
    (relative) over the last 2/3 of the elapsed time."""

    def __init__(self, tolerance: float):
        self.tolerance = tolerance

    def output(self, run, t):
        if stationary_front(run.history.times, run.history.fronts, tolerance=self.tolerance):
            return "arrested", f"front stationary to {self.tolerance:g} over [t/3, t]"
        return None


class StopDistanceTracker(Tracker):
    """Ends the run ('front_reached_end') when the front comes within ``distance``
    of the far end of the domain."""

    def __init__(self, distance: float):
        self.distance = distance

    def check(self, run, front):
        if np.isfinite(front) and front >= run.length - self.distance:
            return "front_reached_end", f"front within {self.distance} of the domain end"
        return None


class RegridTracker(Tracker):
    """Builds a new grid centred on the front once it has left the band (mesh='regrid')."""

    def __init__(self, policy: RegridPolicy):
        self.policy = policy

    def check(self, run, front):
        if self.policy.needs_regrid(front, run.centre):
            run.regrid(front)
        return None


class BandTracker(Tracker):
    """Steers the band of the moving mesh after the front (mesh='moving')."""

    def __init__(self, controller: BandController):
        self.controller = controller

    def check(self, run, front):
        self.controller.update(run.mesh.motion, run.t, front)
        return None
