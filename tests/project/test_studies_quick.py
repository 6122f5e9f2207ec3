"""Every kept study of benchmarks/studies/ (its index: benchmarks/studies/README.md) runs in
its ``--quick`` mode, each in a fresh process from the repository's root, so that a
refactor that breaks one is seen in the slow suite.  Only that they run is checked; their
numbers are the studies' own business (and are not written over the committed results)."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "benchmarks" / "studies"

#: study -> the arguments of its quick run (after ``--quick``).
QUICK_RUNS = {
    "arrest_by_layout": [],
    "arrested_cells": [],
    "arrested_long_limit": [],
    "arrested_pinned_convergence": [],
    "arrested_state": [],
    "atol_by_field": ['{"xi": 1e-6}'],
    "biomass_overshoot:peaks": ["peaks"],
    "biomass_overshoot:steady": ["steady"],
    "biomass_overshoot:convergence": ["convergence"],
    "biomass_overshoot:flat": ["flat"],
    "boundary_checks": [],
    "before_after": ["HEAD"],
    "behaviour_unchanged": ["HEAD"],
    "bice_evaluation": [],
    "claims_early_transient": [],
    "claims_relaxation_time": [],
    "claims_rigid_to_soft": [],
    "contact_line_pressure": [],
    "continuation": [],
    "controller_scan": ['{"pace": 0.04}'],
    "domain_question": [],
    "fold_curves": [],
    "front_speeds_vs_stepped": [],
    "ida_options": ['{"max_nonlin_iters": 6}'],
    "mesh_points": [],
    "model_rework": [],
    "moving_cost": [],
    "moving_step_profile": [],
    "near_arrest": [],
    "passive_mesh": [],
    "phase_diagram_mesh": [],
    "phase_table": [],
    "pool_choice": [],
    "radial_colony:spreading": ["spreading"],
    "radial_colony:arrested": ["arrested"],
    "radial_colony:cap": ["cap"],
    "radial_colony:convergence": ["convergence"],
    "radial_colony:budget": ["budget"],
    "radial_defaults": [],
    "radial_table": [],
    "round_off": ["HEAD"],
    "slope_linregress": [],
    "steady_cells": [],
    "steady_lu": [],
    "steps_by_time": [],
    "tolerance_scan": ['{"rtol": 2e-6}'],
    "travelling_front": [],
    "wetting_23_angle": [],
    "surfactant_spreading": [],
}
#: Studies that need a package osmofilm does not depend on.
NEEDS = {"bice_evaluation": "bice"}


def test_every_study_has_a_quick_run():
    scripts = {p.stem for p in STUDIES.glob("*.py") if not p.name.startswith("_")}
    assert scripts == {name.split(":")[0] for name in QUICK_RUNS}


@pytest.mark.slow
@pytest.mark.parametrize("name", QUICK_RUNS)
def test_study_runs_in_its_quick_mode(name):
    script = name.split(":")[0]
    if script in NEEDS and importlib.util.find_spec(NEEDS[script]) is None:
        pytest.skip(f"{script} needs {NEEDS[script]}, not installed")
    path = [str(ROOT / "src"), *filter(None, [os.environ.get("PYTHONPATH")])]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(path)}
    run = subprocess.run(
        [sys.executable, str(STUDIES / f"{script}.py"), "--quick", *QUICK_RUNS[name]],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-4000:]
    assert run.stdout.strip(), "a study prints its results"
