"""The paper's model with an insoluble biosurfactant that the biomass produces.

A fourth field, Gamma (``surfactant``): the amount of surfactant per substrate
area on the film's free surface, in units of the amount at which production
stops (``Gamma_sat``).  Written in gradient-dynamics form after Thiele, Archer &
Plapp (J. Fluid Mech. 2012, insoluble surfactant) and Thiele, Archer & Pismen
(Phys. Rev. Fluids 2016), with the biomass of the paper; Trinschek, John & Thiele
(Soft Matter 14, 4464, 2018) study surfactant-driven spreading of colonies with
such a model, but only their abstract could be read, so the choices below are
stated, not taken from them.  The energy per area is the paper's plus the
surface's::

    f = f_w(h) + (1 - b Gamma) |d(h + xi)/dx|^2 / 2 + M ((Gamma + eps) ln(Gamma + eps) - Gamma)
        + (the paper's substrate and mixing terms),

an ideal (dilute) surfactant: the linear equation of state gamma = 1 - b Gamma
(the surface tension in units of gamma_h, in the capillary term) and the entropic
surface energy of strength M (the Marangoni number).  In the long-wave expansion
of the surface energy both come from one function (then b = (h_a / L)^2 M, the
defaults); here they are two parameters, so that the two effects of the
surfactant can be told apart: M drives the Marangoni flow, b lowers the surface
tension.  eps (GAMMA_EPS = 1e-3 Gamma_sat) keeps the surfactant's potential
finite where there is none; below Gamma ~ eps its entropy, and so its diffusion
and Marangoni stress, are weakened (a smaller eps makes the potential's
round-off, M / eps times that of Gamma, set the time steps).

The variations are the pressure p = delta(f_w + capillarity) / delta h =
f_w'(h) - div((1 - b Gamma) grad(h + xi)) and the surfactant's potential
``mu_Gamma = M ln(Gamma + eps) - b |grad(h + xi)|^2 / 2``.  The mobility is that of
the long-wave flow with a free surface carrying the surfactant (in the paper's
units, the film's h^3/(3 eta) made h^3/eta): the film's mean flux and the
surface velocity respond to -grad p and to the Marangoni stress
grad gamma = -Gamma grad mu_Gamma::

    J_h     = -(h^3 / eta) dp - (3 h^2 Gamma / (2 eta)) dmu_Gamma
    J_Psi   = phi J_h - Wm D Psi / eta dmu_Psi                (with the film)
    J_Gamma = -(3 h^2 Gamma / (2 eta)) dp - (3 h Gamma^2 / eta + D_s Gamma / M) dmu_Gamma

(symmetric and positive semi-definite in the full variations; D_s the surface
diffusivity, Gamma D_s / M giving Fick's flux -D_s dGamma).  The biomass
produces surfactant: ``production = P (1 - exp(phi_eq - Psi)) (1 - Gamma)``, zero
on the bare adsorption layer (Psi = phi_eq, which holds biomass in the paper's
model but is no colony), P (1 - Gamma) under a colony (Psi >> 1), until Gamma
reaches Gamma_sat = 1; like growth, it is outside the gradient dynamics.  Where
Psi dips below phi_eq the rate is slightly negative and Gamma may go below 0 by
as much: its mobilities vanish there (the floor 0), so it moves nothing.

The wetting energy is the paper's and ignores the surfactant.  A lower surface
tension then raises the equilibrium angle, theta^2 = -2 f_w(1) / (1 - b Gamma)
(less wettable), while the Marangoni flow pulls the film outward from where
there is more surfactant; Trinschek et al. describe surfactant as raising
wettability, which needs a wetting energy that depends on Gamma (not modelled).

With ``production_rate = 0`` and ``initial_surfactant = 0`` Gamma stays 0
everywhere and the model is the paper's.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..parameters import Parameters, _parameter
from ..spec import Field, ModelSpec, Potential, Source, SquareGradient, register, symbols
from .paper import FIELDS as PAPER_FIELDS
from .paper import film_sources, wetting_energy

#: Added to Gamma in the surfactant's entropy, so that its potential
#: M ln(Gamma + eps) is finite where there is no surfactant (units of Gamma_sat).
GAMMA_EPS = 1e-3

DESCRIPTION = "the paper's model with a biosurfactant the biomass produces (Marangoni flow)"

FIELDS = PAPER_FIELDS + (
    Field(
        "surfactant",
        "surfactant amount Gamma per substrate area",
        "conserved",
        units="Gamma_sat",
        floor=0.0,
        initial="initial_surfactant",
    ),
)


@dataclass(frozen=True)
class SurfactantParameters(Parameters):
    """The paper's parameters and the surfactant's (validated like them).

    Choices of this module, not values read from a source (Trinschek et al. 2018
    could be read in abstract only): production saturates Gamma under a colony
    within a few 1/P = 1e5 T (the time the paper's drops take to start spreading);
    b = 0.3 lowers the tension of a saturated surface to 0.7 gamma_h (common for
    biosurfactants); and M = b / eps^2 = 105 with eps = h_a / L = 0.0535 of the
    paper's calibration (:class:`~osmofilm.model.parameters.Scales`), the tie of the
    long-wave expansion of one surface energy.  D_s = 1e-4 L^2/T lets surfactant
    diffuse about 30 L in 1e7 T.

    Examples
    --------
    >>> from osmofilm.model.variants.surfactant import SurfactantParameters
    >>> p = SurfactantParameters(production_rate=1e-5)
    >>> p.production_rate, p.softness, p.tension_drop
    (1e-05, 10000.0, 0.3)
    >>> SurfactantParameters(tension_drop=1.0)
    Traceback (most recent call last):
        ...
    ValueError: tension_drop must be in the interval [0, 1), got 1.0
    """

    production_rate: float = _parameter(
        1e-5,
        "P",
        "1/T",
        "non-negative",
        "surfactant production rate of a colony (0: none)",
    )
    marangoni: float = _parameter(
        105.0,
        "M",
        "gamma_h h_a^2 / L^2",
        "positive",
        "Marangoni number: strength of the surfactant's entropic surface energy",
    )
    tension_drop: float = _parameter(
        0.3,
        "b",
        "1",
        "below one",
        "drop of the surface tension per Gamma_sat: gamma = 1 - b Gamma (units of gamma_h)",
    )
    surface_diffusivity: float = _parameter(
        1e-4, "D_s", "L^2/T", "non-negative", "surface diffusivity of the surfactant"
    )
    initial_surfactant: float = _parameter(
        0.0, "Gamma_0", "Gamma_sat", "non-negative", "surfactant amount at the start, uniform"
    )


@register("surfactant", SurfactantParameters, DESCRIPTION)
def surfactant() -> ModelSpec:
    """The model of this module (registered as ``"surfactant"``).

    Examples
    --------
    >>> from osmofilm.model.spec import get_model
    >>> spec = get_model("surfactant")
    >>> [f.name for f in spec.fields]
    ['h', 'psi', 'xi', 'surfactant']
    >>> spec.energy["surface"]
    marangoni*(-surfactant + (surfactant + 0.001)*log(surfactant + 0.001))
    """
    import sympy as sp
    from sympy.codegen.cfunctions import expm1

    s = symbols(FIELDS, SurfactantParameters)
    h, psi, xi, gamma = s["h"], s["psi"], s["xi"], s["surfactant"]
    phi = psi / h
    wm, phi_eq, marangoni = s["wetting_parameter"], s["phi_eq"], s["marangoni"]
    eta = 1 + (s["viscosity_ratio"] - 1) * phi
    energy = {
        "wetting": wetting_energy(h),
        "capillarity": SquareGradient(1 - s["tension_drop"] * gamma, h + xi),
        "substrate": (xi**2 / (2 * s["softness"]), SquareGradient(s["tension_ratio"], xi)),
        "mixing": h / wm * (phi * sp.log(phi) + (1 - phi) * sp.log(1 - phi)),
        "surface": marangoni * ((gamma + GAMMA_EPS) * sp.log(gamma + GAMMA_EPS) - gamma),
    }
    potentials = (
        Potential("pressure", "film pressure p", "h", ("wetting", "capillarity")),
        Potential("chemical_potential", "biomass chemical potential mu_Psi", "psi", ("mixing",)),
        Potential(
            "surfactant_potential",
            "surfactant chemical potential mu_Gamma",
            "surfactant",
            ("surface", "capillarity"),
            units="gamma_h h_a^2 / L^2",
        ),
    )
    marangoni_mobility = 3 * h**2 * gamma / (2 * eta)
    mobility = {
        ("h", "pressure"): h**3 / eta,
        ("h", "surfactant_potential"): marangoni_mobility,
        ("psi", "pressure"): h**2 * psi / eta,
        ("psi", "chemical_potential"): wm * s["diffusivity"] * psi / eta,
        ("psi", "surfactant_potential"): phi * marangoni_mobility,
        ("surfactant", "pressure"): marangoni_mobility,
        ("surfactant", "surfactant_potential"): 3 * h * gamma**2 / eta
        + s["surface_diffusivity"] * gamma / marangoni,
    }
    sources = film_sources(s) + (
        Source(
            "production",
            "surfactant production j_Gamma",
            "surfactant",
            s["production_rate"] * -expm1(phi_eq - psi) * (1 - gamma),
            units="Gamma_sat / T",
            switch="production_rate",
        ),
    )
    return ModelSpec(
        name="surfactant",
        description=DESCRIPTION,
        parameters=SurfactantParameters,
        fields=FIELDS,
        energy=energy,
        potentials=potentials,
        mobility=mobility,
        sources=sources,
        relaxation={"xi": s["substrate_mobility"]},
        symbols=s,
    )
