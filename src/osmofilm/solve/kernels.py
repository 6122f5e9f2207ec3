"""The DAE residual compiled with numba (optional: ``pip install 'osmofilm[fast]'``).

The terms are the functions of :mod:`osmofilm.model.terms` and the discrete
operators of :mod:`osmofilm.model.grid` (:data:`TERMS`), compiled by numba and
called from one loop over the nodes; the geometry at time t comes packed from
:mod:`osmofilm.solve.geometry` and the layout codes from :mod:`osmofilm.solve.layout`.
Only the loop (the order in which faces and nodes are visited) is written here,
so this residual equals the numpy one of :meth:`osmofilm.solve.dae.FilmDAE.residual`
to round-off by construction (the tests check it).  The numpy residual is a chain
of about 45 array operations on ~800-element arrays, so its cost is mostly per-call
overhead; the loop costs about a third of that, most of it the three
logarithms/exponentials per node.

numba is imported only when a compiled residual is first asked for, so that
``import osmofilm`` stays light.  The machine code is cached on disk in a folder
named after a hash of this file and of the modules of :data:`TERMS` (numba's own
cache check looks only at the file that defines the kernel, so an edited model
would otherwise run stale code); it compiles once per installation and model version.
"""

from __future__ import annotations

import hashlib
import importlib.util
import math
import os
import types
from pathlib import Path
from typing import Callable

import numpy as np

from ..model import grid as operators
from ..model import terms as model
from . import geometry as G
from . import layout as L
from . import mesh as band_mesh
from .dae import FilmDAE

__all__ = [
    "numba_available",
    "compiled_residual",
    "compiled_frame",
    "resolve_backend",
    "BACKENDS",
]

#: Accepted values of ``SolverSettings.residual``.
BACKENDS = ("auto", "numpy", "numba")

_kernel = None  # the compiled kernel, built on first use

#: The functions of osmofilm.model.terms and osmofilm.model.grid the kernel calls, by module.
TERMS = {
    model: (
        "evaluation_point",
        "disjoining_slope",
        "mobilities",
        "entropic_pressure",
        "osmotic_flux",
        "growth_flux",
        "biomass_potential",
        "substrate_rate",
        "pressure_residual",
        "node_following",
        "face_fluxes",
        "mesh_flux",
    ),
    operators: ("face_difference", "face_mean", "cell_divergence"),
}

# The compiled terms, as module globals ``_<name>``; set by _build_kernel before the
# kernel is compiled (numba resolves these globals at compile time).
_evaluation_point = _disjoining_slope = _mobilities = _osmotic_flux = None
_growth_flux = _biomass_potential = _substrate_rate = _face_fluxes = _mesh_flux = None
_pressure_residual = _node_following = _face_difference = _face_mean = _cell_divergence = None

#: The scalar functions of :mod:`osmofilm.solve.mesh` that :func:`frame_kernel` calls.
MAPPING_TERMS = ("side_count", "side_inverse", "side_density", "side_plateau", "far_spacing")
_frame = None  # the compiled frame kernel, built on first use
_side_count = _side_inverse = _side_density = _side_plateau = _far_spacing = None


def numba_available() -> bool:
    """Whether numba is installed (found without importing it).

    Returns
    -------
    bool
        True if ``import numba`` would find the package (the ``fast`` extra).

    Examples
    --------
    >>> import importlib.util
    >>> from osmofilm.solve import kernels
    >>> kernels.numba_available() == (importlib.util.find_spec("numba") is not None)
    True
    >>> kernels.resolve_backend("auto") == ("numba" if kernels.numba_available() else "numpy")
    True
    """
    return importlib.util.find_spec("numba") is not None


