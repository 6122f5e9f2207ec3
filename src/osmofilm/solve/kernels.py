"""The DAE residual compiled with numba (optional: ``pip install 'osmofilm[fast]'``).

The kernel is generated per model (and per layout: with or without the exchange)
from the model's pointwise terms (:meth:`osmofilm.model.pointwise.Pointwise.scalar_code`):
Python source with one loop over the nodes for the terms of the fields alone
(mobilities, the combinations under the Laplacians) and one that sweeps the faces
and assembles every row, the terms written out as straight-line scalar code with
the positions of the layout as literal numbers (:func:`kernel_source`).  The loop
structure is that of :meth:`osmofilm.solve.dae.FilmDAE.residual`, so the two
residuals agree to round-off (the tests check it).  The numpy residual is a chain
of about 45 array operations on ~800-element arrays, so its cost is mostly per-call
overhead; the loop costs about a third of that, most of it the logarithms and
exponentials per node.

numba is imported only when a compiled residual is first asked for, so that
``import osmofilm`` stays light.  The generated source is a file in the cache
folder of :mod:`osmofilm.model.pointwise`, named after a hash of the model's
source and of this module, and numba caches its machine code beside it: it
compiles once per installation and model version.  The moving mesh's frame has a
compiled kernel of its own (:func:`frame_kernel`), independent of the model.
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

from ..model.pointwise import load_source, pointwise, source_key, write_generated
from . import mesh as band_mesh
from . import packing as G
from .layout import EXCHANGE, Layout

__all__ = [
    "numba_available",
    "compiled_residual",
    "compiled_frame",
    "resolve_backend",
    "kernel_source",
    "python_kernel",
    "BACKENDS",
]

#: Accepted values of ``SolverSettings.residual``.
BACKENDS = ("auto", "numpy", "numba")

_kernels: dict = {}  # the compiled kernels by (model, track_exchange), built on first use
#: This module's source as imported (the kernel's cache key; see osmofilm.model.pointwise).
_OWN_SOURCE = Path(__file__).read_text()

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


def kernel_source(model: str = "paper", track_exchange: bool = False) -> str:
    """The Python source of the residual kernel of ``model``, for numba to compile.

    The generated function is ``residual_kernel(y, yp, res, c, flags, faces, nodes,
    work)`` (N nodes, NEQ = N nvar):

    - ``y, yp, res``: shape (NEQ,), the state, its time derivative and the residual
      (filled in place), laid out as :class:`osmofilm.solve.layout.Layout`;
    - ``c``: the parameters of ``FilmDAE.constants``;
    - ``flags``: int64, 1/0 for radial, moving, then one per source with a switch
      (in the model's order): whether it is on;
    - ``faces, nodes``: shapes (3, N - 1) and (6, N), the geometry at time t
      (:data:`osmofilm.solve.packing.FACE_ROWS`, :data:`~osmofilm.solve.packing.NODE_ROWS`);
    - ``work``: scratch, shape (rows, N), rows = fields + node terms.

    Parameters
    ----------
    model : str
        A registered model.
    track_exchange : bool
        Whether the layout carries the exchange unknown.

    Returns
    -------
    str
        The module source (it imports only ``math``).

    Examples
    --------
    >>> from osmofilm.solve.kernels import kernel_source
    >>> source = kernel_source("paper")
    >>> "def residual_kernel(y, yp, res, c, flags, faces, nodes, work):" in source
    True
    >>> "math.expm1" in source  # the growth term, computed only when switched on
    True
    """
    pw = pointwise(model)
    layout = Layout(3, track_exchange, model)
    n = layout.nvar
    index, row = layout.index, layout.row
    fields = pw.fields
    args = pw.arguments("node")
    node_keys = list(pw.node_terms)
    sources = pw.sources
    switched = [s for s in sources if s.switch]
    lines = [
        f'"""Generated by osmofilm.solve.kernels for the model {pw.name!r} '
        f'(track_exchange={bool(track_exchange)}): do not edit."""',
        "",
        "import math",
        "",
        "",
        "def residual_kernel(y, yp, res, c, flags, faces, nodes, work):",
        "    inv_dx, face_weight, face_area = faces[0], faces[1], faces[2]",
        "    inv_vol, to_node, to_cell = nodes[0], nodes[1], nodes[2]",
        "    inv_ref, w, x = nodes[3], nodes[4], nodes[5]",
        "    radial, moving = flags[0], flags[1]",
    ]
    for j, source in enumerate(switched):
        lines.append(f"    on_{source.name} = flags[{2 + j}]")
    lines.append("    size = inv_vol.size")
    # work rows: the evaluation arguments, then the node terms
    slot = {name: k for k, name in enumerate(args + node_keys)}
    prologue_a, body_a, results_a = pw.scalar_code(node_keys, "node", "        ", "a")
    row_keys = [k for k in pw.row_terms if not _switched(k, switched)]
    prologue_b, body_b, results_b = pw.scalar_code(row_keys, "row", "        ", "b")
    switched_code = {
        s.name: pw.scalar_code([f"source:{s.name}"], "row", "            ", f"s{j}")
        for j, s in enumerate(switched)
    }
    constants = _unique(
        [line.strip() for line in prologue_a + prologue_b]
        + [line.strip() for code in switched_code.values() for line in code[0]]
    )
    lines += [f"    {line}" for line in constants]
    # -- pass 1: the node terms ---------------------------------------------------
    lines += ["    for i in range(size):", f"        b = i * {n}"]
    for name in fields:
        kind = pw._field[name].kind
        value = f"y[b + {index[name]}]"
        if kind == "conserved":
            lines.append(f"        v_{name} = {value} * to_node[i] if moving else {value}")
        else:
            lines.append(f"        v_{name} = {value}")
    for name in fields:
        f = pw._field[name]
        if f.floor is not None:
            lines.append(f"        v_{name} = max(v_{name}, {f.floor!r})")
    for name in fields:
        f = pw._field[name]
        if f.fraction_of:
            lines.append(
                f"        {name}_fraction = min(max(v_{name} / v_{f.fraction_of}, {f.eps!r}), "
                f"{1.0 - f.eps!r})"
            )
        else:
            lines.append(f"        {name} = v_{name}")
    lines += [line for line in body_a]
    for a in args:
        lines.append(f"        work[{slot[a]}, i] = {a}")
    for key, result in zip(node_keys, results_a):
        lines.append(f"        work[{slot[key]}, i] = {result}")
    # -- pass 2: faces and rows ---------------------------------------------------
    conserved = pw.conserved
    mobility = {
        u: [(key, key.split(":")[2]) for key in node_keys if key.startswith(f"Q:{u}:")]
        for u in conserved
    }
    grads = range(len(pw.gradients))
    variable = [g.index for g in pw.gradients if g.variable]
    carried = (
        [f"left_{u}" for u in conserved]
        + [f"left_s{k}" for k in grads]
        + [f"left_q{k}" for k in variable]
    )
    if carried:
        lines.append("    " + " = ".join(carried) + " = 0.0")
    lines += [
        "    for i in range(size):",
        f"        b = i * {n}",
        "        if i < size - 1:",
        f"            e = b + {n}",
        "            inv = inv_dx[i]",
    ]
    for u in conserved:
        terms = [
            f"(work[{slot[key]}, i] + work[{slot[key]}, i + 1]) "
            f"* ((y[e + {index[b]}] - y[b + {index[b]}]) * inv)"
            for key, b in mobility[u]
        ]
        lines.append(f"            right_{u} = -0.5 * ({' + '.join(terms) or '0.0'})")
        lines += [
            "            if moving:",
            f"                right_{u} += -0.5 * (0.5 * (w[i] + w[i + 1])) * "
            f"(work[{slot[f'value:{u}']}, i] + work[{slot[f'value:{u}']}, i + 1])",
            "            if radial:",
            f"                right_{u} *= face_area[i]",
        ]
    for k in grads:
        s_row = slot[f"s:{k}"]
        if k in variable:  # div(a grad s) with a at the face the mean, and |grad s|^2
            a_row = slot[f"a:{k}"]
            lines += [
                f"            step_s{k} = work[{s_row}, i + 1] - work[{s_row}, i]",
                f"            right_s{k} = 0.5 * (work[{a_row}, i] + work[{a_row}, i + 1]) "
                f"* step_s{k} * face_weight[i]",
                f"            right_q{k} = 0.5 * face_weight[i] * step_s{k} * step_s{k}",
            ]
        else:
            lines.append(
                f"            right_s{k} = (work[{s_row}, i + 1] - work[{s_row}, i]) "
                "* face_weight[i]"
            )
    rights = (
        [f"right_{u}" for u in conserved]
        + [f"right_s{k}" for k in grads]
        + [f"right_q{k}" for k in variable]
    )
    if rights:
        lines += ["        else:", "            " + " = ".join(rights) + " = 0.0"]
    for a in args:
        lines.append(f"        {a} = work[{slot[a]}, i]")
    for b in pw.potentials:
        lines.append(f"        {b} = y[b + {index[b]}]")
    for k in grads:
        lines.append(f"        div_{k} = (right_s{k} - left_s{k}) * inv_vol[i]")
    for k in variable:
        lines.append(f"        sq_{k} = (right_q{k} + left_q{k}) * inv_vol[i]")
    lines += body_b
    result = dict(zip(row_keys, results_b))
    for key, value in result.items():
        lines.append(f"        {_local(key)} = {value}")
    for s_ in switched:
        pro, body, res_ = switched_code[s_.name]
        lines += [f"        {_local('source:' + s_.name)} = 0.0", f"        if on_{s_.name}:"]
        lines += body
        lines.append(f"            {_local('source:' + s_.name)} = {res_[0]}")
    lines.append("        cell = to_cell[i] if moving else 1.0")
    for u in conserved:
        gain = " + ".join(_local(f"source:{s_.name}") for s_ in sources if s_.field == u)
        lines += [
            "        volume = inv_ref[i] if moving else inv_vol[i]",
            f"        res[b + {row[u]}] = (right_{u} - left_{u}) * volume + yp[b + {index[u]}]"
            + (f" - ({gain}) * cell" if gain else ""),
        ]
    for r in pw.relaxing:
        lines += [
            "        following = 0.0",
            "        if moving and 0 < i < size - 1:",
            f"            following = w[i] * ((y[b + {n + index[r]}] - y[b - {n - index[r]}]) "
            "/ (x[i + 1] - x[i - 1]))",
            f"        res[b + {row[r]}] = yp[b + {index[r]}] - following - {_local('rate:' + r)}",
        ]
    for b in pw.potentials:
        lines.append(f"        res[b + {row[b]}] = {_local('potential:' + b)}")
    if track_exchange:
        tracked = next(s_ for s_ in sources if s_.tracked)
        lines.append(
            f"        res[b + {row[EXCHANGE]}] = yp[b + {index[EXCHANGE]}] - "
            f"{_local('source:' + tracked.name)} * cell"
        )
    if carried:
        lines.append("        " + ", ".join(carried) + " = " + ", ".join(rights))
    return "\n".join(lines) + "\n"


