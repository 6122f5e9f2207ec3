"""The planted faults of the mutation check (``python benchmarks/mutation/check.py``).

Each mutant is a plausible 1-2 % bug: one expression of the source scaled by 1.02
(or a constant moved by 2 %), named by what it breaks.  ``find`` must occur
exactly once in ``file`` (relative to ``src/osmofilm``); the check replaces it by
``replace`` in a copy of the sources and runs the default test suite on that copy.

Coverage asked of the list: every term of the paper's model as its file states it
(``model/variants/paper.py``: each energy term, each mobility, each source and the
substrate's relaxation), the generator of the terms and their derivatives
(``model/pointwise.py``: the variations, the chain rule through phi, the evaluation
point, the physical range), the one assembly of residual and Jacobian
(``solve/dae.py``) and the generated kernel (``solve/kernels.py``), each geometry
(planar, radial), each mesh strategy's own terms (moving: node velocities, the ALE
flux and node following; regrid: the conservative transfer) and every scale of
``to_si`` (``io.results.MODEL_SCALES``).  Since no derivative is written by hand, the
Jacobian checks catch the generator's faults but not a wrong term: those must be caught
by the physics tests.
"""

from __future__ import annotations

from typing import NamedTuple


class Mutant(NamedTuple):
    name: str
    group: str
    file: str
    find: str
    replace: str


P = "model/variants/paper.py"
W = "model/pointwise.py"
D = "solve/dae.py"
K = "solve/kernels.py"
G = "solve/geometry.py"
R = "io/results.py"
S = "model/variants/surfactant.py"

