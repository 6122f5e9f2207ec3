"""One number an active run must reproduce: the front of the spreading case at t = 1e7.

The reference is the grid-convergence study committed in benchmarks/convergence/REPORT.md
(raw data: data/convergence/spread_levels.json): s = 1e4, g = 5.3e-6, the h0max = 20
drop on [0, 2000], rtol 1e-6, atol 1e-8.  Its Richardson limit of levels 2, 3, 4 is
r(1e7) = 299.098 (moving mesh; 299.099 regrid), and 0.2's default mapping (level 2: fine
spacing 0.25, band 30, max spacing 4, behind spacing 16, growth 1.05) lies above it by
+0.139 % (moving; +0.144 % with 0.2's moving mesh) and +0.175 % (regrid), in the
rerun by 0.3.0.  Today's default (fine spacing 0.125, max
spacing 8; the moving mesh for this active film) lies +0.036 % above the limit 299.100
of the study of that default (benchmarks/convergence/default_spacing.py; 0.3.0), i.e. +0.037 %
above 299.098.  The time error is <= 0.003 % (the report's
"time err L2"); the margin below is ten times that.

A run that moves the front by more than that (a wrong factor in a flux, a changed
front measure, a broken band motion) fails here, where the unit tests of each term can
all pass.
"""

import numpy as np
import pytest

import osmofilm

#: Richardson limit of the front at t = 1e7 (REPORT.md, q_inf(2,3,4)).
FRONT_LIMIT = 299.098
#: The level-2 error against that limit, per mesh (REPORT.md, "err L2" of p(2,3,4)).
KNOWN_ERROR = {"moving": 0.139e-2, "regrid": 0.175e-2, "default": 0.037e-2}
#: Ten times the time-integration error of the report.
MARGIN = 0.03e-2
#: Level 2 of the study, given explicitly so that a change of the defaults does not
#: silently move the case away from its reference.
LEVEL_2 = osmofilm.solve.regrid.RegridPolicy(
    fine_spacing=0.25, band=30.0, max_spacing=4.0, growth=1.05, behind_spacing=16.0
)


@pytest.mark.parametrize(
    "mesh", ["default", "moving", pytest.param("regrid", marks=pytest.mark.slow)]
)  # default about 4 s, moving about 6 s, regrid about 12 s
def test_front_at_1e7_is_the_converged_value_within_the_known_grid_error(mesh):
    params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    times = np.union1d(osmofilm.default_times(1e7), [1e7])  # the study's samples up to 1e7
    ds = osmofilm.simulate(
        params,
        1e7,
        times=times,
        mesh=(
            osmofilm.MeshSettings()
            if mesh == "default"
            else osmofilm.MeshSettings(mesh, **LEVEL_2.as_dict())
        ),
        solver=osmofilm.SolverSettings(rtol=1e-6, atol=1e-8, atol_potentials=0.0001),
    )
    assert ds.attrs["status"] == "completed"
    front = float(osmofilm.observables(ds).front_position.sel(time=1e7))
    # The default mapping errs above the limit (REPORT.md), by its known error.
    low, high = FRONT_LIMIT * (1 - MARGIN), FRONT_LIMIT * (1 + KNOWN_ERROR[mesh] + MARGIN)
    assert low <= front <= high, f"front {front:.4f} outside [{low:.4f}, {high:.4f}]"
