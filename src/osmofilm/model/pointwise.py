"""The pointwise terms of a model and their derivatives, generated from its specification.

:class:`Pointwise` reads a :class:`~osmofilm.model.spec.ModelSpec` and derives, with
sympy, everything the discretisation evaluates at one node:

- *node terms* (stage A, from the fields alone): the mobilities Q[u, b], the values
  of the square-gradient combinations s_k and the fields' values at the node;
- *row terms* (stage B, from the fields, the potentials and the node values D_k
  of the discrete operators ``div(a_k grad s_k)``): the residual of each
  potential, ``pi_b - delta E_b / delta u_b``; the rate of each relaxing field,
  ``-K delta F / delta u`` with ``div(a grad s)`` replaced by the potential that
  holds it, so that the rate stays local in the fields and potentials (a narrow
  band); and each source, with ``delta F / delta u`` written as the potential plus
  the local variations of the other energy terms;
- the derivatives of all of these with respect to the unknowns (the fields as
  stored, the potentials, the D_k), by symbolic differentiation.

From these it writes Python source: a numpy module whose functions take and return
node arrays (:func:`numpy_module`), and straight-line scalar code for the compiled
kernel of :mod:`osmofilm.solve.kernels` (:meth:`Pointwise.scalar_code`).  Fields
with a fraction (``Field.fraction_of``) are evaluated through the fraction itself
(phi = Psi / h, clipped), and their derivatives taken by the chain rule, so that
logarithms of phi and 1 - phi stay accurate.  Sub-expressions of the parameters
alone are computed once per call, and ``log(1 + x)``, ``exp(x) - 1`` are written
as ``log1p``, ``expm1``.

Generated modules are cached on disk under a hash of the model's source and of
this module (:func:`numpy_module`), so sympy runs once per model version.

Units: those of the specification (:mod:`osmofilm.model.spec`).
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib.util
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .spec import ModelSpec, SquareGradient, builder_source, get_model, property_names

__all__ = [
    "Pointwise",
    "GradientTerm",
    "pointwise",
    "numpy_module",
    "first_unphysical",
    "evaluation_arguments",
    "cache_dir",
]


def cache_dir() -> Path | None:
    """The folder for generated code (``$OSMOFILM_CACHE_DIR`` or ``~/.cache/osmofilm``, then
    ``generated``), or None if it cannot be written.

    Examples
    --------
    >>> from osmofilm.model.pointwise import cache_dir
    >>> folder = cache_dir()
    >>> folder is None or folder.name == "generated"
    True
    """
    base = os.environ.get("OSMOFILM_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "osmofilm",
    )
    folder = Path(base) / "generated"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return folder if os.access(folder, os.W_OK) else None


@dataclass(frozen=True)
class GradientTerm:
    """A square-gradient energy term ``a |grad s|^2 / 2`` as the discretisation sees it.

    Attributes
    ----------
    index : int
        k, its position.  The symbol ``div_k`` is the node value of div(grad s) when a
        is a constant (the variation then holds ``-a div_k``) and of div(a grad s), with
        a at the faces the mean of its node values, when a depends on the fields; then
        ``sq_k`` is the node value of ``|grad s|^2`` (each adjacent face's square weighted by
        the face's share of the node's volume), which the variation holds as
        ``(da/du) sq_k / 2``: both are the exact variations of the discrete energy of
        :func:`osmofilm.model.physics.model_free_energy`.
    coefficient : sympy expression
        a, of the parameters and (``variable``) the fields.
    combination : sympy expression
        s, linear in the fields.
    weights : dict of str to sympy expression
        ds / d(field) by field name (parameters only).
    variable : bool
        Whether a depends on the fields (e.g. the surface tension of a film with
        surfactant, :mod:`osmofilm.model.variants.surfactant`).

    Examples
    --------
    >>> from osmofilm.model.pointwise import pointwise
    >>> [(str(g.combination), sorted(g.weights)) for g in pointwise("paper").gradients]
    [('h + xi', ['h', 'xi']), ('xi', ['xi'])]
    """

    index: int
    coefficient: object
    combination: object
    weights: dict
    variable: bool = False


class Pointwise:
    """The node terms of a model and their derivatives (see the module docstring).

    Parameters
    ----------
    spec : ModelSpec or str
        The model, or its registered name.

    Attributes
    ----------
    spec : ModelSpec
    name : str
        ``spec.name``.
    fields, conserved, relaxing, potentials : tuple of str
        The names (the conserved and relaxing fields in the order of ``spec.fields``).
    variables : tuple of str
        The unknowns a row may depend on, by name: fields then potentials.
    gradients : tuple of GradientTerm
    parameters : tuple of str
        The parameters the terms use, in the order of :meth:`constants`.
    node_terms : dict of str to expression
        Stage A: ``Q:<field>:<potential>``, ``s:<k>``, ``a:<k>`` (a field-dependent
        square-gradient coefficient) and ``value:<field>``.
    row_terms : dict of str to expression
        Stage B: ``potential:<name>``, ``rate:<relaxing field>``, ``source:<name>``.
    node_derivatives, row_derivatives : dict of (str, str) to expression
        Nonzero derivatives of the stage A and B terms with respect to the
        unknowns (field names, potential names, ``div_<k>``, ``sq_<k>``).
    sources : tuple of Source
        Of the specification.
    intermediates : dict of sympy.Symbol to expression
        Each energy term's local variation with respect to each field
        (``e_<term>_<field>``) and their derivatives (``d_e_<term>_<field>_<unknown>``),
        computed by themselves before they enter a sum.

    Examples
    --------
    >>> import sympy
    >>> from osmofilm.model.pointwise import Pointwise
    >>> terms = Pointwise("paper")
    >>> terms.row_terms["potential:pressure"]
    div_0 - e_wetting_h + pressure
    >>> terms.intermediates[sympy.Symbol("e_wetting_h", real=True)]
    h**(-3) - 1/h**6
    >>> terms.row_derivatives[("potential:pressure", "h")]
    -d_e_wetting_h_h
    """

    def __init__(self, spec: ModelSpec | str):
        import sympy as sp

        spec = get_model(spec)
        self.spec, self.name = spec, spec.name
        sym = spec.symbols
        self.fields = tuple(f.name for f in spec.fields)
        self.conserved = tuple(f.name for f in spec.conserved)
        self.relaxing = tuple(f.name for f in spec.relaxing)
        self.potentials = tuple(p.name for p in spec.potentials)
        self.variables = self.fields + self.potentials
        self.sources = tuple(spec.sources)
        self._field = {f.name: f for f in spec.fields}
        # Evaluation symbols: a fraction field u of v is written through phi_u = u / v.
        self.fraction = {
            f.name: sp.Symbol(f"{f.name}_fraction", positive=True)
            for f in spec.fields
            if f.fraction_of
        }
        to_eval = {
            sym[u]: self.fraction[u] * sym[self._field[u].fraction_of] for u in self.fraction
        }
        self._to_eval = to_eval
        pot = {p.name: sp.Symbol(p.name, real=True) for p in spec.potentials}
        self._pot = pot

        def ev(expr):
            return sp.sympify(expr).subs(to_eval)

        # -- energy: local parts by term, square-gradient terms ----------------------
        grads, local = [], {}
        term_grads = {}
        for name, value in spec.energy.items():
            pieces = value if isinstance(value, tuple) else (value,)
            local[name] = sp.Integer(0)
            term_grads[name] = []
            for piece in pieces:
                if isinstance(piece, SquareGradient):
                    k = len(grads)
                    comb = sp.sympify(piece.combination)
                    coef = sp.sympify(piece.coefficient)
                    variable = bool(coef.free_symbols & {sym[u] for u in self.fields})
                    weights = {}
                    for u in self.fields:
                        w = sp.diff(comb, sym[u])
                        if w.free_symbols & {sym[v] for v in self.fields}:
                            raise ValueError(f"energy term {name!r}: {comb} is not linear")
                        if w != 0:
                            weights[u] = w
                    grads.append(GradientTerm(k, coef, comb, weights, variable))
                    term_grads[name].append(k)
                else:
                    local[name] += sp.sympify(piece)
        self.gradients = tuple(grads)
        #: The local energy density of each term (in the evaluation variables).
        self.energy_density = {
            name: sp.sympify(value).subs(to_eval) for name, value in local.items() if value != 0
        }
        self._div = [sp.Symbol(f"div_{g.index}", real=True) for g in grads]
        self._sq = {g.index: sp.Symbol(f"sq_{g.index}", real=True) for g in grads if g.variable}

        def partial(expr, u):
            """d expr / d u at fixed other unknowns, expr in evaluation symbols."""
            expr = ev(expr)
            if u in self.fraction:  # d/du = (1/v) d/dphi
                v = sym[self._field[u].fraction_of]
                return sp.diff(expr, self.fraction[u]) / v
            out = sp.diff(expr, sym[u])
            for w, phi in self.fraction.items():
                if self._field[w].fraction_of == u:  # phi = w / u: d/du|w = d/du|phi - phi/u d/dphi
                    out -= phi / sym[u] * sp.diff(expr, phi)
            return out

        self._partial = partial

        # Each energy term's local variation is computed by itself, as an intermediate
        # (e.g. f_w'(h) = 1/h^3 - 1/h^6, small where both terms are ~1), before it is
        # added to anything: the order of a flattened sum would lose those digits.
        self.intermediates: dict = {}

        def intermediate(name, value):
            symbol = sp.Symbol(name, real=True)
            if symbol not in self.intermediates:
                self.intermediates[symbol] = value
            return symbol

        def variation(terms, u):
            out = sp.Integer(0)
            for t in terms:
                value = partial(local[t], u)
                if value.has(sp.log):  # e.g. the mixing energy's: ln(1 - phi) / Wm
                    value = sp.simplify(value)
                if value != 0:
                    out += intermediate(f"e_{t}_{u}", value)
            for t in terms:
                for k in term_grads[t]:
                    g = grads[k]
                    w = g.weights.get(u, 0)
                    if w != 0:
                        out += -w * (1 if g.variable else g.coefficient) * self._div[k]
                    if g.variable:
                        da = partial(g.coefficient, u)
                        if da != 0:
                            out += da / 2 * self._sq[k]
            return out

        # -- stage B ---------------------------------------------------------------
        rows = {}
        full = {}
        solved = {}  # div_k -> its value from a potential's residual
        for p in spec.potentials:
            var = variation(p.energy, p.field)
            rows[f"potential:{p.name}"] = pot[p.name] - var
            others = [t for t in spec.energy if t not in p.energy]
            rest = variation(others, p.field)
            if rest.free_symbols & set(self._div):
                raise ValueError(
                    f"potential {p.name!r}: the energy terms outside it vary non-locally "
                    f"with {p.field!r}"
                )
            full[p.field] = pot[p.name] + rest
            divs = [d for d in self._div if rows[f"potential:{p.name}"].has(d)]
            if len(divs) == 1:
                (d,) = divs
                solution = sp.solve(rows[f"potential:{p.name}"], d)
                if len(solution) == 1:
                    solved.setdefault(d, solution[0])
        for u, k_rate in spec.relaxation.items():
            var = variation(tuple(spec.energy), u).subs(solved)
            rows[f"rate:{u}"] = sp.expand(-ev(k_rate) * var)
        deltas = {sym[f"delta_{u}"]: value for u, value in full.items()}
        for source in spec.sources:
            rate = ev(sp.sympify(source.rate).subs(deltas))
            rows[f"source:{source.name}"] = sp.simplify(rate) if rate.has(sp.log) else rate
        # -- stage A ---------------------------------------------------------------
        nodes = {}
        for (u, b), q in spec.mobility.items():
            nodes[f"Q:{u}:{b}"] = ev(q)
        for g in grads:
            nodes[f"s:{g.index}"] = ev(g.combination)
            if g.variable:
                nodes[f"a:{g.index}"] = ev(g.coefficient)
        for u in self.conserved:
            nodes[f"value:{u}"] = ev(sym[u])
        self.node_terms = nodes
        self.row_terms = rows
        # -- derivatives ------------------------------------------------------------
        unknowns = list(self.fields)

        def total_partial(expr, u):
            """d expr / du through the intermediates (each derivative its own intermediate)."""
            d = sp.simplify(partial(expr, u)) if expr.has(sp.log) else partial(expr, u)
            for symbol, value in list(self.intermediates.items()):
                if symbol.name.startswith("d_") or not expr.has(symbol):
                    continue
                dvalue = partial(value, u)
                if dvalue.has(sp.log):
                    dvalue = sp.simplify(dvalue)
                if dvalue != 0:
                    d += sp.diff(expr, symbol) * intermediate(f"d_{symbol.name}_{u}", dvalue)
            return d

        def derivatives(terms, extra):
            out = {}
            for name, expr in terms.items():
                for u in unknowns:
                    d = total_partial(expr, u)
                    if d != 0:
                        out[(name, u)] = d
                for symbol_name, symbol in extra:
                    d = sp.diff(expr, symbol)
                    if d != 0:
                        out[(name, symbol_name)] = d
            return out

        self.node_derivatives = derivatives(nodes, [])
        self.row_derivatives = derivatives(
            rows,
            [(b, pot[b]) for b in self.potentials]
            + [(str(d), d) for d in self._div]
            + [(str(q), q) for q in self._sq.values()],
        )
        used = set()
        for expr in (
            list(nodes.values())
            + list(rows.values())
            + list(self.intermediates.values())
            + list(self.energy_density.values())
            + [g.coefficient for g in grads]
        ):
            used |= {str(s) for s in expr.free_symbols}
        for expr in list(self.node_derivatives.values()) + list(self.row_derivatives.values()):
            used |= {str(s) for s in sp.sympify(expr).free_symbols}
        names = [f.name for f in dataclasses.fields(spec.parameters)]
        names += property_names(spec.parameters)
        self.parameters = tuple(n for n in names if n in used)

    # -- couplings ------------------------------------------------------------------
    def dependencies(self, term: str) -> set[str]:
        """The unknowns (field, potential or ``div_<k>`` names) a stage A or B term depends on."""
        out = set()
        for name, var in list(self.node_derivatives) + list(self.row_derivatives):
            if name == term:
                out.add(var)
        return out

    # -- code -------------------------------------------------------------------------
    def arguments(self, stage: str) -> list[str]:
        """The argument names of a stage's generated functions (after ``c``)."""
        if stage == "constants":
            return []
        evals = []
        for u in self.fields:
            evals.append(f"{u}_fraction" if u in self.fraction else u)
        if stage == "node":
            return evals
        return (
            evals
            + list(self.potentials)
            + [f"div_{g.index}" for g in self.gradients]
            + [f"sq_{g.index}" for g in self.gradients if g.variable]
        )

    def _lines(self, outputs, printer, constants, indent="    ", prefix=""):
        """cse'd straight-line code of ``outputs`` (list of expressions): (prologue, body,
        results) with the parameters read from ``c`` and parameter-only parts hoisted
        into the prologue."""
        import sympy as sp
        from sympy.codegen.rewriting import expm1_opt, log1p_opt, optimize

        params = {sp.Symbol(n, positive=True): sp.Symbol(f"c_{n}") for n in self.parameters}
        constant = set(params.values())
        hoisted = {}

        def prepared(e):
            e = optimize(sp.sympify(e), [log1p_opt, expm1_opt]).xreplace(params)
            return _hoist(e, constant, hoisted, f"{prefix}k")

        exprs = [prepared(e) for e in outputs]
        # The intermediates the outputs use, computed first (each by itself).
        needed = [s for s in self.intermediates if any(e.has(s) for e in exprs)]
        first = [prepared(self.intermediates[s]) for s in needed]
        steps = []
        if first:
            done, values = sp.cse(first, symbols=sp.numbered_symbols(f"{prefix}u"))
            steps += done + list(zip(needed, values))
        replacements, reduced = sp.cse(exprs, symbols=sp.numbered_symbols(f"{prefix}t"))
        steps += replacements
        prologue = [f"{indent}c_{n} = c[{constants.index(n)}]" for n in self.parameters]
        prologue += [f"{indent}{k} = {printer.doprint(v)}" for v, k in hoisted.items()]
        constant |= set(hoisted.values())
        body = []
        for symbol, value in steps:
            line = f"{indent}{symbol} = {printer.doprint(value)}"
            if value.free_symbols <= constant:
                constant.add(symbol)
                prologue.append(line)
            else:
                body.append(line)
        results = [printer.doprint(e) for e in reduced]
        return prologue, body, results

    def scalar_code(self, outputs: list[str], stage: str, indent: str, prefix: str = ""):
        """(prologue, body, results) of scalar code for the kernel (math functions).

        Parameters
        ----------
        outputs : list of str
            Keys of :attr:`node_terms`/:attr:`row_terms` (or of the derivative dicts as
            ``"d:<term>:<var>"``).
        stage : {'node', 'row'}
        indent : str
        prefix : str
            Put before the names of the temporaries (``<prefix>t0``, ``<prefix>k0``),
            so that several blocks share one function.
        """
        printer = _printer("math")
        return self._lines(
            [self._term(o, stage) for o in outputs],
            printer,
            list(self.parameters),
            indent,
            prefix,
        )

    def _term(self, key, stage):
        if key.startswith("d:"):
            _, term, var = key.split(":", 2)
            table = self.node_derivatives if stage == "node" else self.row_derivatives
            return table.get((term, var), 0)
        return (self.node_terms if stage == "node" else self.row_terms)[key]

    def numpy_source(self) -> str:
        """Source of a module with the functions ``node_terms``, ``row_terms``,
        ``node_derivatives`` and ``row_derivatives`` (each ``f(*arguments, c)`` returning a
        tuple in the order of :attr:`node_terms`, :attr:`row_terms` and the derivative
        dicts' keys; derivatives that are constants come back as floats), and
        ``energy_density`` (the local density of each term of ``ENERGY_TERMS``),
        ``variation_terms`` (the intermediates ``VARIATIONS``) and
        ``gradient_coefficients(c)`` (a_k of each square-gradient term; NaN for those of
        ``VARIABLE_GRADIENTS``, whose node values are the node terms ``a:<k>``)."""
        import sympy as sp

        printer = _printer("numpy")
        blocks = [
            '"""Generated by osmofilm.model.pointwise for the model '
            f'{self.name!r}: do not edit."""',
            "import numpy",
            "import math",
            f"MODEL = {self.name!r}",
            f"PARAMETERS = {self.parameters!r}",
            f"FIELDS = {tuple((f.name, f.kind, f.units) for f in self.spec.fields)!r}",
            "FLOORS = " + repr({f.name: f.floor for f in self.spec.fields if f.floor is not None}),
            "FRACTIONS = "
            + repr(
                {
                    f.name: (f.fraction_of, f.eps, f.fraction_name or f"{f.name}/{f.fraction_of}")
                    for f in self.spec.fields
                    if f.fraction_of
                }
            ),
            "POTENTIALS = "
            + repr(tuple((p.name, p.field, p.long_name, p.units) for p in self.spec.potentials)),
            "SOURCES = "
            + repr(
                tuple(
                    (s.name, s.field, s.switch, s.tracked, s.long_name, s.units)
                    for s in self.spec.sources
                )
            ),
            f"GRADIENTS = {len(self.gradients)}",
            f"VARIABLE_GRADIENTS = {tuple(g.index for g in self.gradients if g.variable)!r}",
            f"NODE_TERMS = {tuple(self.node_terms)!r}",
            f"ROW_TERMS = {tuple(self.row_terms)!r}",
            f"NODE_DERIVATIVES = {tuple(self.node_derivatives)!r}",
            f"ROW_DERIVATIVES = {tuple(self.row_derivatives)!r}",
        ]
        blocks.append(f"ENERGY_TERMS = {tuple(self.energy_density)!r}")
        blocks.append(f"VARIATIONS = {tuple(str(k) for k in self.intermediates)!r}")
        for fname, stage, exprs in (
            ("energy_density", "node", list(self.energy_density.values())),
            ("variation_terms", "node", list(self.intermediates.values())),
            (
                "gradient_coefficients",
                "constants",
                [sp.nan if g.variable else g.coefficient for g in self.gradients],
            ),
            ("node_terms", "node", list(self.node_terms.values())),
            ("row_terms", "row", list(self.row_terms.values())),
            ("node_derivatives", "node", list(self.node_derivatives.values())),
            ("row_derivatives", "row", list(self.row_derivatives.values())),
        ):
            args = ", ".join(self.arguments(stage) + ["c"])
            prologue, body, results = self._lines(exprs, printer, list(self.parameters))
            blocks.append(
                f"def {fname}({args}):\n"
                + "\n".join(prologue + body)
                + ("\n" if prologue or body else "")
                + f"    return ({', '.join(results)}{',' if len(results) == 1 else ''})\n"
            )
        return "\n\n".join(blocks) + "\n"


