"""Steps of the headline (0 -> 4e7) and arrest (0 -> 1e9) runs on the default mesh
with BandController attributes changed one at a time (issue 21, item 2: fewer steps).

    python benchmarks/studies/controller_scan.py '{"pace": 0.04}' ['{"check_every": 20}']

The first argument sets attributes of the moving mesh's BandController, the optional
second one MeshSettings fields.  Prints one line per run: the changes, g, steps, wall
time, and the fronts at 1e7 / 2e7 / 4e7 (headline) or the last front (arrest).
"""

import json
import sys
import time

import numpy as np

import osmofilm as o
from osmofilm.run import meshes

controller = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {}
settings = json.loads(sys.argv[2]) if len(sys.argv) > 2 else {}
original = meshes.MovingMesh.__init__


def patched(self, mesh_settings):
    original(self, mesh_settings)
    for name, value in controller.items():
        getattr(self.controller, name)  # AttributeError for a misspelt name
        setattr(self.controller, name, value)


meshes.MovingMesh.__init__ = patched
for g, t_end in ((5.3e-6, 4e7), (1.3e-6, 1e9)):
    start = time.perf_counter()
    ds = o.simulate(
        o.Parameters(softness=1e4, growth_rate=g),
        t_end,
        mesh=o.MeshSettings(**settings),
        solver=o.SolverSettings(residual="numba"),
    )
    wall = time.perf_counter() - start
    front = o.observables(ds).front_position
    times = front[front.dims[0]].values
    marks = [1e7, 2e7, 4e7] if g > 2e-6 else [t_end]
    fronts = " / ".join("%.3f" % np.interp(T, times, front.values) for T in marks)
    print(
        f"{json.dumps(controller)} {json.dumps(settings)} g={g:g} steps={ds.attrs['stats_steps']}"
        f" replans={ds.attrs.get('run_band_replans')} wall={wall:.1f}s fronts {fronts}",
        flush=True,
    )
