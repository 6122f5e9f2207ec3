"""The paper's model with the wetting energy f_w(h) = -1/h + 1/(2 h^2).

Then f_w'(h) = 1/h^2 - 1/h^3 (zero at the adsorption layer h = 1, like the
paper's 1/h^3 - 1/h^6), and theta^2 = -2 f_w(1) = 1: the equilibrium contact
angle on a rigid substrate is 1 (the paper's is sqrt(3/5)).  Every other term,
and the parameters, are the paper's.
"""

from __future__ import annotations

from ..parameters import Parameters
from ..spec import ModelSpec, register
from .paper import film_model

DESCRIPTION = "the paper's model with f_w = -1/h + 1/(2h^2) (theta_eq = 1)"


def wetting_energy(h):
    """f_w(h) = -1/h + 1/(2 h^2) (units of gamma_h h_a^2 / L^2).

    Examples
    --------
    Zero slope at the adsorption layer and theta^2 = -2 f_w(1) = 1:

    >>> from osmofilm.model.variants.wetting_23 import wetting_energy
    >>> import sympy
    >>> h = sympy.Symbol("h")
    >>> sympy.diff(wetting_energy(h), h).subs(h, 1), -2 * wetting_energy(1.0)
    (0, 1.0)
    """
    return -1 / h + 1 / (2 * h**2)


@register("wetting-23", Parameters, DESCRIPTION)
def wetting_23() -> ModelSpec:
    """The paper's model with the wetting energy of this module (``"wetting-23"``).

    Examples
    --------
    >>> from osmofilm.model.spec import get_model
    >>> get_model("wetting-23").energy["wetting"]
    -1/h + 1/(2*h**2)
    """
    return film_model("wetting-23", DESCRIPTION, wetting_energy)
