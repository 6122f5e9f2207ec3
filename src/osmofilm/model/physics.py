"""Model physics for users: energies, potentials and fluxes as functions of fields.

Every function takes dimensionless node arrays of one shape (or broadcastable
shapes) and a :class:`~osmofilm.model.parameters.Parameters`, and returns an array of
that shape; functions that need spatial derivatives take a
:class:`~osmofilm.model.grid.Grid` (planar or radial).  Every term is the model's own
(:mod:`osmofilm.model.spec`, the paper's by default, ``model=`` for another), as
generated for the solver (:mod:`osmofilm.model.pointwise`): nothing here is written a
second time.  Heights are in units of the adsorption layer h_a, lengths in L, times in
T; pressures and chemical potentials in gamma_h h_a / L^2, energies per area in
gamma_h h_a^2 / L^2.

The paper's free energy::

    F = int [ (h+xi)_x^2 / 2 + sigma xi_x^2 / 2 + xi^2 / (2 s) + f_w(h)
              + (h / Wm) (phi ln phi + (1 - phi) ln(1 - phi)) ] dx
"""

from __future__ import annotations

import numpy as np

from ..model.grid import Grid, square_gradient_operators
from ..model.parameters import Parameters
from .pointwise import evaluation_arguments, numpy_module
from .spec import DEFAULT_MODEL, model_parameters

__all__ = [
    "wetting_energy",
    "disjoining_slope",
    "disjoining_curvature",
    "mixing_energy",
    "pressure",
    "biomass_potential",
    "osmotic_flux",
    "osmotic_pressure_parts",
    "growth_flux",
    "energy_density",
    "potentials",
    "free_energy",
    "model_free_energy",
    "grand_potential",
    "equilibrium_contact_angle",
    "source_rates",
]


def _constants(terms, params) -> np.ndarray:
    return np.array([float(getattr(params, n)) for n in terms.PARAMETERS])


def _fields(terms, given: dict) -> dict:
    """``given`` with the fields it lacks filled in (broadcast to one shape): a fraction
    at 1/2 of its base, every other field 0, or 1 for one with a floor > 0."""
    arrays = {k: np.asarray(v, dtype=float) for k, v in given.items()}
    shape = np.broadcast_shapes(*(a.shape for a in arrays.values())) if arrays else ()
    out = {k: np.broadcast_to(v, shape) for k, v in arrays.items()}
    for name, _, _ in terms.FIELDS:
        if name not in out and name not in terms.FRACTIONS:
            out[name] = np.full(shape, 1.0 if terms.FLOORS.get(name, 0.0) > 0 else 0.0)
    for name, (base, _, _) in terms.FRACTIONS.items():
        if name not in out:
            out[name] = 0.5 * out[base]
    return out


def _node(terms, function: str, names, fields: dict, params):
    arguments = evaluation_arguments(terms, _fields(terms, fields))
    values = getattr(terms, function)(*arguments, _constants(terms, params))
    shape = arguments[0].shape
    return {k: np.broadcast_to(np.asarray(v, dtype=float), shape) for k, v in zip(names, values)}


def _rows(terms, fields: dict, params, potentials=None, operators=None) -> dict:
    """The row terms at the nodes (potentials and operators div(grad s) default 0)."""
    arguments = evaluation_arguments(terms, _fields(terms, fields))
    shape = arguments[0].shape
    potentials = potentials or {}
    pots = [
        np.broadcast_to(np.asarray(potentials.get(p[0], 0.0), float), shape)
        for p in terms.POTENTIALS
    ]
    count = terms.GRADIENTS + len(terms.VARIABLE_GRADIENTS)
    ops = operators if operators is not None else [np.zeros(shape)] * count
    values = terms.row_terms(*arguments, *pots, *ops, _constants(terms, params))
    return {
        k: np.broadcast_to(np.asarray(v, dtype=float), shape)
        for k, v in zip(terms.ROW_TERMS, values)
    }


def _default_parameters(model):
    return model_parameters(model)()


