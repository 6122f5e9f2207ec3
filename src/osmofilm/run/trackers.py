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
the run with that status.  How the mesh follows the front is not a tracker but
the run's mesh strategy (:mod:`osmofilm.run.meshes`), which acts before the
trackers' ``check`` (except those with ``acts_before_mesh = True``, the stop
rules that end a run on the mesh it has).
"""

from __future__ import annotations

import math
import os
import sys
import time as _time
import warnings
from pathlib import Path
from typing import Callable

import numpy as np

from ..io.checkpoint import CheckpointLock
from ..io.results import WriteError, WriteWarning, save, save_or_rescue
from ..run.front import stationary_front

__all__ = [
    "Tracker",
    "ProgressTracker",
    "TqdmProgress",
    "ProgressBar",
    "Checkpoint",
    "ArrestTracker",
    "StopDistanceTracker",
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
    ...                        t_end=1e3, domain=osmofilm.Domain(300), trackers=[GrowthStop()])
    >>> ds.attrs["status"]
    'completed'
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=1e-3), t_end=1e3,
    ...                        domain=osmofilm.Domain(300), trackers=[GrowthStop()])
    >>> ds.attrs["status"], float(ds.time[-1]) < 1e3
    ('grown', True)
    """

    #: Judge between steps before the mesh strategy acts (stop rules that end the run
    #: on the mesh it has); others see the mesh after it has followed the front.
    acts_before_mesh = False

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

    Pass one in ``osmofilm.simulate(trackers=[...])``.  When the run ends, the
    callback's ``close()`` is called if it has one.

    Parameters
    ----------
    callback : callable
        ``callback(t, t_end, steps)``: time reached and final time (units of T),
        internal steps taken so far.

    Examples
    --------
    >>> from osmofilm.run.trackers import ProgressTracker
    >>> seen = []
    >>> tracker = ProgressTracker(lambda t, t_end, steps: seen.append((t, t_end)))
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, times=[10.0, 100.0, 1e3],
    ...                        domain=osmofilm.Domain(300), trackers=[tracker])
    >>> seen
    [(10.0, 1000.0), (100.0, 1000.0), (1000.0, 1000.0)]
    """

    def __init__(self, callback: Callable[[float, float, int], None]):
        if not callable(callback):
            raise ValueError(f"the progress callback must be callable, got {callback!r}")
        self.callback = callback

    def output(self, run, t):
        self.callback(float(t), run.config.t_end, run.counts()[0])

    def finish(self, run, status):
        close = getattr(self.callback, "close", None)
        if close is not None:
            close()


class TqdmProgress:
    """The progress callback of :class:`ProgressBar`: a tqdm bar over simulated time
    with a wall-clock ETA (late times of these runs cost about the same per unit time,
    so linear time is a better proxy for the cost than log time).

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


class ProgressBar(Tracker):
    """A tqdm bar over simulated time with a wall-clock ETA, on stderr.

    ``ProgressTracker(TqdmProgress())``: late times of these runs cost about the
    same per unit time, so linear time is a better proxy for the cost than log
    time.

    Examples
    --------
    >>> from osmofilm.run.trackers import ProgressBar
    >>> ds = osmofilm.simulate(osmofilm.Parameters(), t_end=10.0, domain=osmofilm.Domain(300),
    ...                        trackers=[ProgressBar()])
    >>> ds.attrs["status"]
    'completed'
    """

    def __init__(self):
        self.progress = ProgressTracker(TqdmProgress())

    def output(self, run, t):
        self.progress.output(run, t)

    def finish(self, run, status):
        self.progress.finish(run, status)