def _hoist(expr, constant: set, hoisted: dict, stem: str = "k"):
    """``expr`` with its sub-expressions of the parameters alone (symbols in ``constant``)
    replaced by symbols ``k<n>``, recorded in ``hoisted`` ({sub-expression: symbol})."""
    import sympy as sp

    def name(sub):
        if sub not in hoisted:
            hoisted[sub] = sp.Symbol(f"{stem}{len(hoisted)}")
        return hoisted[sub]

    def visit(e):
        if e.is_Atom:
            return e
        if e.free_symbols <= constant:
            return name(e)
        args = [visit(a) for a in e.args]
        if isinstance(e, (sp.Add, sp.Mul)):
            fixed = [a for a in e.args if not a.is_Number and a.free_symbols <= constant]
            if len(fixed) >= 2:
                rest = [visit(a) for a in e.args if a not in fixed]
                return e.func(name(e.func(*fixed)), *rest)
        return e.func(*args)

    return visit(expr)


def _printer(module: str):
    """A sympy code printer for numpy or math whose integer powers are products."""
    from sympy.printing.numpy import NumPyPrinter
    from sympy.printing.pycode import PythonCodePrinter

    base = NumPyPrinter if module == "numpy" else PythonCodePrinter

    class Printer(base):
        def _print_Pow(self, expr, rational=False):
            b, e = expr.as_base_exp()
            if e.is_Integer and 1 <= abs(int(e)) <= 8:
                text = self.parenthesize(b, 100)
                product = "*".join([text] * abs(int(e)))
                return f"({product})" if e > 0 else f"(1.0/({product}))"
            return super()._print_Pow(expr, rational=rational)

    return Printer({"fully_qualified_modules": True})