def resolve_backend(requested: str) -> str:
    """The residual implementation a requested backend stands for: 'numpy' or 'numba'.

    Parameters
    ----------
    requested : {'auto', 'numpy', 'numba'}
        A value of ``SolverSettings.residual`` (see :data:`BACKENDS`); 'auto'
        means numba if it is installed, else numpy.

    Returns
    -------
    str
        'numpy' or 'numba'.

    Raises
    ------
    ValueError
        If ``requested`` is not in :data:`BACKENDS`, or is 'numba' and numba is
        not installed.

    Examples
    --------
    >>> from osmofilm.solve import kernels
    >>> kernels.resolve_backend("numpy")
    'numpy'
    >>> kernels.resolve_backend("auto") in ("numpy", "numba")
    True
    >>> kernels.resolve_backend("fortran")
    Traceback (most recent call last):
        ...
    ValueError: residual must be one of ('auto', 'numpy', 'numba'), got 'fortran'
    """
    if requested not in BACKENDS:
        raise ValueError(f"residual must be one of {BACKENDS}, got {requested!r}")
    if requested == "auto":
        return "numba" if numba_available() else "numpy"
    if requested == "numba" and not numba_available():
        raise ValueError(
            "residual='numba' needs numba, which is not installed: "
            "pip install 'osmofilm[fast]' (or use residual='numpy')"
        )
    return requested


