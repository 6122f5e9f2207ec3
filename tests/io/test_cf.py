"""The files pass the IOOS compliance checker's CF-1.8 suite without a high-priority failure.

``Conventions = "CF-1.8"`` is a claim; this holds the dimensionless file and its SI
copy (:func:`osmofilm.to_si`) to it with an independent checker, not our own reading
of the conventions.
"""

import pytest

import osmofilm

pytest.importorskip("compliance_checker")

from compliance_checker.runner import CheckSuite  # noqa: E402

SUITE = "cf:1.8"


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cf")
    ds = osmofilm.simulate(
        osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
        t_end=1e3,
        domain=osmofilm.Domain(300),
    )
    obs = osmofilm.observables(ds)
    # With the observables: their units are checked too.
    ds = ds.assign({name: obs[name] for name in obs.data_vars if name not in ds})
    run = osmofilm.save(ds, folder / "run.nc", fields="all")
    si = osmofilm.save(osmofilm.to_si(osmofilm.load(run)), folder / "si.nc")
    return {"dimensionless": run, "SI": si}


def _high_priority_failures(path) -> list[str]:
    suite = CheckSuite()
    suite.load_all_available_checkers()
    nc = suite.load_dataset(str(path))
    try:
        groups, errors = suite.run_all(nc, [SUITE], skip_checks=[])[SUITE]
    finally:
        nc.close()
    assert not errors, errors  # a check that crashed checked nothing
    report = suite.build_structure(SUITE, groups, str(path))
    failed = [r for r in report["high_priorities"] if r.value[0] < r.value[1]]
    return [f"{r.name}: {'; '.join(dict.fromkeys(r.msgs))}" for r in failed]


@pytest.mark.parametrize("kind", ["dimensionless", "SI"])
def test_no_high_priority_cf_failure(files, kind):
    assert _high_priority_failures(files[kind]) == []


def test_the_checker_sees_a_dimensionless_time_named_time(files, tmp_path):
    """The check above can fail: a file whose dimensionless time dimension is called
    'time' (as files were written before it was 't') is reported."""
    import xarray as xr

    ds = xr.open_dataset(files["dimensionless"], decode_times=False).load().rename(t="time")
    old = tmp_path / "old.nc"
    ds.to_netcdf(old, encoding={name: {"_FillValue": None} for name in ds.coords})
    failures = _high_priority_failures(old)
    assert any("standard_name='time'" in f for f in failures), failures


from test_to_si_every_kind import KINDS, arrested  # noqa: E402, F401  (the fixture, too)


@pytest.mark.slow
@pytest.mark.parametrize(
    "kind",
    [*KINDS, pytest.param("phase boundary", marks=pytest.mark.xdist_group("boundary-1e4"))],
)
def test_every_result_kind_passes_the_checker(kind, request, tmp_path):
    """Every kind of result osmofilm writes (runs of each model and geometry, their
    observables, sweeps, steady states, fronts, branches, fold and speed curves, phase
    boundaries, every scenario's file), dimensionless and in SI."""
    if kind == "phase boundary":
        ds = request.getfixturevalue("boundary_at_1e4")
    else:
        ds = KINDS[kind](request.getfixturevalue("arrested"), tmp_path)
    path = osmofilm.save(ds, tmp_path / "result.nc")
    si = osmofilm.save(osmofilm.to_si(osmofilm.load(path)), tmp_path / "si.nc")
    assert _high_priority_failures(path) == [], "dimensionless"
    assert _high_priority_failures(si) == [], "SI"