#: This module's and spec.py's source as imported (a file edited while a process runs
#: must not change the key under which the code in memory caches what it generates).
_OWN_SOURCE = Path(__file__).read_bytes() + Path(__file__).with_name("spec.py").read_bytes()

_POINTWISE: dict[str, Pointwise] = {}
_MODULES: dict[str, object] = {}


def pointwise(model: ModelSpec | str = "paper") -> Pointwise:
    """The :class:`Pointwise` of a model (built once per process; runs sympy).

    Examples
    --------
    >>> from osmofilm.model.pointwise import pointwise
    >>> pointwise("wetting-23").conserved
    ('h', 'psi')
    """
    name = model.name if isinstance(model, ModelSpec) else model
    if name not in _POINTWISE:
        _POINTWISE[name] = Pointwise(model)
    return _POINTWISE[name]


def source_key(name: str, *extra: str) -> str:
    """A hash of the model's source, of this module's and of ``extra`` texts (16 hex digits).

    Examples
    --------
    >>> from osmofilm.model.pointwise import source_key
    >>> source_key("paper") != source_key("wetting-23"), len(source_key("paper"))
    (True, 16)
    """
    from importlib.metadata import version

    digest = hashlib.sha1()
    digest.update(builder_source(name).encode())
    digest.update(_OWN_SOURCE)
    digest.update(version("sympy").encode())
    for text in extra:
        digest.update(text.encode())
    return digest.hexdigest()[:16]


