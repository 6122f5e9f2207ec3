"""The run configuration: one object, validated blocks, an exact inverse through files."""

import dataclasses
import json

import numpy as np
import pytest

import osmofilm
from osmofilm import (
    Domain,
    InitialDrop,
    MeshSettings,
    OutputSettings,
    Parameters,
    RunConfig,
    SolverSettings,
    StopRules,
)

NON_DEFAULT = RunConfig(
    domain=Domain(350.0, "radial"),
    mesh=MeshSettings("moving", fine_spacing=0.5, band=12.0, behind_spacing=8.0),
    solver=SolverSettings(rtol=2e-6, atol=3e-9, atol_potentials=3e-5, max_step=1e5),
    stop=StopRules(front_distance=None, when_arrested=True, arrest_tolerance=2e-3),
    output=OutputSettings(count=7, track_exchange=True),
    initial=InitialDrop(15.0),
)


def test_every_block_survives_the_attributes_exactly():
    config = NON_DEFAULT.until(1234.5)
    attrs = config.to_attrs()
    assert set(attrs) == {
        f"config_{b}" for b in ("domain", "mesh", "solver", "stop", "output", "initial")
    }
    assert all(isinstance(v, str) for v in attrs.values())  # one JSON text per block
    assert json.loads(attrs["config_stop"])["front_distance"] is None
    assert RunConfig.from_attrs(attrs) == config
    assert RunConfig.from_attrs(RunConfig(initial=None).until(5.0).to_attrs()).initial is None


def test_a_files_settings_rebuild_its_run(tmp_path):
    params = Parameters(softness=1e4, growth_rate=5.3e-6)
    config = RunConfig(
        domain=Domain(300.0),
        mesh=MeshSettings("moving", fine_spacing=0.5),
        output=OutputSettings(count=6, track_exchange=True),
    )
    first = osmofilm.simulate(params, 500.0, config=config)
    path = osmofilm.save(first, tmp_path / "run.nc")
    back = osmofilm.load(path)
    rebuilt = RunConfig.from_dataset(back)
    # the file holds the configuration as run: the layout's None filled in for the film
    assert rebuilt == config.until(500.0).replace(mesh=config.mesh.resolved(params))
    assert rebuilt.mesh.max_spacing == 8.0
    again = osmofilm.simulate(
        osmofilm.model.parameters.parameters_of(back),
        rebuilt.t_end,
        times=rebuilt.times,
        config=rebuilt,
    )
    np.testing.assert_array_equal(again.h.values, first.h.values)
    assert again.attrs["stats_steps"] == first.attrs["stats_steps"]


LAYOUT_ACTIVE = {"fine_spacing": 0.125, "max_spacing": 8.0}
LAYOUT_PASSIVE = {"fine_spacing": 0.25, "max_spacing": 4.0}


def test_files_from_before_the_configuration_blocks_are_read():
    # 0.2 stored the configuration as flattened attributes; such a file still resumes.
    ds = osmofilm.simulate(Parameters(), 50.0, domain=Domain(300.0), mesh="moving")
    legacy = ds.copy()
    for name in [k for k in legacy.attrs if k.startswith("config_")]:
        del legacy.attrs[name]
    solver = SolverSettings()
    legacy.attrs.update({f"solver_{k}": v for k, v in solver.__dict__.items()})
    legacy.attrs.update({f"regrid_{k}": v for k, v in MeshSettings().layout().as_dict().items()})
    legacy.attrs.update(
        run_mesh="moving",
        run_stop_distance=-1.0,
        run_stop_when_arrested=0,
        run_arrest_tolerance=1e-3,
        run_track_exchange=0,
    )
    config = RunConfig.from_dataset(legacy)
    # 0.2 had the fixed far-field map, the constant plan and no hold: the file
    # continues with them.
    assert config.mesh == MeshSettings(
        "moving", far_field="fixed", hold=0.0, plan="constant", **LAYOUT_ACTIVE
    )
    # 0.2 had one atol, on xi too: the file continues with it
    assert config.solver == dataclasses.replace(solver, atol_substrate=solver.atol)
    assert config.stop.front_distance is None and config.domain.length == 300.0
    np.testing.assert_array_equal(config.times, ds.requested_time.values)


