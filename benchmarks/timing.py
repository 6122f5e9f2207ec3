"""What the benchmark files share: a function that records its own wall time.

Not a benchmark: imported by ``test_benchmarks.py`` and ``test_steady_solvers.py``
(their folder is put on ``sys.path``).
"""

from __future__ import annotations

import time


def recording(function, seconds: list):
    """``function`` with each call's wall time (s) appended to ``seconds``, so that the
    smoke test, where pytest-benchmark times nothing, still has the numbers, and the
    rounds of ``benchmark.pedantic`` are kept beside its table.

    Examples
    --------
    >>> walls = []
    >>> recording(sum, walls)([1, 2, 3]), len(walls)
    (6, 1)
    """

    def timed(*args, **kwargs):
        t0 = time.perf_counter()
        out = function(*args, **kwargs)
        seconds.append(time.perf_counter() - t0)
        return out

    return timed