def energy_density(fields: dict, params=None, model: str = DEFAULT_MODEL) -> dict:
    """The local energy density of each of the model's energy terms.

    Parameters
    ----------
    fields : dict of str to array_like
        Node values of the model's fields by name (missing ones: see :func:`potentials`).
    params : Parameters, optional
        The model's parameters (default: its defaults).
    model : str
        A registered model.

    Returns
    -------
    dict of str to ndarray
        By term name (e.g. ``wetting``, ``substrate``, ``mixing``), units of
        gamma_h h_a^2 / L^2; the square-gradient parts are not local and not here.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> e = physics.energy_density({"h": 1.0, "psi": 0.5, "xi": 0.0})
    >>> sorted(e), round(float(e["wetting"]), 6), round(float(e["mixing"]), 6)
    (['mixing', 'substrate', 'wetting'], -0.3, -0.138629)
    """
    terms = numpy_module(model)
    params = params if params is not None else _default_parameters(model)
    return _node(terms, "energy_density", terms.ENERGY_TERMS, fields, params)


def _variation(name: str, fields: dict, params, model):
    terms = numpy_module(model)
    params = params if params is not None else _default_parameters(model)
    return _node(terms, "variation_terms", terms.VARIATIONS, fields, params)[name]


def wetting_energy(h, model: str = DEFAULT_MODEL):
    """The wetting energy f_w(h): the paper's -1/(2 h^2) + 1/(5 h^5), minimum -3/10 at
    the adsorption layer h = 1.

    Parameters
    ----------
    h : float or ndarray
        Film height (units of h_a), > 0, any shape.
    model : str
        A registered model with an energy term ``wetting`` (default the paper's).

    Returns
    -------
    float or ndarray
        The wetting energy per area (units of gamma_h h_a^2 / L^2), the shape of
        ``h`` (a float for a float).  Its derivative is :func:`disjoining_slope`.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> physics.wetting_energy(1.0)
    -0.3
    >>> np.round(physics.wetting_energy(np.array([1.0, 2.0, 10.0])), 6).tolist()
    [-0.3, -0.11875, -0.004998]
    >>> physics.wetting_energy(1.0, model="wetting-23")
    -0.5
    """
    return _plain(energy_density({"h": h}, model=model)["wetting"], h)


def _plain(value, like):
    """A float for a scalar input, else the array."""
    return float(value) if np.ndim(like) == 0 else np.array(value)


def disjoining_slope(h, model: str = DEFAULT_MODEL):
    """f_w'(h), minus the disjoining pressure: the paper's 1/h^3 - 1/h^6.

    Parameters
    ----------
    h : float or ndarray
        Film height (units of h_a), > 0, any shape.
    model : str
        A registered model with an energy term ``wetting`` (default the paper's).

    Returns
    -------
    float or ndarray
        f_w'(h) (units of gamma_h h_a / L^2), the shape of ``h``; zero at the
        adsorption layer h = 1 and the pressure of a flat film.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> physics.disjoining_slope(1.0), physics.disjoining_slope(2.0)
    (0.0, 0.109375)
    """
    return _plain(_variation("e_wetting_h", {"h": h}, None, model), h)


def disjoining_curvature(h, model: str = DEFAULT_MODEL):
    """f_w''(h), the derivative of :func:`disjoining_slope`: the paper's -3/h^4 + 6/h^7.

    Parameters
    ----------
    h : float or ndarray
        Film height (units of h_a), > 0, any shape.
    model : str
        A registered model with an energy term ``wetting`` (default the paper's).

    Returns
    -------
    float or ndarray
        f_w''(h) (units of gamma_h / L^2, those of f_w' per h_a), the shape of ``h``;
        3 at h = 1, where the flat adsorption layer is stable.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> physics.disjoining_curvature(1.0)
    3.0
    """
    return _plain(_variation("d_e_wetting_h_h", {"h": h}, None, model), h)