def residual_kernel(y, yp, res, layout, c, faces, nodes, work):
    """The residual of :class:`~osmofilm.solve.dae.FilmDAE` in one pass over the nodes.

    The Python source that numba compiles (:func:`compiled_residual` prepares the
    arguments and calls the compiled kernel).  It calls the terms of
    :mod:`osmofilm.model.terms` through the module globals ``_evaluation_point``, ...,
    which :func:`compiled_residual` sets to their compiled scalar versions.
    N is the number of nodes, NEQ = N nvar.

    Parameters
    ----------
    y, yp : ndarray, shape (NEQ,)
        State and its time derivative, laid out as in :mod:`osmofilm.solve.dae` (h,
        Psi, xi, e in units of h_a, p and m in gamma_h h_a / L^2; yp per T).
    res : ndarray, shape (NEQ,)
        Filled in place with the residual (rows as in :mod:`osmofilm.solve.dae`).
    layout : ndarray of int, shape (17,)
        :meth:`osmofilm.solve.layout.Layout.codes`: nvar; the positions of (h,
        Psi, xi, p, m, e) in a node's block; the rows of their equations; then
        0/1 flags track_exchange, growth (g != 0), radial, moving.
    c : ndarray, shape (N_CONSTANTS,)
        :func:`osmofilm.model.terms.constants`.
    faces, nodes : ndarray of shapes (3, N - 1) and (6, N)
        The geometry at time t (:meth:`FixedGeometry.packed
        <osmofilm.solve.geometry.FixedGeometry.packed>`,
        :meth:`MovingFrame.packed <osmofilm.solve.geometry.MovingFrame.packed>`):
        per face, shape (N - 1,),
        1/spacing (1/L), area/spacing and area
        (:data:`~osmofilm.solve.geometry.FACE_ROWS`); per node, shape (N,), 1/V of
        the current cells, V0/V, V/V0, the inverse volumes the fluxes are divided
        by, velocity w (L/T) and position x (L)
        (:data:`~osmofilm.solve.geometry.NODE_ROWS`).  V0/V, V/V0, w and x are
        read on a moving mesh only.
    work : ndarray, shape (7, N)
        Scratch space (overwritten).

    Examples
    --------
    The kernel is plain Python until numba compiles it.  Run with the numpy
    terms of :mod:`osmofilm.model.terms` in place of the compiled ones, it gives the
    numpy residual of :meth:`osmofilm.solve.dae.FilmDAE.residual`:

    >>> import types
    >>> from osmofilm.solve import kernels
    >>> from osmofilm.model import terms as model
    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> grid = osmofilm.uniform_grid(100.0, 1.0)
    >>> dae = FilmDAE(params, grid)
    >>> y, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params))
    >>> yp = np.random.default_rng(0).standard_normal(dae.size)
    >>> expected = np.empty(dae.size)
    >>> dae.residual(0.0, y, yp, expected)
    >>> terms = {f"_{name}": getattr(source, name)
    ...          for source, names in kernels.TERMS.items() for name in names}
    >>> kernel = types.FunctionType(kernels.residual_kernel.__code__, dict(vars(kernels), **terms))
    >>> layout = dae.layout.codes(growth=True, radial=False, moving=False)
    >>> res = np.empty(dae.size)
    >>> faces, nodes = dae.mesh_geometry.at(0.0).packed()
    >>> kernel(y, yp, res, layout, dae.constants, faces, nodes, np.empty((7, grid.size)))
    >>> bool(np.allclose(res, expected, rtol=1e-12, atol=1e-13 * np.abs(expected).max()))
    True
    """
    n = layout[L.CODE_NVAR]
    u, q = L.CODE_UNKNOWNS, L.CODE_EQUATIONS
    i_h, i_psi, i_xi, i_p, i_m, i_e = (
        layout[u],
        layout[u + 1],
        layout[u + 2],
        layout[u + 3],
        layout[u + 4],
        layout[u + 5],
    )
    r_h, r_psi, r_xi, r_p, r_m, r_e = (
        layout[q],
        layout[q + 1],
        layout[q + 2],
        layout[q + 3],
        layout[q + 4],
        layout[q + 5],
    )
    f = L.CODE_FLAGS
    track, growth, radial, moving = layout[f], layout[f + 1], layout[f + 2], layout[f + 3]
    inv_dx, face_weight, face_area = (
        faces[G.FACE_INVERSE_SPACING],
        faces[G.FACE_WEIGHT],
        faces[G.FACE_AREA],
    )
    inv_vol, to_node, to_cell = (
        nodes[G.NODE_INVERSE_VOLUME],
        nodes[G.NODE_TO_NODE],
        nodes[G.NODE_TO_CELL],
    )
    inv_ref, w, x = nodes[G.NODE_INVERSE_CONTENT], nodes[G.NODE_VELOCITY], nodes[G.NODE_POSITION]
    size = inv_vol.size
    h_node, phi_node = work[0], work[1]
    q_conv, q_cross, q_diff = work[2], work[3], work[4]
    disjoining, log_solvent = work[5], work[6]
    for i in range(size):
        b = i * n
        if moving:
            h, phi = _evaluation_point(y[b + i_h] * to_node[i], y[b + i_psi] * to_node[i], c)
        else:
            h, phi = _evaluation_point(y[b + i_h], y[b + i_psi], c)
        h_node[i] = h
        phi_node[i] = phi
        q_conv[i], q_cross[i], q_diff[i] = _mobilities(h, phi, c)
        disjoining[i] = _disjoining_slope(h)
        log_solvent[i] = math.log1p(-phi)
    # Sweep the nodes carrying the flux through the face on the left (zero at the
    # no-flux ends).
    left_h = left_psi = left_xi = left_surface = 0.0
    for i in range(size):
        b = i * n
        if i < size - 1:
            e = b + n
            inv = inv_dx[i]
            right_h, right_psi = _face_fluxes(
                q_conv[i],
                q_conv[i + 1],
                q_cross[i],
                q_cross[i + 1],
                q_diff[i],
                q_diff[i + 1],
                _face_difference(y[b + i_p], y[e + i_p], inv),
                _face_difference(y[b + i_m], y[e + i_m], inv),
            )
            if moving:
                w_face = _face_mean(w[i], w[i + 1])
                right_h += _mesh_flux(w_face, h_node[i], h_node[i + 1])
                right_psi += _mesh_flux(
                    w_face, phi_node[i] * h_node[i], phi_node[i + 1] * h_node[i + 1]
                )
            if radial:
                right_h *= face_area[i]
                right_psi *= face_area[i]
            weight = face_weight[i]
            right_xi = _face_difference(y[b + i_xi], y[e + i_xi], weight)
            right_surface = _face_difference(
                h_node[i] + y[b + i_xi], h_node[i + 1] + y[e + i_xi], weight
            )
        else:
            right_h = right_psi = right_xi = right_surface = 0.0
        h, phi = h_node[i], phi_node[i]
        p, m, xi = y[b + i_p], y[b + i_m], y[b + i_xi]
        j_o = _osmotic_flux(p, log_solvent[i], c)
        laplacian_xi = _cell_divergence(left_xi, right_xi, inv_vol[i])
        laplacian_surface = _cell_divergence(left_surface, right_surface, inv_vol[i])
        if moving:
            j_o_cell = j_o * to_cell[i]
            res[b + r_h] = _cell_divergence(left_h, right_h, inv_ref[i]) + yp[b + i_h] - j_o_cell
            value = _cell_divergence(left_psi, right_psi, inv_ref[i]) + yp[b + i_psi]
            if growth:
                value -= _growth_flux(h, phi, c) * to_cell[i]
            following = 0.0
            if 0 < i < size - 1:
                following = _node_following(
                    w[i], y[b - n + i_xi], y[b + n + i_xi], x[i - 1], x[i + 1]
                )
            res[b + r_xi] = (
                yp[b + i_xi] - following - _substrate_rate(disjoining[i], p, laplacian_xi, xi, c)
            )
        else:
            j_o_cell = j_o
            res[b + r_h] = _cell_divergence(left_h, right_h, inv_vol[i]) + yp[b + i_h] - j_o
            value = _cell_divergence(left_psi, right_psi, inv_vol[i]) + yp[b + i_psi]
            if growth:
                value -= _growth_flux(h, phi, c)
            res[b + r_xi] = yp[b + i_xi] - _substrate_rate(disjoining[i], p, laplacian_xi, xi, c)
        res[b + r_psi] = value
        res[b + r_p] = _pressure_residual(p, disjoining[i], laplacian_surface)
        res[b + r_m] = m - _biomass_potential(phi, log_solvent[i], c)
        if track:
            res[b + r_e] = yp[b + i_e] - j_o_cell
        left_h, left_psi, left_xi, left_surface = right_h, right_psi, right_xi, right_surface


