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

from ..run.front import stationary_front
from ..solve.mesh import BandController
from ..solve.regrid import RegridPolicy

__all__ = [
    "Tracker",
    "ProgressTracker",
    "TqdmProgress",
    "CheckpointTracker",
    "ArrestTracker",
    "StopDistanceTracker",
    "RegridTracker",
    "BandTracker",
]


class Tracker:
    """Base class: every hook does nothing.

    Subclass it and override the hooks a new behaviour needs; pass instances as
    ``osmofilm.simulate(trackers=[...])`` (they run after the built-in ones).
    Every hook gets the :class:`~osmofilm.run.driver.Run`, whose ``t`` (units of
    T), ``steps``, ``centre`` and ``length`` (units of L) it may read.

    Examples
    --------
    A stop rule: end the run once the volume of film has grown by 1 % (the
    driver then records the state at that time and returns the result with the
    tracker's status):

    >>> import osmofilm
    >>> from osmofilm.run.trackers import Tracker
    >>> class GrowthStop(Tracker):
    ...     def start(self, run):
    ...         self.first = None
    ...     def output(self, run, t):
    ...         volume = run.history.scalars["volume"]
    ...         self.first = volume[0] if self.first is None else self.first
    ...         if volume[-1] > 1.01 * self.first:
    ...             return "grown", f"volume up 1 % at t = {t:.3g}"
    ...         return None
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, length=300, trackers=[GrowthStop()])
    >>> ds.attrs["status"]
    'completed'
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=1e-3),
    ...                        t_end=1e3, length=300, trackers=[GrowthStop()])
    >>> ds.attrs["status"], float(ds.time[-1]) < 1e3
    ('grown', True)
    """

    def start(self, run) -> None:
        """Called once, before the first step."""

    def check(self, run, front: float):
        """Called every ``check_every`` internal steps with the ``front`` position
        (units of L, NaN without a film); None to go on, or ``(status, message)``
        to end the run."""
        return None

    def output(self, run, t: float):
        """Called after the output at time ``t`` (units of T) was recorded; None to
        go on, or ``(status, message)`` to end the run."""
        return None

    def finish(self, run, status: str) -> None:
        """Called once, with the final status, after the result was assembled."""


class ProgressTracker(Tracker):
    """Calls ``callback(t, t_end, steps)`` after every output time.

    ``osmofilm.simulate(progress=callback)`` adds one.  When the run ends, the
    callback's ``close()`` is called if it has one.

    Parameters
    ----------
    callback : callable
        ``callback(t, t_end, steps)``: time reached and final time (units of T),
        internal steps taken so far.

    Examples
    --------
    >>> import osmofilm
    >>> from osmofilm.run.trackers import ProgressTracker
    >>> seen = []
    >>> tracker = ProgressTracker(lambda t, t_end, steps: seen.append((t, t_end)))
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, times=[10.0, 100.0, 1e3], length=300,
    ...                        trackers=[tracker])
    >>> seen
    [(10.0, 1000.0), (100.0, 1000.0), (1000.0, 1000.0)]
    """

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
    is a better proxy for the cost than log time).

    A progress callback (see :class:`ProgressTracker`), not a tracker: called as
    ``bar(t, t_end, steps)`` (times in units of T); the bar, on stderr, is
    created at the first call and ended by :meth:`close`.

    Attributes
    ----------
    bar : tqdm.tqdm or None
        The bar (None before the first call).

    Examples
    --------
    >>> from osmofilm.run.trackers import TqdmProgress
    >>> progress = TqdmProgress()
    >>> progress(250.0, 1000.0, 40)
    >>> progress(500.0, 1000.0, 75)
    >>> progress.bar.n, progress.bar.total
    (500.0, 1000.0)
    >>> progress.close()
    """

    def __init__(self):
        self.bar = None

    def __call__(self, t: float, t_end: float, steps: int) -> None:
        """Advance the bar to ``t`` of ``t_end`` and show ``steps``."""
        from tqdm.auto import tqdm

        if self.bar is None:
            self.bar = tqdm(
                total=t_end,
                unit="T",
                unit_scale=True,
                desc="osmofilm",
                mininterval=0.5,
                file=sys.stderr,
                bar_format="{l_bar}{bar}| t = {n:.3g}/{total:.3g} [{elapsed}<{remaining}]{postfix}",
            )
        self.bar.set_postfix_str(f"{steps} steps", refresh=False)
        self.bar.update(min(t, t_end) - self.bar.n)

    def close(self) -> None:
        """End the bar (if one was shown)."""
        if self.bar is not None:
            self.bar.close()


class CheckpointTracker(Tracker):
    """Writes the result so far (status 'running') to ``path`` at the first output
    time and then at most every ``every`` wall-clock seconds.

    ``osmofilm.simulate(checkpoint=path, checkpoint_every=every)`` adds one
    (and writes the final result to the same file when the run ends).

    Parameters
    ----------
    path : path
        netCDF file to write (replaced atomically at every write).
    every : float
        Least wall-clock time between writes (seconds).
    save : callable
        ``save(dataset, path)``, normally :func:`osmofilm.io.results.save`.

    Examples
    --------
    >>> import osmofilm
    >>> from osmofilm.run.trackers import CheckpointTracker
    >>> tracker = CheckpointTracker("snapshot.nc", every=0.0, save=osmofilm.save)
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, times=[500.0, 1e3], length=300,
    ...                        trackers=[tracker])
    >>> snapshot = osmofilm.load("snapshot.nc")  # written after the last output time
    >>> snapshot.attrs["status"], float(snapshot.attrs["checkpoint_time"])
    ('running', 1000.0)
    """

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
    (relative) over the last 2/3 of the elapsed time.

    Judged at output times by :func:`osmofilm.run.front.stationary_front` (never
    before t = 1e6 T); ``osmofilm.simulate(stop_when_arrested=True,
    arrest_tolerance=tolerance)`` adds one.

    Parameters
    ----------
    tolerance : float
        Largest deviation of the front position over [t/3, t], relative to its
        last value.

    Examples
    --------
    A passive drop on a nearly rigid substrate (s = 1) on a small grid settles
    to 1 % within a few 1e6 T:

    >>> import osmofilm
    >>> from osmofilm.run.trackers import ArrestTracker
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> ds = osmofilm.simulate(params, t_end=1e7, grid=grid, regrid=False,
    ...                        initial=osmofilm.parabolic_drop(grid, params, h0max=10.0),
    ...                        trackers=[ArrestTracker(0.01)])
    >>> ds.attrs["status"], 1e6 <= float(ds.time[-1]) < 1e7
    ('arrested', True)
    """

    def __init__(self, tolerance: float):
        self.tolerance = tolerance

    def output(self, run, t):
        if stationary_front(run.history.times, run.history.fronts, tolerance=self.tolerance):
            return "arrested", f"front stationary to {self.tolerance:g} over [t/3, t]"
        return None


