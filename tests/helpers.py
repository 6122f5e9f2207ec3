"""What several test files share: the strong parameter set and the finite-difference
Jacobian check of the DAE (tests/solve/test_dae.py, tests/physics/test_radial.py), and the
units strings of earlier versions (tests/io/test_results.py, tests/study/test_sweep.py).
Importable as ``helpers``: ``pythonpath = ["tests"]`` in pyproject.toml."""

import numpy as np

from osmofilm import Parameters, refined_grid
from osmofilm.solve.layout import Layout

# The positions of the paper's unknowns in a node's block of y and of their equations
# in F (osmofilm.solve.layout: the same with and without the exchange, which closes
# the block).
_PAPER = Layout(3, track_exchange=True)
_NAMES = ("h", "psi", "xi", "pressure", "chemical_potential", "exchange")
H, PSI, XI, P, M, E = (_PAPER.index[name] for name in _NAMES)
EQ_H, EQ_PSI, EQ_XI, EQ_P, EQ_M, EQ_E = (_PAPER.row[name] for name in _NAMES)

# Parameters chosen so that every term of the Jacobian matters in its row: growth and
# osmotic exchange strong, a soft substrate with tension.  Correctness of a derivative
# does not depend on the size of its term; the check's power to see it does.
STRONG = Parameters(
    softness=30.0,
    growth_rate=0.05,
    osmotic_mobility=2.0,
    tension_ratio=0.7,
    viscosity_ratio=20.0,
    diffusivity=3.0,
)


def residual(dae, y, yp, t=0.0):
    out = np.empty(dae.size)
    dae.residual(t, y, yp, out)
    return out


def fd_jacobian(dae, y, yp, cj, t=0.0):
    """dF/dy + cj dF/dy' by central differences of the residual (at time t)."""
    jac = np.zeros((dae.size, dae.size))
    for j in range(dae.size):
        eps = 1e-6 * max(1.0, abs(y[j]))
        e = np.zeros(dae.size)
        e[j] = eps
        jac[:, j] = (
            residual(dae, y + e, yp + cj * e, t) - residual(dae, y - e, yp - cj * e, t)
        ) / (2 * eps)
    return jac


def jacobian_error(analytic, numeric):
    """Largest row-relative error: max_ij |A_ij - N_ij| / max_j |N_ij| over rows i."""
    scale = np.abs(numeric).max(axis=1)
    return float((np.abs(analytic - numeric).max(axis=1) / scale).max())


def strong_problem(perturbed_problem, geometry, track_exchange=False, moving=False):
    """(dae, y, yp) of :data:`STRONG` on a small grid; ``moving``: on a moving mesh
    whose band travels at 0.05 L/T from x = 20 (evaluate at t != 0)."""
    if moving:
        from osmofilm.solve.mesh import BandMapping, BandMotion, MovingMesh

        mesh = MovingMesh(
            BandMapping(length=60.0, fine_spacing=0.5, band=3.0, max_spacing=2.0),
            BandMotion(centre=20.0, speed=0.05, target=0.05),
            geometry=geometry,
        )
        return perturbed_problem(
            STRONG, 1, track_exchange, grid=mesh.grid(0.0), h0max=6.0, mesh=mesh
        )
    grid = refined_grid(60.0, centres=[20.0], fine_spacing=0.5, band=3.0, max_spacing=2.0)
    return perturbed_problem(
        STRONG, 1, track_exchange, grid=grid.with_geometry(geometry), h0max=6.0
    )


# -- CF-valid units ---------------------------------------------------------------------
#: Units strings of earlier versions, which UDUNITS reads as something else or nothing.
OLD_UNITS = {
    "h_a",
    "L",
    "T",
    "h_a / T",
    "h_a/T",
    "h_a L",
    "L/T",
    "h_a/L",
    "1/T",
    "gamma_h h_a / L^2",
    "gamma_h h_a^2 / L",
}
