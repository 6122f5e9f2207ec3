"""Headline run on the moving mesh with other slacks of the band controller.

    python benchmarks/studies/controller_slack.py TOLERANCE [TOLERANCE ...]

TOLERANCE is BandController.tolerance (the front may sit that fraction of the band
half-width off the centre before a re-plan; default 0.125).  Prints total steps, steps
to t = 1e6, wall time, final front and the number of re-plans.
"""

import functools
import json
import sys
import time

import osmofilm
import osmofilm.run.driver
from osmofilm.solve.mesh import BandController

params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
for tolerance in map(float, sys.argv[1:]):
    osmofilm.run.driver.BandController = functools.partial(BandController, tolerance=tolerance)
    log = []
    t0 = time.perf_counter()
    ds = osmofilm.simulate(
        params,
        4e7,
        mesh="moving",
        solver=osmofilm.SolverSettings(residual="numba"),
        trackers=[
            osmofilm.run.trackers.ProgressTracker(lambda t, t_end, steps: log.append((t, steps)))
        ],
    )
    print(
        json.dumps(
            {
                "tolerance": tolerance,
                "steps": int(ds.attrs["stats_steps"]),
                "steps_to_1e6": [s for t, s in log if t <= 1e6][-1],
                "wall_s": round(time.perf_counter() - t0, 2),
                "front": float(ds.tracked_front[-1]),
                "replans": int(ds.attrs["run_band_replans"]),
                "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            }
        ),
        flush=True,
    )