MUTANTS = [
    # -- the paper's model, as its file states it -----------------------------------------
    Mutant(
        "wetting energy: repulsive 1/(5 h^5) x1.02",
        "model",
        P,
        "return -1 / (2 * h**2) + 1 / (5 * h**5)",
        "return -1 / (2 * h**2) + 1.02 / (5 * h**5)",
    ),
    Mutant(
        "capillarity: surface tension x1.02",
        "model",
        P,
        '"capillarity": SquareGradient(1, h + xi),',
        '"capillarity": SquareGradient(1.02, h + xi),',
    ),
    Mutant(
        "substrate: elastic energy xi^2/(2s) x1.02",
        "model",
        P,
        '(xi**2 / (2 * s["softness"]),',
        '(1.02 * xi**2 / (2 * s["softness"]),',
    ),
    Mutant(
        "substrate: tension sigma x1.02",
        "model",
        P,
        'SquareGradient(s["tension_ratio"], xi)',
        'SquareGradient(1.02 * s["tension_ratio"], xi)',
    ),
    Mutant(
        "mixing energy x1.02",
        "model",
        P,
        '"mixing": h / wm * (phi * sp.log(phi)',
        '"mixing": 1.02 * h / wm * (phi * sp.log(phi)',
    ),
    Mutant(
        "viscosity: eta = 1 + 1.02 (mu - 1) phi",
        "model",
        P,
        'eta = 1 + (s["viscosity_ratio"] - 1) * phi',
        'eta = 1 + 1.02 * (s["viscosity_ratio"] - 1) * phi',
    ),
    Mutant(
        "mobility Q_hh = 1.02 h^3 / eta",
        "model",
        P,
        '("h", "pressure"): h**3 / eta,',
        '("h", "pressure"): 1.02 * h**3 / eta,',
    ),
    Mutant(
        "mobility Q_hPsi x1.02",
        "model",
        P,
        '("psi", "pressure"): h**2 * psi / eta,',
        '("psi", "pressure"): 1.02 * h**2 * psi / eta,',
    ),
    Mutant(
        "mobility Q_diff (biomass diffusion) x1.02",
        "model",
        P,
        '("psi", "chemical_potential"): wm * s["diffusivity"] * psi / eta,',
        '("psi", "chemical_potential"): 1.02 * wm * s["diffusivity"] * psi / eta,',
    ),
    Mutant(
        "osmotic exchange: mobility Qo x1.02",
        "model",
        P,
        '-s["osmotic_mobility"] * (s["delta_h"]',
        '-1.02 * s["osmotic_mobility"] * (s["delta_h"]',
    ),
    Mutant(
        "osmotic exchange: the substrate's potential x1.02",
        "model",
        P,
        '(s["delta_h"] - sp.log(1 - phi_eq) / wm)',
        '(s["delta_h"] - 1.02 * sp.log(1 - phi_eq) / wm)',
    ),
    Mutant(
        "growth: rate g x1.02",
        "model",
        P,
        's["growth_rate"]\n        * (psi - s["onset_height"] * phi_eq)',
        '1.02 * s["growth_rate"]\n        * (psi - s["onset_height"] * phi_eq)',
    ),
    Mutant(
        "growth: onset h_u x1.02",
        "model",
        P,
        '* (psi - s["onset_height"] * phi_eq)',
        '* (psi - 1.02 * s["onset_height"] * phi_eq)',
    ),
    Mutant(
        "growth: logistic cap h* x1.02",
        "model",
        P,
        '* (1 - psi / (s["max_height"] * phi_eq))',
        '* (1 - psi / (1.02 * s["max_height"] * phi_eq))',
    ),
    Mutant(
        "substrate relaxation k = 1.02 sqrt(s)/tau",
        "model",
        P,
        'relaxation={"xi": s["substrate_mobility"]},',
        'relaxation={"xi": 1.02 * s["substrate_mobility"]},',
    ),
    # -- the generator: variations, derivatives, evaluation ------------------------------
    Mutant(
        "variation of a square-gradient term x1.02 (the Laplace pressure)",
        "generator",
        W,
        "out += -w * (1 if g.variable else g.coefficient) * self._div[k]",
        "out += -1.02 * w * (1 if g.variable else g.coefficient) * self._div[k]",
    ),
    Mutant(
        "derivative by a fraction field: d/dPsi = 1.02 (1/h) d/dphi (Jacobian only)",
        "generator",
        W,
        "return sp.diff(expr, self.fraction[u]) / v",
        "return 1.02 * sp.diff(expr, self.fraction[u]) / v",
    ),
    Mutant(
        "chain rule through phi: d/dh|Psi = d/dh|phi - 1.02 phi/h d/dphi (Jacobian only)",
        "generator",
        W,
        "out -= phi / sym[u] * sp.diff(expr, phi)",
        "out -= 1.02 * phi / sym[u] * sp.diff(expr, phi)",
    ),
    Mutant(
        "evaluation point (numpy): phi = Psi / (1.02 h)",
        "generator",
        W,
        "np.maximum(values[name] / evaluated[base], eps)",
        "np.maximum(values[name] / (1.02 * evaluated[base]), eps)",
    ),
    Mutant(
        "first_unphysical: accepts phi up to 1.02",
        "generator",
        W,
        "if not (fraction.min() > 0 and fraction.max() < 1):",
        "if not (fraction.min() > 0 and fraction.max() < 1.02):",
    ),
    # -- the assembly (numpy residual and analytic Jacobian) --------------------------------
    Mutant(
        "numpy residual: face flux -0.51 (Q_L + Q_R) d pi",
        "assembly",
        D,
        "flux = -0.5 * total",
        "flux = -0.51 * total",
    ),
    Mutant(
        "numpy residual: sources x1.02",
        "assembly",
        D,
        'out -= frame.cell_sources(rows[f"source:{name}"])',
        'out -= 1.02 * frame.cell_sources(rows[f"source:{name}"])',
    ),
    Mutant(
        "Jacobian: d(face flux)/d(potential) x1.02",
        "assembly",
        D,
        "left[:, index[b]] += q_face * weight",
        "left[:, index[b]] += 1.02 * q_face * weight",
    ),
    Mutant(
        "Jacobian: the Laplacian's lower stencil x1.02",
        "assembly",
        D,
        "lower[1:] = weight * inv_vol[1:]",
        "lower[1:] = 1.02 * weight * inv_vol[1:]",
    ),
    # -- the generated kernel ------------------------------------------------------------
    Mutant(
        "compiled residual: face flux -0.51 (Q_L + Q_R) d pi",
        "kernel",
        K,
        'lines.append(f"            right_{u} = -0.5 * ({',
        'lines.append(f"            right_{u} = -0.51 * ({',
    ),
    Mutant(
        "compiled residual: sources x1.02",
        "kernel",
        K,
        '+ (f" - ({gain}) * cell" if gain else ""),',
        '+ (f" - 1.02 * ({gain}) * cell" if gain else ""),',
    ),
    # -- moving mesh: its own terms -------------------------------------------------------
    Mutant(
        "node_following (moving mesh, numpy): x1.02",
        "moving mesh",
        G,
        "return w * ((u_right - u_left) / (x_right - x_left))",
        "return 1.02 * w * ((u_right - u_left) / (x_right - x_left))",
    ),
    Mutant(
        "mesh_flux (moving mesh ALE flux, numpy): x1.02",
        "moving mesh",
        G,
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
        "compiled residual: ALE flux x1.02",
        "moving mesh",
        K,
        'f"                right_{u} += -0.5 * (0.5 * (w[i] + w[i + 1])) * "',
        'f"                right_{u} += -0.51 * (0.5 * (w[i] + w[i + 1])) * "',
    ),
    Mutant(
        "compiled residual: node following x1.02",
        "moving mesh",
        K,
        'f"            following = w[i] * ((y[b + {n + index[r]}]',
        'f"            following = 1.02 * w[i] * ((y[b + {n + index[r]}]',
    ),
    Mutant(
        "Jacobian, moving mesh: the ALE flux x1.02",
        "moving mesh",
        D,
        "factor = -0.5 * w_face * area",
        "factor = -0.51 * w_face * area",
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
        "numpy residual: radial face flux x1.02",
        "geometry",
        D,
        "flux *= grid.face_areas",
        "flux *= 1.02 * grid.face_areas",
    ),
    Mutant(
        "compiled residual: radial face flux x1.02",
        "geometry",
        K,
        'f"                right_{u} *= face_area[i]",',
        'f"                right_{u} *= 1.02 * face_area[i]",',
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
            ("L", '(lateral length scale)", lambda sc: sc.length, "m"),'),
            ("T", 'lambda sc: sc.time, "s"),'),
            ("1/T", '"1/T": ("1/T (rate scale)", lambda sc: 1.0 / sc.time, "s-1"),'),
            ("L/T", 'lambda sc: sc.velocity, "m s-1"),'),
            ("h_a/T", 'lambda sc: sc.height / sc.time, "m s-1"),'),
            ("h_a/L", 'lambda sc: sc.height / sc.length, "1"),'),
            ("h_aL", 'lambda sc: sc.height * sc.length, "m2"),'),
            ("gamma_hh_a/L^2", "lambda sc: sc.pressure,"),
            ("gamma_hh_a^2/L", "lambda sc: sc.surface_tension * sc.height**2 / sc.length,"),
            ("h_aL^2", 'lambda sc: sc.height * sc.length**2, "m3"),'),
            ("gamma_hh_a^2", 'lambda sc: sc.surface_tension * sc.height**2, "J"),'),
            ("gamma_hh_a^2/L^2", "lambda sc: sc.surface_tension * sc.height**2 / sc.length**2,"),
            ("L^2/T", 'lambda sc: sc.length**2 / sc.time, "m2 s-1"),'),
            ("Gamma_sat/T", '(surfactant production)", lambda sc: 1.0 / sc.time, "s-1"),'),
            ("Gamma_satL", '(surfactant per unit width)", lambda sc: sc.length, "m"),'),
            ("Gamma_satL^2", 'lambda sc: sc.length**2, "m2"),'),
        ]
    ],
    # -- the variant 'surfactant': its terms and the field-dependent square gradient ------
    Mutant(
        "surfactant: tension drop b in the capillarity x1.02",
        "model",
        S,
        '"capillarity": SquareGradient(1 - s["tension_drop"] * gamma, h + xi),',
        '"capillarity": SquareGradient(1 - 1.02 * s["tension_drop"] * gamma, h + xi),',
    ),
    Mutant(
        "surfactant: surface entropy M x1.02",
        "model",
        S,
        '"surface": marangoni * ((gamma + GAMMA_EPS)',
        '"surface": 1.02 * marangoni * ((gamma + GAMMA_EPS)',
    ),
    Mutant(
        "surfactant: Marangoni mobility 3 h^2 Gamma / (2 eta) x1.02",
        "model",
        S,
        "marangoni_mobility = 3 * h**2 * gamma / (2 * eta)",
        "marangoni_mobility = 3.06 * h**2 * gamma / (2 * eta)",
    ),
    Mutant(
        "surfactant: biomass carried by the Marangoni flow x1.02",
        "model",
        S,
        '("psi", "surfactant_potential"): phi * marangoni_mobility,',
        '("psi", "surfactant_potential"): 1.02 * phi * marangoni_mobility,',
    ),
    Mutant(
        "surfactant: convective surface mobility 3 h Gamma^2 / eta x1.02",
        "model",
        S,
        "3 * h * gamma**2 / eta",
        "3.06 * h * gamma**2 / eta",
    ),
    Mutant(
        "surfactant: surface diffusivity x1.02",
        "model",
        S,
        '+ s["surface_diffusivity"] * gamma / marangoni,',
        '+ 1.02 * s["surface_diffusivity"] * gamma / marangoni,',
    ),
    Mutant(
        "surfactant: production x1.02",
        "model",
        S,
        's["production_rate"] * -expm1(phi_eq - psi) * (1 - gamma),',
        '1.02 * s["production_rate"] * -expm1(phi_eq - psi) * (1 - gamma),',
    ),
    Mutant(
        "square gradient: |grad s|^2 of a field-dependent term x1.02 (numpy)",
        "generator",
        "model/grid.py",
        "share = 0.5 * face_weights * step * step",
        "share = 0.51 * face_weights * step * step",
    ),
    Mutant(
        "square gradient: face tension of div(a grad s) x1.02 (numpy)",
        "generator",
        "model/grid.py",
        "divs.append(divergence(0.5 * (a[:-1] + a[1:]) * face_weights * step, inverse_volumes))",
        "divs.append(divergence(0.51 * (a[:-1] + a[1:]) * face_weights * step, inverse_volumes))",
    ),
    Mutant(
        "square gradient: (da/du) sq / 2 in the variation x1.02",
        "generator",
        W,
        "out += da / 2 * self._sq[k]",
        "out += da / 1.96 * self._sq[k]",
    ),
    Mutant(
        "square gradient: |grad s|^2 in the generated kernel x1.02",
        "assembly",
        K,
        'f"            right_q{k} = 0.5 * face_weight[i] * step_s{k} * step_s{k}",',
        'f"            right_q{k} = 0.51 * face_weight[i] * step_s{k} * step_s{k}",',
    ),
    Mutant(
        "square gradient: Jacobian of |grad s|^2 x1.02",
        "assembly",
        D,
        "q_right[:-1] = weight * step * inv_vol[:-1]",
        "q_right[:-1] = 1.02 * weight * step * inv_vol[:-1]",
    ),
    Mutant(
        "square gradient: Jacobian of div(a grad s) in a x1.02",
        "assembly",
        D,
        "half_right[:-1] = 0.5 * weight * step * inv_vol[:-1]",
        "half_right[:-1] = 0.51 * weight * step * inv_vol[:-1]",
    ),
    Mutant(
        "regrid: a further field's amount x1.02 in the transfer",
        "mesh",
        "solve/regrid.py",
        "name: interpolate_conservative(old, new, values, multiplicative=False)",
        "name: 1.02 * interpolate_conservative(old, new, values, multiplicative=False)",
    ),
    Mutant(
        "Scales: default velocity scale 2.8e-3 -> 2.85e-3 m/s",
        "to_si",
        "model/parameters.py",
        "time: float = math.sqrt(70e-3 * 1e-3 / 2e7) / 2.8e-3",
        "time: float = math.sqrt(70e-3 * 1e-3 / 2e7) / 2.85e-3",
    ),
]