def equilibrium_contact_angle(model: str = DEFAULT_MODEL) -> float:
    """Contact angle on a rigid substrate, sqrt(-2 f_w(1)): the paper's sqrt(3/5).

    The equilibrium (Young) angle of a large drop on the adsorption layer,
    theta_eq; it sets the shape of :func:`osmofilm.model.initial.parabolic_drop`.

    Parameters
    ----------
    model : str
        A registered model with an energy term ``wetting`` (default the paper's).

    Returns
    -------
    float
        theta_eq, a slope in units of h_a / L (0.7746; 1 for ``wetting-23``).

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> round(physics.equilibrium_contact_angle(), 6)
    0.774597
    >>> round(physics.equilibrium_contact_angle()**2, 12)
    0.6
    >>> physics.equilibrium_contact_angle("wetting-23")
    1.0
    """
    return float(np.sqrt(-2.0 * wetting_energy(1.0, model)))


def mixing_energy(h, phi, wetting_parameter: float, model: str = DEFAULT_MODEL):
    """Entropic mixing energy per area, (h/Wm) (phi ln phi + (1-phi) ln(1-phi)).

    Parameters
    ----------
    h : float or ndarray
        Film height (units of h_a), broadcastable with ``phi``.
    phi : float or ndarray
        Biomass volume fraction Psi / h, in (0, 1) (dimensionless).
    wetting_parameter : float
        Wm (dimensionless), > 0.
    model : str
        A registered model with an energy term ``mixing`` (default the paper's).

    Returns
    -------
    float or ndarray
        The mixing energy per area (units of gamma_h h_a^2 / L^2), the
        broadcast shape of ``h`` and ``phi``; <= 0.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> round(float(physics.mixing_energy(1.0, 0.5, 5.0)), 6)  # -ln(2)/5, its minimum in phi
    -0.138629
    >>> np.round(physics.mixing_energy(np.array([1.0, 10.0]), 0.5, 5.0), 4).tolist()
    [-0.1386, -1.3863]
    """
    params = _default_parameters(model).replace(wetting_parameter=wetting_parameter)
    h, phi = np.broadcast_arrays(np.asarray(h, dtype=float), np.asarray(phi, dtype=float))
    return _plain(energy_density({"h": h, "psi": phi * h}, params, model)["mixing"], h)


def potentials(grid: Grid | None, fields: dict, params=None, model: str = DEFAULT_MODEL) -> dict:
    """The model's potentials (the algebraic unknowns) of a state, as the solver has them.

    Each potential's equation is ``pi - (its variation)``, linear in pi with
    coefficient 1, so pi is minus that equation at pi = 0, with the grid's
    Laplacians.

    Parameters
    ----------
    grid : Grid or None
        The nodes (N, planar or radial); None for potentials without a Laplacian
        (e.g. the paper's ``chemical_potential``; the others are then without
        their curvature terms).
    fields : dict of str to array_like, shape (N,)
        The model's fields by name; a missing fraction field is taken at 1/2 of its
        base, any other missing field 0 (1 with a floor).
    params : Parameters, optional
        The model's parameters (default: its defaults).
    model : str
        A registered model.

    Returns
    -------
    dict of str to ndarray
        By potential name (units of gamma_h h_a / L^2).

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> h = np.full(grid.size, 2.0)
    >>> mu = physics.potentials(grid, {"h": h, "psi": 0.75 * h, "xi": 0 * h})
    >>> float(mu["pressure"][3]), round(float(mu["chemical_potential"][3]), 6)
    (0.109375, 0.219722)
    """
    terms = numpy_module(model)
    params = params if params is not None else _default_parameters(model)
    full = _fields(terms, fields)
    operators = None
    if grid is not None:
        node = _node(terms, "node_terms", terms.NODE_TERMS, full, params)
        operators = square_gradient_operators(
            node,
            terms.GRADIENTS,
            terms.VARIABLE_GRADIENTS,
            grid.face_weights,
            grid.inverse_volumes,
        )
    rows = _rows(terms, full, params, operators=operators)
    return {p[0]: -rows[f"potential:{p[0]}"] + 0.0 for p in terms.POTENTIALS}  # no -0.0