class StopDistanceTracker(Tracker):
    """Ends the run ('front_reached_end') when the front comes within ``distance``
    of the far end of the domain.

    Judged every ``check_every`` internal steps; ``osmofilm.simulate(stop_distance=
    distance)`` adds one (default 50).

    Parameters
    ----------
    distance : float
        Distance from the domain end x = length (units of L).

    Examples
    --------
    The front of this drop starts near x = 49 on [0, 300], within 260 of the end:

    >>> import osmofilm
    >>> from osmofilm.run.trackers import StopDistanceTracker
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, length=300, stop_distance=None,
    ...                        trackers=[StopDistanceTracker(260.0)])
    >>> ds.attrs["status"], ds.attrs["status_message"]
    ('front_reached_end', 'front within 260.0 of the domain end')
    """

    def __init__(self, distance: float):
        self.distance = distance

    def check(self, run, front):
        if np.isfinite(front) and front >= run.length - self.distance:
            return "front_reached_end", f"front within {self.distance} of the domain end"
        return None


class RegridTracker(Tracker):
    """Builds a new grid centred on the front once it has left the band (mesh='regrid').

    ``osmofilm.simulate(regrid=policy)`` adds one; on a regrid the run moves
    its state onto ``policy.grid_for(length, front)`` and restarts IDA
    (:meth:`osmofilm.run.driver.Run.regrid`).

    Parameters
    ----------
    policy : osmofilm.solve.regrid.RegridPolicy
        Band layout and the trigger distance ``trigger * band`` (units of L).

    Examples
    --------
    The tracker asks the run to regrid once the front is more than
    ``trigger * band`` = 15 from the band centre; a stand-in run shows when:

    >>> from osmofilm.solve.regrid import RegridPolicy
    >>> from osmofilm.run.trackers import RegridTracker
    >>> class StandIn:
    ...     centre, fronts = 50.0, []
    ...     def regrid(self, front):
    ...         self.fronts.append(front)
    >>> run, tracker = StandIn(), RegridTracker(RegridPolicy())
    >>> tracker.check(run, 60.0), tracker.check(run, 66.0), run.fronts
    (None, None, [66.0])
    """

    def __init__(self, policy: RegridPolicy):
        self.policy = policy

    def check(self, run, front):
        if self.policy.needs_regrid(front, run.centre):
            run.regrid(front)
        return None


class BandTracker(Tracker):
    """Steers the band of the moving mesh after the front (mesh='moving').

    ``osmofilm.simulate(mesh='moving')`` adds one: at every check it hands the
    front position (units of L) to the controller, which replans the band
    velocity when the front drifts from the band centre.

    Parameters
    ----------
    controller : osmofilm.solve.mesh.BandController
        Plans the band motion (``run.mesh.motion``).

    Examples
    --------
    >>> import osmofilm
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, length=300, mesh="moving")
    >>> ds.attrs["run_mesh"], ds.attrs["run_band_replans"] > 0  # the band was steered
    ('moving', True)
    >>> "checkpoint_motion_speed" in ds.attrs  # the planned band motion, for resume
    True
    """

    def __init__(self, controller: BandController):
        self.controller = controller

    def check(self, run, front):
        self.controller.update(run.mesh.motion, run.t, front)
        return None