def frame_kernel(centre, speed, mapping, radial, reference, inverse_reference, faces, nodes):
    """The moving mesh at one time, packed for :func:`residual_kernel`, in one pass.

    The nodes and node velocities of :class:`osmofilm.solve.mesh.BandMapping`
    (:meth:`~osmofilm.solve.mesh.BandMapping.nodes`,
    :meth:`~osmofilm.solve.mesh.BandMapping.node_shift`) and the cell geometry of
    :func:`osmofilm.model.grid.cell_geometry`, written as one loop over the
    nodes with the scalar functions of :mod:`osmofilm.solve.mesh`
    (:data:`MAPPING_TERMS`, compiled; the inverse count per node written out
    with each side's constants computed once); equal to the numpy path to
    round-off (the tests check it).  N is the number of nodes.

    Parameters
    ----------
    centre, speed : float
        Band centre c (units of L) and its speed c' (units of L/T).
    mapping : ndarray, shape (8,)
        :meth:`osmofilm.solve.mesh.BandMapping.codes`: length, fine spacing, band
        (units of L), growth - 1, behind spacing, max spacing (units of L), 1.0
        for stretching far fields (0.0 fixed), and the cells kept behind the
        centre (:meth:`~osmofilm.solve.mesh.BandMapping.behind_cells`).
    radial : bool
        Radial cells (annuli) instead of planar ones.
    reference, inverse_reference : ndarray, shape (N,)
        The start volumes V0 and 1/V0.
    faces, nodes : ndarray, shapes (4, N - 1) and (7, N)
        Filled in place: the rows :data:`~osmofilm.solve.geometry.FACE_ROWS` and then
        the spacing; :data:`~osmofilm.solve.geometry.NODE_ROWS` and then the
        volumes V.

    Returns
    -------
    float
        The far-field spacing ahead (units of L).

    Raises
    ------
    ValueError
        If stretching far fields cannot hold their cells (:func:`osmofilm.solve.mesh.far_spacing`).

    Examples
    --------
    Run as plain Python with the functions of :mod:`osmofilm.solve.mesh`, it gives
    the nodes of the mapping:

    >>> import types
    >>> from osmofilm.solve import kernels, mesh
    >>> terms = {f"_{name}": getattr(mesh, name) for name in kernels.MAPPING_TERMS}
    >>> kernel = types.FunctionType(kernels.frame_kernel.__code__, dict(vars(kernels), **terms))
    >>> mapping = mesh.BandMapping(length=300.0, fine_spacing=0.5, band=10.0, far_field="stretch")
    >>> cells = mapping.cells(60.0)
    >>> volumes = np.ones(cells + 1)
    >>> faces, nodes = np.empty((4, cells)), np.empty((7, cells + 1))
    >>> top = kernel(70.0, 0.01, mapping.codes(), False, volumes, volumes, faces, nodes)
    >>> bool(np.allclose(nodes[5], mapping.nodes(70.0, cells), rtol=0, atol=1e-12))
    True
    >>> bool(np.isclose(top, mapping.far_spacings(70.0, cells)[1]))
    True
    """
    length, fine, band, slope = mapping[0], mapping[1], mapping[2], mapping[3]
    behind, ahead, stretch = mapping[4], mapping[5], mapping[6] > 0.5
    kept = mapping[7]  # cells behind the centre of stretching far fields
    x, w = nodes[G.NODE_POSITION], nodes[G.NODE_VELOCITY]
    cells = x.size - 1
    span = length - centre
    if stretch:
        behind = _far_spacing(centre, kept, fine, band, slope, behind)
        ahead = _far_spacing(span, cells - kept, fine, band, slope, ahead)
    left = _side_count(centre, fine, band, slope, behind)
    right = _side_count(span, fine, band, slope, ahead)
    rho_left = _side_density(centre, fine, band, slope, behind)
    rho_right = _side_density(span, fine, band, slope, ahead)
    end_left = _side_plateau(centre, fine, band, slope, behind)
    end_right = _side_plateau(span, fine, band, slope, ahead)
    # The inverse of side_count and the density there, written out with each side's
    # constants computed once (side_inverse and side_density per node cost 3x more).
    fine_cells = band / fine
    graded_behind = (behind - fine) / slope if behind >= fine else 0.0
    graded_ahead = (ahead - fine) / slope if ahead >= fine else 0.0
    count_behind = math.log1p(slope * graded_behind / fine) / slope
    count_ahead = math.log1p(slope * graded_ahead / fine) / slope
    for i in range(cells + 1):
        fraction = i / cells  # as the numpy map: the nodes of a mesh at rest bit for bit
        if stretch:
            g = i - kept
        else:
            g = -left + fraction * (right + left)
        if g < 0:
            a, top, graded, graded_count, sign = -g, behind, graded_behind, count_behind, -1.0
            end, rho_end = end_left, rho_left
        else:
            a, top, graded, graded_count, sign = g, ahead, graded_ahead, count_ahead, 1.0
            end, rho_end = end_right, rho_right
        plateau = 0.0
        if top < fine:  # a uniform side
            d = a * top
            spacing = top
            plateau = d
        elif a <= fine_cells:
            d = a * fine
            spacing = fine
        else:
            rest = a - fine_cells
            if rest <= graded_count:
                grown = math.expm1(slope * rest)
                d = band + fine * grown / slope
                spacing = fine * (1.0 + grown)
            else:
                d = band + graded + (rest - graded_count) * top
                spacing = top
                plateau = d - band - graded
        x[i] = centre + sign * d
        if stretch:  # 1 - (P_i / P_end) rho_end / rho_i, rho = 1 / spacing
            shift = 1.0
            if plateau > 0 and end > 0:
                shift -= plateau / end * rho_end * spacing
        else:
            shift = 1.0 - (rho_left - fraction * (rho_left - rho_right)) * spacing
        w[i] = shift * speed
    x[0], x[cells] = 0.0, length
    w[0], w[cells] = 0.0, 0.0
    inv_dx, weight, area, dx = (
        faces[G.FACE_INVERSE_SPACING],
        faces[G.FACE_WEIGHT],
        faces[G.FACE_AREA],
        faces[3],
    )
    volume = nodes[6]
    for i in range(cells):
        dx[i] = x[i + 1] - x[i]
        inv_dx[i] = 1.0 / dx[i]
    if radial:
        inner = 0.0
        for i in range(cells + 1):
            outer = 0.5 * (x[i + 1] + x[i]) if i < cells else x[cells]
            volume[i] = math.pi * (outer**2 - inner**2)
            if i < cells:
                area[i] = 2.0 * math.pi * outer
                weight[i] = inv_dx[i] * area[i]
            inner = outer
    else:
        volume[0], volume[cells] = 0.5 * dx[0], 0.5 * dx[cells - 1]
        for i in range(1, cells):
            volume[i] = 0.5 * (dx[i] + dx[i - 1])
        for i in range(cells):
            area[i] = 1.0
            weight[i] = inv_dx[i]
    inv_vol, to_node, to_cell, inv_content = (
        nodes[G.NODE_INVERSE_VOLUME],
        nodes[G.NODE_TO_NODE],
        nodes[G.NODE_TO_CELL],
        nodes[G.NODE_INVERSE_CONTENT],
    )
    for i in range(cells + 1):
        inv_vol[i] = 1.0 / volume[i]
        to_node[i] = reference[i] * inv_vol[i]
        to_cell[i] = volume[i] * inverse_reference[i]
        inv_content[i] = inverse_reference[i]
    return ahead