def pressure(grid: Grid, h, xi, model: str = DEFAULT_MODEL):
    """p = f_w'(h) - (h + xi)_xx, the film pressure (the convective driving potential).

    The Laplacian is that of ``grid`` (zero slope at both ends; radial on a
    radial grid).  This is the algebraic unknown p of the solver, which
    stores it in results as ``pressure``.

    Parameters
    ----------
    grid : Grid
        The nodes the fields live on (N nodes).
    h : ndarray, shape (N,)
        Film height on the nodes (units of h_a).
    xi : ndarray, shape (N,)
        Substrate displacement on the nodes (units of h_a).
    model : str
        A registered model with a potential ``pressure`` of h (default the paper's).

    Returns
    -------
    ndarray, shape (N,)
        The pressure on the nodes (units of gamma_h h_a / L^2).

    Examples
    --------
    A flat film has no curvature: its pressure is ``p = f_w'(h)``
    (:func:`disjoining_slope`, which is minus the disjoining pressure Pi(h) = -f_w'(h)):

    >>> from osmofilm.model import physics
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> h = np.full(grid.size, 2.0)
    >>> np.allclose(physics.pressure(grid, h, np.zeros(grid.size)), physics.disjoining_slope(2.0))
    True

    At the apex of the parabolic drop the capillary pressure
    ``-h_xx = theta_eq^2 / (2 h0max)`` adds to it:

    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> drop = osmofilm.parabolic_drop(grid, h0max=20.0)
    >>> p = physics.pressure(grid, drop.h, drop.xi)
    >>> expected = 0.6 / (2 * 20.0) + physics.disjoining_slope(20.0)
    >>> bool(np.isclose(p[0], expected, rtol=1e-5))
    True
    """
    return potentials(grid, {"h": h, "xi": xi}, model=model)["pressure"]


def biomass_potential(phi, wetting_parameter: float, model: str = DEFAULT_MODEL):
    """mu_Psi = dF/dPsi = ln(phi / (1 - phi)) / Wm.

    The biomass chemical potential, the algebraic unknown m of the solver (in
    results: ``chemical_potential``).

    Parameters
    ----------
    phi : float or array_like
        Biomass volume fraction Psi / h, in (0, 1) (dimensionless), any shape.
    wetting_parameter : float
        Wm (dimensionless), > 0.
    model : str
        A registered model with a potential ``chemical_potential`` (default the paper's).

    Returns
    -------
    float or ndarray
        mu_Psi (units of gamma_h h_a / L^2), the shape of ``phi`` (a numpy
        float for a scalar); zero at phi = 1/2.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> physics.biomass_potential([0.5, 0.75], 5.0).round(6).tolist()  # 0 and ln(3)/5
    [0.0, 0.219722]
    """
    phi = np.asarray(phi, dtype=float)
    params = _default_parameters(model).replace(wetting_parameter=wetting_parameter)
    value = potentials(None, {"h": np.ones_like(phi), "psi": phi}, params, model)
    return value["chemical_potential"][()] if phi.ndim == 0 else value["chemical_potential"]


def osmotic_flux(p, phi, params: Parameters, model: str = DEFAULT_MODEL):
    """j_o = Qo (Pi - Pi_s) = Qo [-p - ln((1 - phi)/(1 - phi_eq)) / Wm] (into the film > 0).

    The solvent flux from the substrate (a chemostat at the osmotic pressure
    Pi_s, :attr:`~osmofilm.model.parameters.Parameters.substrate_osmotic_pressure`)
    into the film: the model's source ``osmotic_flux``.

    Parameters
    ----------
    p : float or array_like
        Film pressure (units of gamma_h h_a / L^2), broadcastable with ``phi``.
    phi : float or array_like
        Biomass volume fraction Psi / h, in (0, 1) (dimensionless).
    params : Parameters
        Supplies Qo, Wm and phi_eq.
    model : str
        A registered model with a source ``osmotic_flux`` (default the paper's).

    Returns
    -------
    float or ndarray
        j_o (units of h_a / T, a height per time; > 0 into the film), the
        broadcast shape of ``p`` and ``phi``.

    Examples
    --------
    A film at the equilibrium fraction and zero pressure exchanges nothing; a
    negative pressure (suction) draws solvent in:

    >>> from osmofilm.model import physics
    >>> params = osmofilm.Parameters(phi_eq=0.5, osmotic_mobility=0.01)
    >>> float(physics.osmotic_flux(0.0, 0.5, params)) == 0.0
    True
    >>> round(float(physics.osmotic_flux(-1.0, 0.5, params)), 6)  # Qo * 1
    0.01
    >>> bool(physics.osmotic_flux(0.0, 0.6, params) > 0)  # denser biomass draws solvent
    True
    """
    p, phi = np.broadcast_arrays(np.asarray(p, dtype=float), np.asarray(phi, dtype=float))
    terms = numpy_module(model)
    rows = _rows(terms, {"h": np.ones_like(phi), "psi": phi}, params, {"pressure": p})
    value = rows["source:osmotic_flux"]
    return value[()] if p.ndim == 0 else np.array(value)