def _switched(key, switched):
    return any(key == f"source:{s.name}" for s in switched)


def _local(key):
    """The kernel's local name of a row term (``source:growth`` -> ``r_source_growth``)."""
    return "r_" + key.replace(":", "_")


def _unique(lines):
    seen, out = set(), []
    for line in lines:
        if line not in seen:
            seen.add(line)
            out.append(line)
    return out


def _kernel_file(model: str, track_exchange: bool):
    key = source_key(model, _OWN_SOURCE)
    safe = model.replace("-", "_")
    name = f"kernel_{safe}_{int(bool(track_exchange))}_{key}"
    path = write_generated(f"{name}.py", lambda: kernel_source(model, track_exchange))
    return name, path


def python_kernel(model: str = "paper", track_exchange: bool = False) -> Callable:
    """The generated residual kernel of ``model`` as plain Python (not compiled): slow, for
    checks (see :func:`kernel_source`).

    Examples
    --------
    Run as plain Python, the generated kernel gives the numpy residual of
    :meth:`osmofilm.solve.dae.FilmDAE.residual`:

    >>> from osmofilm.solve import kernels
    >>> from osmofilm.solve.dae import FilmDAE
    >>> params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
    >>> grid = osmofilm.uniform_grid(100.0, 1.0)
    >>> dae = FilmDAE(params, grid)
    >>> y, _ = dae.consistent_initial(osmofilm.parabolic_drop(grid, params))
    >>> yp = np.random.default_rng(0).standard_normal(dae.size)
    >>> expected, res = np.empty(dae.size), np.empty(dae.size)
    >>> dae.residual(0.0, y, yp, expected)
    >>> kernel = kernels.python_kernel("paper")
    >>> faces, nodes = dae.mesh_geometry.at(0.0).packed()
    >>> flags, work = kernels.flags_of(dae), kernels.work_of(dae)
    >>> kernel(y, yp, res, dae.constants, flags, faces, nodes, work)
    >>> bool(np.allclose(res, expected, rtol=1e-12, atol=1e-13 * np.abs(expected).max()))
    True
    """
    name, path = _kernel_file(model, track_exchange)
    return load_source(f"osmofilm_generated_{name}", path).residual_kernel