def _source_hash() -> str:
    digest = hashlib.sha1()
    modules = list(TERMS) + [band_mesh]
    for path in [Path(__file__)] + [Path(module.__file__) for module in modules]:
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _cache_dir() -> str | None:
    """A writable folder for the compiled code, or None (compile without caching)."""
    base = os.environ.get("OSMOFILM_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "osmofilm",
    )
    folder = os.path.join(base, f"numba-{_source_hash()}")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return None
    return folder if os.access(folder, os.W_OK) else None


def _scalar_versions(module, names, jit):
    """{name: compiled function} for the functions ``names`` of ``module``, with numpy's
    ufuncs replaced by their scalar ``math`` / builtin equivalents: the same operations
    on one float, which numba compiles to plain calls (with numpy's ufuncs the node
    loop ran 2x slower).  The functions share one namespace, so a term calling another
    term calls its compiled version."""
    scalar = types.ModuleType("scalar_numpy")
    scalar.log, scalar.log1p, scalar.exp, scalar.expm1 = math.log, math.log1p, math.exp, math.expm1
    scalar.maximum, scalar.minimum = max, min
    namespace = dict(vars(module), np=scalar)
    for name in names:
        function = getattr(module, name)
        namespace[name] = jit(
            types.FunctionType(
                function.__code__,
                namespace,
                function.__name__,
                function.__defaults__,
                function.__closure__,
            )
        )
    return {name: namespace[name] for name in names}