def osmotic_pressure_parts(p, phi, params: Parameters, model: str = DEFAULT_MODEL):
    """Split Pi - Pi_s into (entropic, interfacial) parts; their sum is j_o / Qo.

    entropic = [ln(1 - phi_eq) - ln(1 - phi)] / Wm (j_o / Qo at p = 0),
    interfacial = (h+xi)_xx - f_w'(h) = -p.

    Parameters
    ----------
    p : float or array_like
        Film pressure (units of gamma_h h_a / L^2).
    phi : float or array_like
        Biomass volume fraction Psi / h, in (0, 1) (dimensionless).
    params : Parameters
        Supplies Wm and phi_eq.
    model : str
        A registered model with a source ``osmotic_flux`` (default the paper's).

    Returns
    -------
    entropic : float or ndarray
        The entropic part of Pi - Pi_s (units of gamma_h h_a / L^2), the shape of ``phi``.
    interfacial : float or ndarray
        The interfacial part, -p (units of gamma_h h_a / L^2), the shape of ``p``.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> params = osmofilm.Parameters()
    >>> p, phi = np.array([0.01, -0.02]), np.array([0.4, 0.5])
    >>> entropic, interfacial = physics.osmotic_pressure_parts(p, phi, params)
    >>> entropic.round(6).tolist(), interfacial.tolist()
    ([-0.036464, 0.0], [-0.01, 0.02])
    >>> np.allclose(entropic + interfacial,
    ...             physics.osmotic_flux(p, phi, params) / params.osmotic_mobility)
    True
    """
    phi = np.asarray(phi, dtype=float)
    entropic = osmotic_flux(np.zeros_like(phi), phi, params, model) / params.osmotic_mobility + 0.0
    return entropic, -np.asarray(p, dtype=float)


def source_rates(fields: dict, params=None, model: str = DEFAULT_MODEL, potentials=None) -> dict:
    """Every source rate of a model at the nodes, by source name.

    Parameters
    ----------
    fields : dict of str to array_like
        The model's fields by name (missing ones: see :func:`potentials`).
    params : Parameters, optional
        The model's parameters (default: its defaults).
    model : str
        A registered model.
    potentials : dict of str to array_like, optional
        The potentials the rates use (missing ones 0).

    Returns
    -------
    dict of str to ndarray
        By source name (units of its field per T): all sources, switched off or not.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> h = np.array([1.0, 30.0])
    >>> rates = physics.source_rates({"h": h, "psi": 0.5 * h}, model="surfactant")
    >>> sorted(rates), [abs(round(float(r), 9)) for r in rates["production"]]  # P (1 - e^(-Psi'))
    (['growth', 'osmotic_flux', 'production'], [0.0, 1e-05])
    """
    terms = numpy_module(model)
    params = params if params is not None else _default_parameters(model)
    rows = _rows(terms, dict(fields), params, dict(potentials or {}))
    return {s[0]: rows[f"source:{s[0]}"] for s in terms.SOURCES}