def load_source(module_name: str, path: Path):
    """Import the Python file ``path`` as module ``module_name``.

    Examples
    --------
    >>> from osmofilm.model.pointwise import load_source, write_generated
    >>> path = write_generated("example_answer.py", lambda: "ANSWER = 42")
    >>> load_source("osmofilm_example_answer", path).ANSWER
    42
    """
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    spec.loader.exec_module(module)
    return module


def write_generated(path_name: str, make_source) -> Path:
    """The file ``path_name`` in :func:`cache_dir` (a temporary folder if none), written
    from ``make_source()`` unless it exists; written atomically.

    Examples
    --------
    >>> from osmofilm.model.pointwise import write_generated
    >>> write_generated("example_answer.py", lambda: "ANSWER = 42").read_text()
    'ANSWER = 42'
    """
    folder = cache_dir() or Path(tempfile.mkdtemp(prefix="osmofilm-"))
    path = folder / path_name
    if not path.exists():
        text = make_source()
        handle, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(handle, "w") as out:
            out.write(text)
        os.replace(tmp, path)
    return path


def numpy_module(model: ModelSpec | str = "paper"):
    """The generated numpy module of a model (see :meth:`Pointwise.numpy_source`), cached
    on disk by :func:`source_key`; sympy runs only when the cache misses.

    Examples
    --------
    >>> from osmofilm.model.pointwise import numpy_module
    >>> terms = numpy_module("paper")
    >>> terms.NODE_TERMS[:2]
    ('Q:h:pressure', 'Q:psi:pressure')
    """
    name = model.name if isinstance(model, ModelSpec) else model
    if name not in _MODULES:
        safe = name.replace("-", "_")
        key = source_key(name)
        path = write_generated(f"terms_{safe}_{key}.py", lambda: pointwise(model).numpy_source())
        _MODULES[name] = load_source(f"osmofilm_generated_terms_{safe}_{key}", path)
    return _MODULES[name]