def _njit_cached(function):
    """``numba.njit(function)`` cached in the hash-named folder (uncached if unwritable)."""
    import numba

    folder = _cache_dir()
    if folder is None:
        return numba.njit(cache=False)(function)
    # numba reads its cache folder when a function is decorated; point it at the
    # hash-named folder for this one decoration only.
    previous = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = folder
    try:
        return numba.njit(cache=True)(function)
    except RuntimeError:
        return numba.njit(cache=False)(function)
    finally:
        numba.config.CACHE_DIR = previous


def _build_kernel():
    import numba

    module = globals()
    jit = numba.njit(inline="always")
    for source, names in TERMS.items():
        for name, compiled in _scalar_versions(source, names, jit).items():
            module[f"_{name}"] = compiled
    return _njit_cached(residual_kernel)


def compiled_frame() -> Callable:
    """:func:`frame_kernel` compiled with numba (on first use; cached on disk).

    Returns
    -------
    callable
        The compiled ``frame_kernel(centre, speed, mapping, radial, reference,
        inverse_reference, faces, nodes) -> float``.

    Raises
    ------
    ValueError
        If numba is not installed.

    Examples
    --------
    >>> from osmofilm.solve import kernels, mesh
    >>> mapping = mesh.BandMapping(length=300.0, fine_spacing=0.5, band=10.0)
    >>> cells = mapping.cells()
    >>> faces, nodes = np.empty((4, cells)), np.empty((7, cells + 1))
    >>> if kernels.numba_available():
    ...     frame = kernels.compiled_frame()
    ...     _ = frame(60.0, 0.0, mapping.codes(), False, np.ones(cells + 1),
    ...               np.ones(cells + 1), faces, nodes)
    ...     print(bool(np.allclose(nodes[5], mapping.nodes(60.0, cells), atol=1e-12)))
    ... else:
    ...     print(True)
    True
    """
    global _frame
    resolve_backend("numba")
    if _frame is None:
        import numba

        module = globals()
        jit = numba.njit(inline="always")
        for name, compiled in _scalar_versions(band_mesh, MAPPING_TERMS, jit).items():
            module[f"_{name}"] = compiled
        _frame = _njit_cached(frame_kernel)
    return _frame


