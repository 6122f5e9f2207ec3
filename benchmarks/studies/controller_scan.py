"""Steps of the headline (0 -> 4e7) and arrest (0 -> 1e9) runs on the default mesh
with BandController attributes changed one at a time (fewer steps?).

    python benchmarks/studies/controller_scan.py '{"pace": 0.04}' ['{"check_every": 20}'] [--quick]

The first argument sets attributes of the moving mesh's BandController (patched into
MovingMesh.__init__), the optional second one MeshSettings fields.  Prints one line per
run: the changes, g, steps, wall time, and the fronts at 1e7 / 2e7 / 4e7 (headline) or
the last front (arrest).  Results: results/controller_scan_20261217T1203Z.txt.
``--quick``: both runs to 1e5.
"""

import json
import sys

from _harness import quick_flag, timed_runs

import osmofilm as o
from osmofilm.run import meshes

quick = quick_flag()
controller = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {}
settings = json.loads(sys.argv[2]) if len(sys.argv) > 2 else {}
original = meshes.MovingMesh.__init__


def patched(self, mesh_settings):
    original(self, mesh_settings)
    for name, value in controller.items():
        getattr(self.controller, name)  # AttributeError for a misspelt name
        setattr(self.controller, name, value)


meshes.MovingMesh.__init__ = patched
runs = timed_runs(
    quick, digits=3, mesh=o.MeshSettings(**settings), solver=o.SolverSettings(residual="numba")
)
for g, ds, wall, fronts in runs:
    print(
        f"{json.dumps(controller)} {json.dumps(settings)} g={g:g} steps={ds.attrs['stats_steps']}"
        f" replans={ds.attrs.get('run_band_replans')} wall={wall:.1f}s fronts {fronts}",
        flush=True,
    )