@pytest.mark.parametrize(
    "build, match",
    [
        (lambda: Domain(-1.0), "length"),
        (lambda: Domain(geometry="spherical"), "geometry must be one of"),
        (lambda: MeshSettings("adaptive"), "strategy must be one of"),
        (lambda: MeshSettings(fine_spacing=10.0), "must exceed 4 fine spacings"),
        (lambda: StopRules(front_distance=float("inf")), "front_distance"),
        (lambda: StopRules(when_arrested="yes"), "when_arrested"),
        (lambda: StopRules(arrest_tolerance=0.0), "arrest_tolerance"),
        (lambda: OutputSettings(count=0), "count"),
        (lambda: OutputSettings(times=[0.0, 2.0, 1.0]), "strictly increasing"),
        (lambda: InitialDrop(0.5), "precursor"),
        (lambda: RunConfig(mesh="moving"), "mesh must be an osmofilm MeshSettings"),
        (lambda: RunConfig().replace(grid=None), "no block 'grid'"),
        (lambda: RunConfig().until(-1.0), "t_end"),
        (lambda: RunConfig().until(10.0, times=[1.0, 20.0]), "exceed t_end"),
        (lambda: RunConfig().times, "no output times yet"),
    ],
)
def test_bad_settings_say_which_and_why(build, match):
    with pytest.raises(ValueError, match=match):
        build()


def test_a_radial_domain_gives_a_radial_run():
    params = Parameters(softness=1e2)
    ds = osmofilm.simulate(params, 10.0, domain=Domain(300.0, "radial"))
    assert ds.attrs["grid_geometry"] == "radial"
    assert RunConfig.from_dataset(ds).domain.geometry == "radial"


# -- the default mesh: 'auto' chosen per run --------------------------------------------
def test_auto_mesh_is_moving_for_active_films_and_regrid_for_passive_ones():
    from osmofilm.run.meshes import mesh_strategy

    short = dict(t_end=10.0, domain=osmofilm.Domain(300.0))
    cases = [
        (osmofilm.Parameters(growth_rate=5.3e-6), osmofilm.SolverSettings(), "moving"),
        # a passive drop also gets the coarser band of 0.2 (its contact line barely moves)
        (osmofilm.Parameters(), osmofilm.SolverSettings(), "regrid"),
        # the analytic Jacobian is written for fixed grids: 'auto' regrids then
        (
            osmofilm.Parameters(growth_rate=5.3e-6),
            osmofilm.SolverSettings(jacobian="sparse"),
            "regrid",
        ),
    ]
    for params, solver, expected in cases:
        assert osmofilm.MeshSettings().strategy == "auto"
        ds = osmofilm.simulate(params, solver=solver, **short)
        mesh = osmofilm.RunConfig.from_dataset(ds).mesh
        assert mesh.strategy == expected  # the file records what ran, not 'auto'
        layout = LAYOUT_ACTIVE if params.growth_rate > 0 else LAYOUT_PASSIVE
        assert mesh == osmofilm.MeshSettings(expected, **layout)
        # the file's node spacing at the contact line is the layout's
        assert min(np.diff(ds.x.values)) == pytest.approx(layout["fine_spacing"], rel=0.05)
    # a layout given by hand is kept for either kind of film
    given = osmofilm.MeshSettings(fine_spacing=0.2)
    assert given.resolved(osmofilm.Parameters()).fine_spacing == 0.2
    assert given.resolved(osmofilm.Parameters()).max_spacing == 4.0
    with pytest.raises(ValueError, match="resolved first"):
        mesh_strategy(osmofilm.MeshSettings())
    with pytest.raises(ValueError, match="strategy must be one of 'auto', 'fixed'"):
        osmofilm.MeshSettings("sliding")


def test_the_substrate_tolerance_follows_the_softness_and_bad_values_are_refused():
    from helpers import XI, H
    from osmofilm.solve.dae import FilmDAE

    grid = osmofilm.uniform_grid(50.0, 1.0)
    for s, expected in ((1e4, 1e-6), (1e-2, 1e-8)):
        dae = FilmDAE(Parameters(softness=s), grid)
        atol = SolverSettings().ida_options(dae)["atol"]
        assert np.all(atol[XI :: dae.nvar] == pytest.approx(expected))
        assert np.all(atol[H :: dae.nvar] == 1e-6)
    dae = FilmDAE(Parameters(softness=1e4), grid)
    given = SolverSettings(atol_substrate=3e-9).ida_options(dae)["atol"]
    assert np.all(given[XI :: dae.nvar] == 3e-9)
    with pytest.raises(ValueError, match="atol_substrate"):
        SolverSettings(atol_substrate=-1.0)