class Checkpoint(Tracker):
    """Writes the result so far (status 'running') to ``path`` at the first output
    time and then at most every ``every`` wall-clock seconds, and the final (or
    failed, or interrupted) result when the run ends.

    Writes are atomic (:func:`osmofilm.io.results.save`); continue a run from
    the file with :func:`osmofilm.resume <osmofilm.run.driver.resume>`.  The file is
    locked while the run goes on (:class:`~osmofilm.io.checkpoint.CheckpointLock`): a
    second run checkpointing into it, or resuming it, fails at its start.

    A write that fails (a full disk, whatever the netCDF library reports it as)
    never ends the run: the file keeps the last checkpoint written, a
    :class:`~osmofilm.io.results.WriteWarning` says so once, and the next checkpoint
    is tried as usual.  If the final write fails, the final result goes to a rescue
    copy (:func:`~osmofilm.io.results.save_or_rescue`: ``osmofilm-rescued-<name>`` in
    the working or the temporary folder); ``written`` and ``failure`` say where it went
    and why.

    Parameters
    ----------
    path : path
        netCDF file to write (replaced atomically at every write).
    every : float
        Least wall-clock time between writes (seconds), >= 0.

    Attributes
    ----------
    written : pathlib.Path or None
        Where the final result was written (``path``, or the rescue copy; None
        before the end or when nothing could be written).
    failure : str or None
        Why the last write to ``path`` failed (None when it succeeded).

    Raises
    ------
    ValueError
        ``path`` is not a path, or ``every`` is negative or not finite; at the run's
        start, ``path`` is in use by another run.

    Examples
    --------
    >>> from osmofilm.run.trackers import Checkpoint
    >>> ck = Checkpoint("run.nc", every=0.0)
    >>> ds = osmofilm.simulate(osmofilm.Parameters(), t_end=1e3, domain=osmofilm.Domain(300),
    ...                        trackers=[ck])
    >>> back = osmofilm.load("run.nc")
    >>> back.attrs["status"], float(back.time[-1]), ck.written.name, ck.failure
    ('completed', 1000.0, 'run.nc', None)
    """

    def __init__(self, path, every: float = 60.0):
        if not isinstance(path, (str, os.PathLike)):
            raise ValueError(f"checkpoint path must be a path, got {path!r}")
        if not (
            isinstance(every, (int, float))
            and not isinstance(every, bool)
            and math.isfinite(every)
            and every >= 0
        ):
            raise ValueError(f"checkpoint every must be >= 0 seconds, got {every!r}")
        self.path, self.every = path, float(every)
        self.last = -math.inf
        self.written: Path | None = None
        self.failure: str | None = None
        self._lock = CheckpointLock(path)
        self._good = None  # time of the last checkpoint written in this run

    def start(self, run):
        self._lock.acquire()

    def output(self, run, t):
        now = _time.perf_counter()
        if now - self.last >= self.every:
            try:
                save(run.dataset("running", f"checkpoint at t = {float(t):.6g}"), self.path)
            except WriteError as exc:
                if self.failure is None:
                    kept = (
                        f"it keeps the checkpoint at t = {self._good:.6g}"
                        if self._good is not None
                        else "no checkpoint of this run is in it yet"
                    )
                    warnings.warn(
                        f"checkpoint not written ({exc}); the run goes on and tries again "
                        f"at the next checkpoint, {kept}",
                        WriteWarning,
                        stacklevel=2,
                    )
                self.failure = str(exc)
            else:
                self.failure, self._good = None, float(t)
            self.last = _time.perf_counter()

    def finish(self, run, status):
        try:
            try:
                path, why = save_or_rescue(run.result, self.path)
            except WriteError as exc:
                self.written, self.failure = None, str(exc)
                warnings.warn(
                    f"the final checkpoint could not be written anywhere ({exc}); the result "
                    "is only in memory",
                    WriteWarning,
                    stacklevel=2,
                )
                return
            self.written, self.failure = path, why
            if why is not None:
                warnings.warn(
                    f"could not write the checkpoint {self.path} ({why}); the final state "
                    f"is in {path.resolve()} (continue with osmofilm.resume on it)",
                    WriteWarning,
                    stacklevel=2,
                )
        finally:
            self._lock.release()


class ArrestTracker(Tracker):
    """Ends the run ('arrested') once the front has been stationary to ``tolerance``
    (relative) over the last 2/3 of the elapsed time.

    Judged at output times by :func:`osmofilm.run.front.stationary_front` (never
    before t = 1e6 T); a run adds one for
    ``StopRules(when_arrested=True, arrest_tolerance=tolerance)``.

    Parameters
    ----------
    tolerance : float
        Largest deviation of the front position over [t/3, t], relative to its
        last value.

    Examples
    --------
    A passive drop on a nearly rigid substrate (s = 1) on a small grid settles
    to 1 % within a few 1e6 T:

    >>> from osmofilm.run.trackers import ArrestTracker
    >>> params = osmofilm.Parameters(softness=1.0, growth_rate=0.0)
    >>> grid = osmofilm.refined_grid(100.0, centres=[25.0], band=10.0, fine_spacing=0.5,
    ...                              max_spacing=2.0)
    >>> ds = osmofilm.simulate(params, t_end=1e7,
    ...                        initial=osmofilm.parabolic_drop(grid, params, h0max=10.0),
    ...                        mesh="fixed", trackers=[ArrestTracker(0.01)])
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

    Judged every ``check_every`` internal steps; a run adds one for
    ``StopRules(front_distance=distance)`` (default 50).

    Parameters
    ----------
    distance : float
        Distance from the domain end x = length (units of L).

    Examples
    --------
    The front of this drop starts near x = 49 on [0, 300], within 260 of the end:

    >>> from osmofilm.run.trackers import StopDistanceTracker
    >>> ds = osmofilm.simulate(osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
    ...                        t_end=1e3, domain=osmofilm.Domain(300),
    ...                        stop=osmofilm.StopRules(front_distance=None),
    ...                        trackers=[StopDistanceTracker(260.0)])
    >>> ds.attrs["status"], ds.attrs["status_message"]
    ('front_reached_end', 'front within 260.0 of the domain end')
    """

    acts_before_mesh = True

    def __init__(self, distance: float):
        self.distance = distance

    def check(self, run, front):
        if np.isfinite(front) and front >= run.length - self.distance:
            return "front_reached_end", f"front within {self.distance} of the domain end"
        return None
