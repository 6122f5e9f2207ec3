"""The planted faults of the mutation check (``python benchmarks/mutation/check.py``).

Each mutant is a plausible 1-2 % bug: one expression of the source scaled by 1.02
(or a constant moved by 2 %), named by what it breaks.  ``find`` must occur
exactly once in ``file`` (relative to ``src/osmofilm``); the check replaces it by
``replace`` in a copy of the sources and runs the default test suite on that copy.

Coverage asked of the list: every term of ``model/terms.py`` (per-node physics,
its derivative, the face fluxes, the moving-mesh terms), each geometry (planar,
radial; numpy and compiled assemblies), each mesh strategy's own terms (moving:
node velocities and the ALE fluxes; regrid: the conservative transfer) and every
scale of ``to_si`` (``io.results.MODEL_SCALES``).
"""

from __future__ import annotations

from typing import NamedTuple


class Mutant(NamedTuple):
    name: str
    group: str
    file: str
    find: str
    replace: str


T = "model/terms.py"
K = "solve/kernels.py"
R = "io/results.py"

MUTANTS = [
    # -- model/terms.py: one per term ---------------------------------------------------
    Mutant(
        "constants: osmotic mobility Qo x1.02",
        "terms",
        T,
        "c[C_QO] = params.osmotic_mobility",
        "c[C_QO] = 1.02 * params.osmotic_mobility",
    ),
    Mutant(
        "evaluation_point: phi = Psi / (1.02 h)",
        "terms",
        T,
        "phi = np.minimum(np.maximum(psi / h, c[C_PHI_EPS]), 1.0 - c[C_PHI_EPS])",
        "phi = np.minimum(np.maximum(psi / (1.02 * h), c[C_PHI_EPS]), 1.0 - c[C_PHI_EPS])",
    ),
    Mutant(
        "disjoining_slope: repulsive 1/h^6 x1.02",
        "terms",
        T,
        "return inv_h3 - inv_h3 * inv_h3",
        "return inv_h3 - 1.02 * inv_h3 * inv_h3",
    ),
    Mutant(
        "disjoining_curvature: -3/h^4 -> -3.06/h^4 (Jacobian only)",
        "terms",
        T,
        "return -3.0 * inv4 + 6.0 * inv4 * inv * inv * inv",
        "return -3.06 * inv4 + 6.0 * inv4 * inv * inv * inv",
    ),
    Mutant(
        "mobilities: Q_hh = 1.02 h^3 / eta",
        "terms",
        T,
        "q_conv = h * h * h * inv_eta",
        "q_conv = 1.02 * h * h * h * inv_eta",
    ),
    Mutant(
        "mobilities: diffusive Q_diff x1.02",
        "terms",
        T,
        "return q_conv, q_conv * phi, (c[C_WD] * h) * phi * inv_eta",
        "return q_conv, q_conv * phi, 1.02 * (c[C_WD] * h) * phi * inv_eta",
    ),
    Mutant(
        "mobility_derivatives: dQhh/dh x1.02",
        "terms",
        T,
        "3.0 * h * h * inv_eta + h * h * h * dinv_dh,",
        "1.02 * (3.0 * h * h * inv_eta + h * h * h * dinv_dh),",
    ),
    Mutant(
        "entropic_pressure x1.02",
        "terms",
        T,
        "return (c[C_LOG_SOLVENT_EQ] - log_solvent) * c[C_INV_WM]",
        "return 1.02 * (c[C_LOG_SOLVENT_EQ] - log_solvent) * c[C_INV_WM]",
    ),
    Mutant(
        "osmotic_flux: film pressure x1.02",
        "terms",
        T,
        "return c[C_QO] * (-p + entropic_pressure(log_solvent, c))",
        "return c[C_QO] * (-1.02 * p + entropic_pressure(log_solvent, c))",
    ),
    Mutant(
        "osmotic_flux_derivatives: dj_o/dp x1.02",
        "terms",
        T,
        "return -c[C_QO], djo_dphi * (-phi / h), djo_dphi / h",
        "return -1.02 * c[C_QO], djo_dphi * (-phi / h), djo_dphi / h",
    ),
    Mutant(
        "growth_flux: logistic cap h* x1.02",
        "terms",
        T,
        "        * (1.0 - psi * c[C_INV_PSI_MAX])\n        * -np.expm1(c[C_PHI_EQ] - psi)",
        "        * (1.0 - psi * c[C_INV_PSI_MAX] / 1.02)\n        * -np.expm1(c[C_PHI_EQ] - psi)",
    ),
    Mutant(
        "growth_flux_derivatives: dj_g/dh x1.02",
        "terms",
        T,
        "d_dh = g * onset * logistic * activation * phi / h",
        "d_dh = 1.02 * g * onset * logistic * activation * phi / h",
    ),
    Mutant(
        "biomass_potential: ln(phi) x1.02",
        "terms",
        T,
        "return (np.log(phi) - log_solvent) * c[C_INV_WM]",
        "return (1.02 * np.log(phi) - log_solvent) * c[C_INV_WM]",
    ),
    Mutant(
        "biomass_potential_derivatives: dmu/dh x1.02",
        "terms",
        T,
        "return -scale / h, scale / (phi * h)",
        "return -1.02 * scale / h, scale / (phi * h)",
    ),
    Mutant(
        "substrate_rate: substrate tension sigma x1.02",
        "terms",
        T,
        "c[C_K] * (disjoining - p + c[C_SIGMA] * laplacian_xi - xi * c[C_INV_S])",
        "c[C_K] * (disjoining - p + 1.02 * c[C_SIGMA] * laplacian_xi - xi * c[C_INV_S])",
    ),
    Mutant(
        "substrate_rate: elastic restoring xi/s x1.02",
        "terms",
        T,
        "c[C_K] * (disjoining - p + c[C_SIGMA] * laplacian_xi - xi * c[C_INV_S])",
        "c[C_K] * (disjoining - p + c[C_SIGMA] * laplacian_xi - 1.02 * xi * c[C_INV_S])",
    ),
    Mutant(
        "substrate_rate_derivatives: d/d(laplacian xi) x1.02",
        "terms",
        T,
        "return k, -k, k * c[C_SIGMA], -k * c[C_INV_S]",
        "return k, -k, 1.02 * k * c[C_SIGMA], -k * c[C_INV_S]",
    ),
    Mutant(
        "pressure_residual: Laplace pressure x1.02",
        "terms",
        T,
        "return p - disjoining + laplacian_surface",
        "return p - disjoining + 1.02 * laplacian_surface",
    ),
    Mutant(
        "pressure_residual_derivatives: d/d(laplacian) 1.02",
        "terms",
        T,
        "return 1.0, -1.0, 1.0",
        "return 1.0, -1.0, 1.02",
    ),
    Mutant(
        "face_fluxes: convective flux of h x1.02",
        "terms",
        T,
        "flux_h = -0.5 * (q_conv_r + q_conv_l) * dp",
        "flux_h = -0.51 * (q_conv_r + q_conv_l) * dp",
    ),
    Mutant(
        "face_fluxes: diffusive flux of Psi x1.02",
        "terms",
        T,
        "flux_psi = -0.5 * ((q_cross_r + q_cross_l) * dp + (q_diff_r + q_diff_l) * dm)",
        "flux_psi = -0.5 * ((q_cross_r + q_cross_l) * dp + 1.02 * (q_diff_r + q_diff_l) * dm)",
    ),
    Mutant(
        "face_flux_derivatives: dF_h/d(dp) x1.02",
        "terms",
        T,
        "        -0.5 * dp,\n        -0.5 * (q_conv_r + q_conv_l),",
        "        -0.5 * dp,\n        -0.51 * (q_conv_r + q_conv_l),",
    ),
    Mutant(
        "first_unphysical: accepts phi up to 1.02",
        "terms",
        T,
        "if not (phi.min() > 0 and phi.max() < 1):",
        "if not (phi.min() > 0 and phi.max() < 1.02):",
    ),
    # -- moving mesh: its own terms -------------------------------------------------------
    Mutant(
        "node_following (moving mesh): x1.02",
        "moving mesh",
        T,
        "return w * ((u_right - u_left) / (x_right - x_left))",
        "return 1.02 * w * ((u_right - u_left) / (x_right - x_left))",
    ),
    Mutant(
        "mesh_flux (moving mesh ALE flux): x1.02",
        "moving mesh",
        T,
        "return -0.5 * w_face * (u_left + u_right)",
        "return -0.51 * w_face * (u_left + u_right)",
    ),
    Mutant(
        "node velocities of the band mapping x1.02 (numpy path)",
        "moving mesh",
        "solve/mesh.py",
        "velocity = self.mapping.node_shift(x, centre) * speed",
        "velocity = 1.02 * self.mapping.node_shift(x, centre) * speed",
    ),
    Mutant(
        "compiled residual: ALE flux of h x1.02",
        "moving mesh",
        K,
        "right_h += _mesh_flux(w_face, h_node[i], h_node[i + 1])",
        "right_h += 1.02 * _mesh_flux(w_face, h_node[i], h_node[i + 1])",
    ),
    # -- regrid: its own term -------------------------------------------------------------
    Mutant(
        "conservative transfer: rescaled to 1.02 of the old integral",
        "regrid",
        "solve/regrid.py",
        "out *= target / got",
        "out *= 1.02 * target / got",
    ),
    # -- geometries -------------------------------------------------------------------
    Mutant(
        "planar cell volumes x1.02",
        "geometry",
        "model/grid.py",
        "volumes[1:-1] = 0.5 * (spacing[1:] + spacing[:-1])",
        "volumes[1:-1] = 0.51 * (spacing[1:] + spacing[:-1])",
    ),
    Mutant(
        "radial face areas 2 pi r x1.02",
        "geometry",
        "model/grid.py",
        "face_areas = 2.0 * np.pi * faces[1:-1]",
        "face_areas = 2.04 * np.pi * faces[1:-1]",
    ),
    Mutant(
        "numpy residual: radial face flux of h x1.02",
        "geometry",
        "solve/dae.py",
        "flux_h *= grid.face_areas",
        "flux_h *= 1.02 * grid.face_areas",
    ),
    Mutant(
        "compiled residual: radial face flux of h x1.02",
        "geometry",
        K,
        "right_h *= face_area[i]",
        "right_h *= 1.02 * face_area[i]",
    ),
    Mutant(
        "compiled residual, fixed grid: osmotic source x1.02",
        "geometry",
        K,
        "res[b + r_h] = _cell_divergence(left_h, right_h, inv_vol[i]) + yp[b + i_h] - j_o\n",
        "res[b + r_h] = _cell_divergence(left_h, right_h, inv_vol[i]) + yp[b + i_h] - 1.02 * j_o\n",
    ),
    # -- to_si: one per scale ---------------------------------------------------------
    *[
        Mutant(
            f"to_si scale {key} x1.02",
            "to_si",
            R,
            find,
            find.replace("lambda sc: ", "lambda sc: 1.02 * "),
        )
        for key, find in [
            ("h_a", '"h_a": ("h_a (adsorption-layer thickness)", lambda sc: sc.height, "m"),'),
            ("L", 'lambda sc: sc.length, "m"),'),
            ("T", 'lambda sc: sc.time, "s"),'),
            ("1/T", 'lambda sc: 1.0 / sc.time, "s-1"),'),
            ("L/T", 'lambda sc: sc.velocity, "m s-1"),'),
            ("h_a/T", 'lambda sc: sc.height / sc.time, "m s-1"),'),
            ("h_a/L", 'lambda sc: sc.height / sc.length, "1"),'),
            ("h_aL", 'lambda sc: sc.height * sc.length, "m2"),'),
            ("gamma_hh_a/L^2", "lambda sc: sc.pressure,"),
            ("gamma_hh_a^2/L", "lambda sc: sc.surface_tension * sc.height**2 / sc.length,"),
            ("h_aL^2", 'lambda sc: sc.height * sc.length**2, "m3"),'),
            ("gamma_hh_a^2", 'lambda sc: sc.surface_tension * sc.height**2, "J"),'),
        ]
    ],
    Mutant(
        "Scales: default velocity scale 2.8e-3 -> 2.85e-3 m/s",
        "to_si",
        "model/parameters.py",
        "time: float = math.sqrt(70e-3 * 1e-3 / 2e7) / 2.8e-3",
        "time: float = math.sqrt(70e-3 * 1e-3 / 2e7) / 2.85e-3",
    ),
]