def growth_flux(h, psi, params: Parameters, model: str = DEFAULT_MODEL):
    """Logistic biomass production j_g (per unit area and time): the model's source
    ``growth``.

    ``j_g = g Psi (1 - phi) (1 - Psi/(h* phi_eq)) f_mod`` with
    ``f_mod = (1 - h_u phi_eq / Psi) (1 - exp(phi_eq - Psi))``: zero at
    Psi = phi_eq (the adsorption layer's biomass), Psi = h_u phi_eq (onset) and
    Psi = ``h*`` phi_eq (saturation), positive between the last two.  Exactly
    zero for a passive film (g = 0).

    Parameters
    ----------
    h : float or array_like
        Film height (units of h_a), > 0, broadcastable with ``psi``.
    psi : float or array_like
        Effective biomass height Psi (units of h_a), 0 < Psi < h.
    params : Parameters
        Supplies g, phi_eq, h_u and ``h*``.
    model : str
        A registered model with a source ``growth`` (default the paper's).

    Returns
    -------
    float or ndarray
        j_g (units of h_a / T, a biomass height per time), the broadcast shape of
        ``h`` and ``psi``.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> params = osmofilm.Parameters(growth_rate=1e-5)  # phi_eq 0.5, h_u 2, h* 120
    >>> psi = np.array([0.5, 1.0, 10.0, 60.0])  # layer, onset, a film, saturation
    >>> j = physics.growth_flux(2 * psi, psi, params)
    >>> (j[[0, 1, 3]] == 0).tolist(), bool(j[2] > 0)
    ([True, True, True], True)
    >>> physics.growth_flux(20.0, 10.0, osmofilm.Parameters()).tolist()  # passive
    0.0
    """
    h, psi = np.broadcast_arrays(np.asarray(h, dtype=float), np.asarray(psi, dtype=float))
    if params.growth_rate == 0.0:
        return np.zeros(h.shape)
    value = _rows(numpy_module(model), {"h": h, "psi": psi}, params)["source:growth"]
    return value[()] if h.ndim == 0 else np.array(value)


def model_free_energy(grid: Grid, fields: dict, params=None, model: str = DEFAULT_MODEL):
    """Total free energy F of each state of any model, from its energy terms.

    The local densities are summed over the nodes with the cell volumes, each
    square-gradient term ``a |grad s|^2 / 2`` over the faces (each weighted by its area
    times its length; a field-dependent a at a face the mean of its node values), which
    makes the DAE's operators the exact variations of this discrete energy: dF/du_i =
    -V_i a L(s)_i ds/du for a constant a (:class:`osmofilm.model.pointwise.GradientTerm`).

    Parameters
    ----------
    grid : Grid
        The nodes the fields live on (N nodes, planar or radial).
    fields : dict of str to array_like, shape (..., N)
        The model's fields by name, the last axis on the nodes (e.g. the
        ``(time, x)`` arrays of a result).
    params : Parameters, optional
        The model's parameters (default: its defaults).
    model : str
        A registered model.

    Returns
    -------
    ndarray, shape (...)
        F (energy per area, gamma_h h_a^2 / L^2, integrated over x in L; over the
        disc, in L^2, on a radial grid); a numpy float for 1-D fields.

    Examples
    --------
    >>> from osmofilm.model import physics
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> h = np.ones(grid.size)
    >>> fields = {"h": h, "psi": 0.5 * h, "xi": 0 * h}
    >>> round(float(physics.model_free_energy(grid, fields)), 6)  # (f_w(1) - ln 2 / Wm) 10
    -4.386294
    >>> round(float(physics.model_free_energy(grid, fields, model="wetting-23")), 6)
    -6.386294
    """
    terms = numpy_module(model)
    params = params if params is not None else _default_parameters(model)
    full = _fields(terms, fields)
    local = sum(_node(terms, "energy_density", terms.ENERGY_TERMS, full, params).values())
    node = _node(terms, "node_terms", terms.NODE_TERMS, full, params)
    coefficients = terms.gradient_coefficients(_constants(terms, params))
    weights = grid.spacing * grid.face_areas
    gradient = 0.0
    for k, a in enumerate(coefficients):
        if k in terms.VARIABLE_GRADIENTS:  # a(u) at a face: the mean of its node values
            a_node = np.asarray(node[f"a:{k}"], dtype=float)
            a = 0.5 * (a_node[..., :-1] + a_node[..., 1:])
        else:
            a = float(a)
        gradient = gradient + (0.5 * a * grid.face_gradient(node[f"s:{k}"]) ** 2) @ weights
    return gradient + np.asarray(local) @ grid.volumes