def evaluation_arguments(terms, values: dict) -> list:
    """The arguments of the generated functions of ``terms`` (a :func:`numpy_module`) from
    node values of the fields: floored (``Field.floor``) and, for a fraction field, the
    fraction clipped into ``[eps, 1 - eps]``, in the order of ``terms.FIELDS``.

    Parameters
    ----------
    terms : module
        A model's generated module.
    values : dict of str to ndarray
        The node values of every field, by name (any one shape).

    Returns
    -------
    list of ndarray

    Examples
    --------
    >>> from osmofilm.model.pointwise import evaluation_arguments, numpy_module
    >>> args = evaluation_arguments(numpy_module("paper"), {
    ...     "h": np.array([1e-3, 2.0]), "psi": np.array([0.0, 1.0]), "xi": np.zeros(2)})
    >>> [a.tolist() for a in args]
    [[0.01, 2.0], [1e-12, 0.5], [0.0, 0.0]]
    """
    evaluated = dict(values)
    for name, floor in terms.FLOORS.items():
        evaluated[name] = np.maximum(values[name], floor)
    arguments = []
    for name, _, _ in terms.FIELDS:
        if name in terms.FRACTIONS:
            base, eps, _ = terms.FRACTIONS[name]
            arguments.append(np.minimum(np.maximum(values[name] / evaluated[base], eps), 1.0 - eps))
        else:
            arguments.append(np.asarray(evaluated[name], dtype=float))
    return arguments