def compiled_residual(dae: FilmDAE) -> Callable[[float, np.ndarray, np.ndarray, np.ndarray], None]:
    """An IDA residual callback ``f(t, y, yp, res)`` for ``dae``, compiled with numba.

    The same equations as :meth:`osmofilm.solve.dae.FilmDAE.residual`, equal to
    round-off; the kernel is compiled on the first call in a process (or loaded
    from the on-disk cache, see the module docstring).  On a moving mesh the
    cell geometry is recomputed whenever t changes.

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        The DAE (fixed grid or moving mesh, planar or radial, with or without
        the exchange).

    Returns
    -------
    callable
        ``f(t, y, yp, res)`` with t (units of T) and y, yp, res of shape (NEQ,)
        (``dae.size``); fills ``res`` in place and returns None.

    Raises
    ------
    ValueError
        If numba is not installed.

    Examples
    --------
    >>> from osmofilm.solve import kernels
    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> grid = osmofilm.refined_grid(length=300.0)
    >>> dae = FilmDAE(params, grid)
    >>> y, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params))
    >>> yp = np.random.default_rng(1).standard_normal(dae.size)
    >>> expected, compiled = np.empty(dae.size), np.empty(dae.size)
    >>> dae.residual(0.0, y, yp, expected)
    >>> if kernels.numba_available():
    ...     residual = kernels.compiled_residual(dae)
    ... else:  # without numba, the numpy residual stands in
    ...     residual = dae.residual
    >>> residual(0.0, y, yp, compiled)
    >>> bool(np.allclose(compiled, expected, rtol=1e-12, atol=1e-13 * np.abs(expected).max()))
    True
    """
    global _kernel
    resolve_backend("numba")
    if _kernel is None:
        _kernel = _build_kernel()
    kernel = _kernel
    grid = dae.grid
    radial = grid.geometry != "planar"
    layout = dae.layout.codes(growth=dae.growth, radial=radial, moving=dae.moving)
    c = np.ascontiguousarray(dae.constants, dtype=float)
    work = np.empty((7, grid.size))
    frame_at = dae.mesh_geometry.at

    def residual(t, y, yp, res):
        faces, nodes = frame_at(t).packed()
        kernel(y, yp, res, layout, c, faces, nodes, work)

    return residual