def flags_of(dae) -> np.ndarray:
    """The ``flags`` argument of the generated kernel for ``dae`` (see :func:`kernel_source`):
    int64, radial, moving, then one per switched source.

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> from osmofilm.solve.kernels import flags_of
    >>> grid = osmofilm.uniform_grid(10.0, 1.0)
    >>> flags_of(FilmDAE(osmofilm.Parameters(growth_rate=0.0), grid)).tolist()
    [0, 0, 0]
    >>> flags_of(FilmDAE(osmofilm.Parameters(growth_rate=1e-6), grid)).tolist()
    [0, 0, 1]
    """
    radial = dae.grid.geometry != "planar"
    switched = [s[0] for s in dae.terms.SOURCES if s[2]]
    return np.array(
        [int(radial), int(dae.moving)] + [int(dae.active[s]) for s in switched], dtype=np.int64
    )


def work_of(dae) -> np.ndarray:
    """Scratch space for the generated kernel of ``dae``: shape (fields + node terms, N).

    Examples
    --------
    >>> from osmofilm.solve.dae import FilmDAE
    >>> from osmofilm.solve.kernels import work_of
    >>> work_of(FilmDAE(osmofilm.Parameters(), osmofilm.uniform_grid(10.0, 1.0))).shape
    (10, 11)
    """
    return np.empty((len(dae.terms.FIELDS) + len(dae.terms.NODE_TERMS), dae.grid.size))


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
        Filled in place: the rows :data:`~osmofilm.solve.packing.FACE_ROWS` and then
        the spacing; :data:`~osmofilm.solve.packing.NODE_ROWS` and then the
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
    for path in (Path(__file__), Path(band_mesh.__file__)):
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


