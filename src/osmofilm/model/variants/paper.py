"""The model of Pietz, John & Thiele: a biofilm on an osmotically active, soft substrate.

Fields h (film height), Psi (effective biomass height) and xi (substrate
displacement); the energy per area (docs/model.md)::

    f = f_w(h) + |d(h + xi)/dx|^2 / 2 + sigma |d xi/dx|^2 / 2 + xi^2 / (2 s)
        + (h / Wm) (phi ln phi + (1 - phi) ln(1 - phi)),     phi = Psi / h,
    f_w(h) = -1 / (2 h^2) + 1 / (5 h^5).

The mixing energy is homogeneous of degree one in (h, Psi), so by Gibbs-Duhem
it drops out of the film's flux and of the convective part of the biomass flux:
the fluxes are driven by the pressure p = delta(f_w + capillarity)/delta h and
the biomass potential m = delta(mixing)/delta Psi, with the mobility
[[h^3, 0], [h^2 Psi, Wm D Psi]] / eta, eta = 1 + (mu - 1) phi.  The osmotic
exchange is -Qo (delta F / delta h - ln(1 - phi_eq) / Wm), the growth logistic,
and the substrate relaxes at k = sqrt(s) / tau.
"""

from __future__ import annotations

from ..parameters import Parameters
from ..spec import Field, ModelSpec, Potential, Source, SquareGradient, register, symbols

#: Evaluation floor of the film height (h_a); the biomass fraction is clipped to
#: [PHI_EPS, 1 - PHI_EPS] (see osmofilm.model.spec.Field).
H_FLOOR = 1e-2
PHI_EPS = 1e-12

FIELDS = (
    Field("h", "film height", "conserved", floor=H_FLOOR),
    Field(
        "psi",
        "effective biomass height",
        "conserved",
        fraction_of="h",
        eps=PHI_EPS,
        fraction_name="phi",
    ),
    Field("xi", "substrate displacement", "relaxing"),
)


def wetting_energy(h):
    """f_w(h) of the paper (units of gamma_h h_a^2 / L^2): -1/(2 h^2) + 1/(5 h^5).

    Examples
    --------
    The equilibrium angle on a rigid substrate, theta^2 = -2 f_w(1):

    >>> from osmofilm.model.variants.paper import wetting_energy
    >>> round((-2 * wetting_energy(1.0)) ** 0.5, 6), round((3 / 5) ** 0.5, 6)
    (0.774597, 0.774597)
    """
    return -1 / (2 * h**2) + 1 / (5 * h**5)


def film_model(name: str, description: str, wetting, parameters=Parameters) -> ModelSpec:
    """The paper's model with the wetting energy ``wetting(h)`` (a sympy expression).

    The other variants of the paper's model build on this (e.g.
    :mod:`osmofilm.model.variants.wetting_23`).

    Parameters
    ----------
    name, description : str
        The model's registered name and its one line.
    wetting : callable
        f_w(h) for a sympy symbol h (units of gamma_h h_a^2 / L^2).
    parameters : type
        The parameter dataclass (default :class:`~osmofilm.model.parameters.Parameters`).

    Returns
    -------
    ModelSpec

    Examples
    --------
    >>> from osmofilm.model.variants.paper import film_model
    >>> spec = film_model("example", "f_w = -1/h^2 + 1/h^4", lambda h: -1 / h**2 + 1 / h**4)
    >>> spec.energy["wetting"]
    -1/h**2 + h**(-4)
    """
    import sympy as sp

    s = symbols(FIELDS, parameters)
    h, psi, xi = s["h"], s["psi"], s["xi"]
    phi = psi / h
    wm = s["wetting_parameter"]
    eta = 1 + (s["viscosity_ratio"] - 1) * phi
    energy = {
        "wetting": wetting(h),
        "capillarity": SquareGradient(1, h + xi),
        "substrate": (xi**2 / (2 * s["softness"]), SquareGradient(s["tension_ratio"], xi)),
        "mixing": h / wm * (phi * sp.log(phi) + (1 - phi) * sp.log(1 - phi)),
    }
    potentials = (
        Potential("pressure", "film pressure p", "h", ("wetting", "capillarity")),
        Potential("chemical_potential", "biomass chemical potential mu_Psi", "psi", ("mixing",)),
    )
    mobility = {
        ("h", "pressure"): h**3 / eta,
        ("psi", "pressure"): h**2 * psi / eta,
        ("psi", "chemical_potential"): wm * s["diffusivity"] * psi / eta,
    }
    return ModelSpec(
        name=name,
        description=description,
        parameters=parameters,
        fields=FIELDS,
        energy=energy,
        potentials=potentials,
        mobility=mobility,
        sources=film_sources(s),
        relaxation={"xi": s["substrate_mobility"]},
        symbols=s,
    )


def film_sources(s: dict) -> tuple:
    """The paper's two sources in the symbols ``s`` of a model with its fields h and psi:
    the osmotic exchange (tracked; in the full variation delta_h) and the logistic growth
    (switched by ``growth_rate``), for the models that build on the paper's.

    Examples
    --------
    >>> from osmofilm import Parameters
    >>> from osmofilm.model.variants.paper import FIELDS, film_sources
    >>> from osmofilm.model.spec import symbols
    >>> [source.name for source in film_sources(symbols(FIELDS, Parameters))]
    ['osmotic_flux', 'growth']
    """
    import sympy as sp
    from sympy.codegen.cfunctions import expm1

    psi, phi_eq, wm = s["psi"], s["phi_eq"], s["wetting_parameter"]
    phi = psi / s["h"]
    growth = (
        s["growth_rate"]
        * (psi - s["onset_height"] * phi_eq)
        * (1 - phi)
        * (1 - psi / (s["max_height"] * phi_eq))
        * -expm1(phi_eq - psi)
    )
    return (
        Source(
            "osmotic_flux",
            "osmotic solvent flux into the film j_o",
            "h",
            -s["osmotic_mobility"] * (s["delta_h"] - sp.log(1 - phi_eq) / wm),
            tracked=True,
        ),
        Source("growth", "biomass growth j_g", "psi", growth, switch="growth_rate"),
    )


@register("paper", Parameters, "Pietz, John & Thiele: f_w = -1/(2h^2) + 1/(5h^5)")
def paper() -> ModelSpec:
    """The paper's model (registered as ``"paper"``, the default).

    Examples
    --------
    >>> from osmofilm.model.spec import get_model
    >>> get_model("paper").energy["wetting"]
    -1/(2*h**2) + 1/(5*h**5)
    """
    return film_model("paper", "Pietz, John & Thiele: f_w = -1/(2h^2) + 1/(5h^5)", wetting_energy)
