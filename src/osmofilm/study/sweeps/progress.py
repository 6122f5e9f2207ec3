"""Progress of a sweep: points done / running / failed and a wall-clock ETA."""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

from tqdm import tqdm

__all__ = ["Progress"]


def _duration(seconds: float) -> str:
    return tqdm.format_interval(seconds) if math.isfinite(seconds) else "?"


@dataclass
class Progress:
    """Points done / running / failed and a wall-clock ETA, on a terminal or in a log.

    The ETA comes from the mean wall time of the points finished in this session:
    the pending points' share plus what the running ones still need (the mean
    less their elapsed time), spread over the workers.  On a terminal the line is
    a tqdm bar; in a log it is one line per change.

    Parameters
    ----------
    total : int
        Points of the sweep (finished in earlier sessions included).
    workers : int
        Points that run at once.
    stream : file
        Where to write (default ``sys.stderr``).
    enabled : bool
        False: show nothing.
    durations : list of float
        Wall times (s) of the points finished in this session.

    Examples
    --------
    >>> import io
    >>> from osmofilm.study.sweeps.progress import Progress
    >>> log = io.StringIO()
    >>> bar = Progress(total=6, workers=2, stream=log)
    >>> bar.finished(10.0)
    >>> bar.finished(20.0)
    >>> bar.eta(pending=3, running_elapsed=[5.0])  # (3 * 15 s + 10 s) over 2 workers
    27.5
    >>> bar.show(2, 1, 1, pending=3, running_elapsed=[5.0])
    >>> log.getvalue()
    'sweep: 2/6 done, 1 running, 1 failed, ETA 00:27\\n'
    """

    total: int
    workers: int = 1
    stream: object = field(default_factory=lambda: sys.stderr)
    enabled: bool = True
    durations: list = field(default_factory=list)

    def __post_init__(self) -> None:
        self._bar = None
        self._last = None
        self.interactive = bool(getattr(self.stream, "isatty", lambda: False)())

    def finished(self, seconds: float) -> None:
        """Record the wall time (s) of a point that finished in this session."""
        if math.isfinite(seconds) and seconds >= 0:
            self.durations.append(float(seconds))

    def eta(self, pending: int, running_elapsed) -> float:
        """Wall seconds left: ``pending`` points to start, and the running ones
        after ``running_elapsed`` seconds each; NaN before a point has finished."""
        if not self.durations:
            return float("nan")
        mean = sum(self.durations) / len(self.durations)
        left = pending * mean + sum(max(mean - e, 0.0) for e in running_elapsed)
        return left / max(self.workers, 1)

    def text(self, done: int, running: int, failed: int, eta: float) -> str:
        """The line shown: counts and the ETA (h:mm:ss as tqdm writes it, '?' unknown)."""
        return f"{done}/{self.total} done, {running} running, {failed} failed, ETA {_duration(eta)}"

    def show(
        self, done: int, running: int, failed: int, pending: int = 0, running_elapsed=()
    ) -> None:
        """Show the counts (a log gets a line only when they change)."""
        if not self.enabled:
            return
        eta = 0.0 if done >= self.total else self.eta(pending, list(running_elapsed))
        if self.interactive:
            if self._bar is None:
                self._bar = tqdm(
                    total=self.total,
                    initial=done,
                    file=self.stream,
                    desc="sweep",
                    dynamic_ncols=True,
                    leave=True,
                    bar_format="{desc} {bar} {postfix}",
                )
            self._bar.n = done
            self._bar.set_postfix_str(self.text(done, running, failed, eta), refresh=True)
            if done >= self.total:
                self.close()
            return
        key = (done, running, failed)
        if key == self._last:
            return
        self._last = key
        self.stream.write(f"sweep: {self.text(done, running, failed, eta)}\n")
        self.stream.flush()

    def close(self) -> None:
        """End the bar (if one is shown)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None