def _compiled_kernel(model: str, track_exchange: bool) -> Callable:
    key = (model, bool(track_exchange))
    if key not in _kernels:
        import numba

        name, path = _kernel_file(model, track_exchange)
        module = load_source(f"osmofilm_generated_{name}", path)
        try:
            _kernels[key] = numba.njit(cache=True)(module.residual_kernel)
        except RuntimeError:  # an unwritable cache: compile in memory
            _kernels[key] = numba.njit(cache=False)(module.residual_kernel)
    return _kernels[key]


def compiled_residual(dae) -> Callable[[float, np.ndarray, np.ndarray, np.ndarray], None]:
    """An IDA residual callback ``f(t, y, yp, res)`` for ``dae``, compiled with numba.

    The same equations as :meth:`osmofilm.solve.dae.FilmDAE.residual`, equal to
    round-off; the kernel of the DAE's model is generated (:func:`kernel_source`)
    and compiled on the first call in a process (or loaded from the on-disk
    cache, see the module docstring).  On a moving mesh the cell geometry is
    recomputed whenever t changes.

    Parameters
    ----------
    dae : osmofilm.solve.dae.FilmDAE
        The DAE (any model; fixed grid or moving mesh, planar or radial, with or
        without the exchange).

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
    resolve_backend("numba")
    kernel = _compiled_kernel(dae.model, dae.track_exchange)
    c = np.ascontiguousarray(dae.constants, dtype=float)
    flags = flags_of(dae)
    work = work_of(dae)
    frame_at = dae.mesh_geometry.at

    def residual(t, y, yp, res):
        faces, nodes = frame_at(t).packed()
        kernel(y, yp, res, c, flags, faces, nodes, work)

    return residual