def first_unphysical(values: dict, model: ModelSpec | str = "paper"):
    """(name, node) of the first node outside the physical range, or None.

    The rule every solver checks its iterates against: each field with a floor
    (``Field.floor``) > 0 is > 0 everywhere, and then each fraction (``Field.fraction_of``)
    in (0, 1); NaN fails both.  A fraction is named by ``Field.fraction_name``.

    Parameters
    ----------
    values : dict of str to ndarray, shape (N,)
        The fields by name (as stored: on a moving mesh the contents, whose signs
        and ratios are the node values').
    model : str
        A registered model.

    Returns
    -------
    tuple of (str, int) or None

    Examples
    --------
    >>> from osmofilm.model.pointwise import first_unphysical
    >>> h, psi = np.array([1.0, 2.0]), np.array([0.5, 1.0])
    >>> first_unphysical({"h": h, "psi": psi}) is None
    True
    >>> first_unphysical({"h": h, "psi": np.array([0.5, 3.0])})
    ('phi', 1)
    >>> first_unphysical({"h": np.array([-1.0, 2.0]), "psi": psi})
    ('h', 0)
    """
    terms = numpy_module(model)
    # Reductions first (this runs after every step); NaN fails every comparison.
    for name, floor in terms.FLOORS.items():
        u = values[name]
        if floor > 0 and not u.min() > 0:
            return name, int(np.argmax(~(u > 0)))
        if not np.isfinite(u.min()):  # a floor of 0: only NaN is outside
            return name, int(np.argmax(~np.isfinite(u)))
    for name, (base, _, label) in terms.FRACTIONS.items():
        fraction = values[name] / values[base]
        if not (fraction.min() > 0 and fraction.max() < 1):
            return label, int(np.argmax(~((fraction > 0) & (fraction < 1))))
    return None