def free_energy(grid: Grid, h, psi, xi, params: Parameters, model: str = DEFAULT_MODEL, extra=None):
    """Total free energy F of each state; h, psi, xi of shape (..., N) give shape (...).

    :func:`model_free_energy` of the fields h, Psi and xi: for the paper's model
    ``F = sum_faces A dx [(h+xi)_x^2 + sigma xi_x^2] / 2 + sum_nodes V [xi^2/(2 s)
    + f_w(h) + mixing_energy(h, Psi/h)]``, over the half domain of the grid.

    Parameters
    ----------
    grid : Grid
        The nodes the fields live on (N nodes, planar or radial).
    h : array_like, shape (..., N)
        Film height (units of h_a), the last axis on the nodes (e.g. the
        ``(time, x)`` arrays of a result).
    psi : array_like, shape (..., N)
        Effective biomass height Psi (units of h_a), like ``h``.
    xi : array_like, shape (..., N)
        Substrate displacement (units of h_a), like ``h``.
    params : Parameters
        Supplies sigma, s and Wm.
    model : str
        A registered model with the fields h, psi, xi (default the paper's).
    extra : dict of str to array_like, optional
        The model's further fields by name, like ``h`` (e.g. ``surfactant``).

    Returns
    -------
    ndarray, shape (...)
        F (energy per area, gamma_h h_a^2 / L^2, integrated over x in L; over
        the disc, in L^2, on a radial grid); a numpy float for 1-D fields.

    Examples
    --------
    A flat adsorption layer at phi = 1/2 has F = (f_w(1) - ln(2)/Wm) * length:

    >>> from osmofilm.model import physics
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> h = np.ones(grid.size)
    >>> round(float(physics.free_energy(grid, h, 0.5 * h, 0 * h, osmofilm.Parameters())), 6)
    -4.386294
    >>> stack = np.ones((3, grid.size))  # three states at once
    >>> physics.free_energy(grid, stack, 0.5 * stack, 0 * stack, osmofilm.Parameters()).shape
    (3,)
    """
    return model_free_energy(grid, {"h": h, "psi": psi, "xi": xi, **(extra or {})}, params, model)


def grand_potential(
    grid: Grid, h, psi, xi, params: Parameters, model: str = DEFAULT_MODEL, extra=None
):
    """Omega = F + Pi_s int h dx: the Lyapunov functional of the passive (g = 0) dynamics.

    The film exchanges solvent with the substrate chemostat at Pi_s, so the
    passive dynamics decreases Omega, not F.

    Parameters
    ----------
    grid : Grid
        The nodes the fields live on (N nodes, planar or radial).
    h : array_like, shape (..., N)
        Film height (units of h_a), the last axis on the nodes.
    psi : array_like, shape (..., N)
        Effective biomass height Psi (units of h_a), like ``h``.
    xi : array_like, shape (..., N)
        Substrate displacement (units of h_a), like ``h``.
    params : Parameters
        Supplies sigma, s, Wm and phi_eq.
    model : str
        A registered model with the fields h, psi, xi (default the paper's).
    extra : dict of str to array_like, optional
        The model's further fields by name, like ``h`` (e.g. ``surfactant``).

    Returns
    -------
    ndarray, shape (...)
        Omega, in the unit of :func:`free_energy`.

    Examples
    --------
    On the adsorption layer at phi_eq = 1/2 the mixing energy and Pi_s h cancel,
    leaving the wetting energy f_w(1) = -3/10 per unit length:

    >>> from osmofilm.model import physics
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> h = np.ones(grid.size)
    >>> round(float(physics.grand_potential(grid, h, 0.5 * h, 0 * h, osmofilm.Parameters())), 6)
    -3.0
    """
    return free_energy(
        grid, h, psi, xi, params, model, extra
    ) + params.substrate_osmotic_pressure * (np.asarray(h) @ grid.volumes)
