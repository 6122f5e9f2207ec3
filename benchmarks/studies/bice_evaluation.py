"""bice as a dependency against osmofilm's own stepper (issue 22, design item), by measurement.

The case: the arrested branch at s = 1e4 continued in growth_rate from g = 1.3e-6 upwards to
its fold (osmofilm's answer: g = 1.41596e-6, front ~509 L), ~5000 unknowns.

(a) osmofilm.continuation (its pseudo_arclength on the bordered sparse system), with the
    stability at every point and without.
(b) bice 0.4.x (MIT, Thiele group): osmofilm's PinnedProblem, through its ParameterFamily in
    lambda = log10 g, wrapped as a bice Equation whose rhs / jacobian call osmofilm's residual
    and sparse Jacobian, lambda bice's continuation parameter, bice's
    PseudoArclengthContinuation stepping and bice's EigenSolver counting unstable eigenvalues.
    Conventions: osmofilm's residual is F = M y' + G(y) (growth_rates: M v' = -J v) and bice
    solves M du/dt = rhs(u), so rhs = -G.  The wrapper may (i) scale the unknowns, u = z / S
    with S = 1 / sqrt(osmofilm's arclength weights), since bice's arclength and its Newton
    test (||du|| < 1e-8) are plain Euclidean; (ii) permute the rows so that M is diagonal
    (then symmetric positive semi-definite, as ARPACK's shift-invert with M needs); (iii)
    measure time in units of 1e9 T (rhs times 1e9), since bice's eigenvalue tolerances are
    absolute (1e-16 to count an eigenvalue unstable, 1e-5 to locate a bifurcation).
(c) bice's EigenSolver against osmofilm's growth_rates on the same pencils at the start.
(d) what bice's dense finite-difference fallbacks (Equation.jacobian, BifurcationConstraint)
    cost at this size.

Runs in a separate venv with bice installed (bice is not a dependency of osmofilm):

    PYTHONPATH=src nice /tmp/bicevenv/bin/python benchmarks/studies/bice_evaluation.py \
        > benchmarks/studies/results/bice_evaluation_<UTC>.txt

``--quick``: one round of osmofilm's branch and at most 3 bice steps per variant (the
branches stop before the fold).
"""

import contextlib
import io
import math
import sys
import time
import traceback

import bice
import numpy as np
import scipy
import scipy.sparse as sp
from _harness import commit, quick_flag
from bice import EigenSolver, Equation, Problem
from bice.continuation import BifurcationConstraint, PseudoArclengthContinuation

import osmofilm
from osmofilm.run.continuation import _weights, start_of
from osmofilm.run.front import front_position
from osmofilm.run.steady import mass_matrix, stability
from osmofilm.solve.continuation import ParameterFamily
from osmofilm.solve.pinned import NVAR, PIN_SCALE, H, growth_rates, row_scales

QUICK = quick_flag()
COMMIT = commit()
FOLD_REFERENCE = 1.41596e-6
TIME_UNIT = 1e9  # bice's time unit in T (for its absolute eigenvalue tolerances)


def say(*args):
    print(*args, flush=True)


def timed(function, *args, **kwargs):
    t0 = time.perf_counter()
    out = function(*args, **kwargs)
    return out, time.perf_counter() - t0


def bice_version():
    try:
        from importlib.metadata import version

        return version("bice")
    except Exception:  # noqa: BLE001
        return getattr(bice, "__version__", "?")


say(
    f"# versions: bice {bice_version()}, osmofilm {osmofilm.__version__} (commit {COMMIT}), "
    f"numpy {np.__version__}, scipy {scipy.__version__}, python {sys.version.split()[0]}"
)

# ---------------------------------------------------------------------------------------------
# The start: the arrested state at s = 1e4, g = 1.3e-6.
params = osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6)
state, start_s = timed(osmofilm.arrested_state, params)
kind, params, factory, z0 = start_of(state)
say(f"start: arrested_state in {start_s:.2f} s, {z0.size} unknowns, centre c = {z0[-1]:.3f} L")

# ---------------------------------------------------------------------------------------------
# (a) osmofilm's own continuation.
say("\n## (a) osmofilm.continuation(state, 'growth_rate', 3e-6, stop_at_fold=True, max_steps=60)")
own = {}
for label, every in (("with stability", 1), ("no stability", 0)):
    best = None
    for _ in range(1 if QUICK else 3):
        branch, seconds = timed(
            osmofilm.continuation,
            state,
            "growth_rate",
            3e-6,
            stop_at_fold=True,
            max_steps=4 if QUICK else 60,
            stability_every=every,
        )
        best = seconds if best is None else min(best, seconds)
    own[label] = branch
    folds = np.atleast_1d(branch.attrs.get("folds", [np.nan]))
    fold = float(folds[0]) if folds.size else math.nan
    say(
        f"{label}: best of 3 {best:.2f} s; points {branch.sizes['point']} (status "
        f"{branch.attrs['status']}); Newton iterations {int(branch.newton_iterations.sum())}; "
        f"fold g = {fold:.6g} (reference {FOLD_REFERENCE:g}); front at fold "
        f"{float(branch.front[-1]):.2f} L"
    )
branch = own["with stability"]
say("point  g            front(L)   newton  leading_growth_rate(1/T)")
for i in range(branch.sizes["point"]):
    say(
        f"{i:5d}  {float(branch.growth_rate[i]):.6e}  {float(branch.front[i]):8.2f}  "
        f"{int(branch.newton_iterations[i]):6d}  {float(branch.leading_growth_rate[i]):+.4e}"
    )


# ---------------------------------------------------------------------------------------------
# The wrapper.
class Holder:
    """bice's continuation parameter is (object, attribute name): lambda = log10 g."""

    def __init__(self, lam):
        self.lam = float(lam)


def row_permutation(mass):
    """Row order that puts each differential equation at its unknown's index (M diagonal)."""
    m = sp.coo_matrix(mass)
    n = mass.shape[0]
    order = np.full(n, -1)
    order[m.col] = m.row
    free_rows = np.setdiff1d(np.arange(n), m.row)
    order[order < 0] = free_rows
    return order


class OsmofilmEquation(Equation):
    """osmofilm's pinned problem as a bice Equation: M S du/dt = rhs(u) = -T G(S u)[perm]."""

    def __init__(self, family, holder, z0, scale=None, permute=True, time_unit=TIME_UNIT):
        super().__init__(shape=(z0.size,))
        self.family, self.holder = family, holder
        self.scale = np.ones(z0.size) if scale is None else np.asarray(scale, float)
        self.time_unit = float(time_unit)
        mass = family.problem(holder.lam).mass()
        self.perm = row_permutation(mass) if permute else np.arange(z0.size)
        self._mass = (mass[self.perm] @ sp.diags(self.scale)).tocsr()
        self.u = z0 / self.scale
        self.calls = {"rhs": 0, "jacobian": 0, "rhs_s": 0.0, "jacobian_s": 0.0}

    def z(self, u):
        return np.asarray(u, float).ravel() * self.scale

    def rhs(self, u):
        t0 = time.perf_counter()
        out = -self.time_unit * self.family.residual(self.z(u), self.holder.lam)[self.perm]
        self.calls["rhs"] += 1
        self.calls["rhs_s"] += time.perf_counter() - t0
        return out

    def jacobian(self, u):
        t0 = time.perf_counter()
        jac = self.family.jacobian(self.z(u), self.holder.lam)
        out = (-self.time_unit * jac[self.perm] @ sp.diags(self.scale)).tocsr()
        self.calls["jacobian"] += 1
        self.calls["jacobian_s"] += time.perf_counter() - t0
        return out

    def mass_matrix(self):
        return self._mass


class TimedStepper(PseudoArclengthContinuation):
    """bice's stepper unchanged; only its linear solves are timed."""

    linear_s = 0.0
    linear_n = 0

    def _linear_solve(self, A, b, use_sparse_matrices=False):
        t0 = time.perf_counter()
        out = super()._linear_solve(A, b, use_sparse_matrices)
        self.linear_s += time.perf_counter() - t0
        self.linear_n += 1
        return out


class TimedProblem(Problem):
    """bice's Problem with its eigenproblems timed; ``physical_eigs``: the eigenproblem of
    the fixed-grid DAE on X(c) (osmofilm's stability) instead of bice's default, the
    Jacobian of the wrapped (bordered) problem, whose pin row removes the contact line's
    translation mode."""

    eig_s = 0.0
    eig_n = 0
    physical_eigs = False

    def solve_eigenproblem(self):
        t0 = time.perf_counter()
        try:
            if not self.physical_eigs:
                return super().solve_eigenproblem()
            eq = self.eq
            z = eq.z(self.u)
            prob = eq.family.problem(eq.holder.lam)
            dae, y = prob.dae(prob.centre(z)), prob.state(z)
            J, M = dae.jacobian_matrix(y, 0.0), mass_matrix(dae, y)
            perm = row_permutation(M)
            A = sp.csr_matrix(-eq.time_unit * J[perm])
            return self.eigen_solver.solve(A, sp.csr_matrix(M[perm]), k=self.settings.neigs)
        finally:
            self.eig_s += time.perf_counter() - t0
            self.eig_n += 1


def bice_problem(
    scaled=True,
    permute=True,
    neigs=6,
    locate=True,
    ds=0.02,
    ds_max=0.1,
    ndesired=3,
    physical_eigs=False,
):
    family = ParameterFamily(factory, params, "growth_rate", "log")
    holder = Holder(family.coordinate(params.growth_rate))
    scale = 1.0 / np.sqrt(_weights(z0)) if scaled else None
    eq = OsmofilmEquation(family, holder, z0, scale=scale, permute=permute)
    problem = TimedProblem()
    problem.physical_eigs = physical_eigs
    problem.add_equation(eq)
    problem.continuation_parameter = (holder, "lam")
    stepper = TimedStepper(ds=ds)
    stepper.ds_max, stepper.ds_min = ds_max, 1e-4
    stepper.ndesired_newton_steps = ndesired
    problem.continuation_stepper = stepper
    problem.settings.neigs = neigs
    problem.settings.always_locate_bifurcations = locate
    return problem, eq, family, holder


def osmofilm_norm(eq, u, lam):
    """osmofilm's scaled residual (converged < 1e-3), and its pin-row and state-row parts."""
    z = eq.z(u)
    res = eq.family.residual(z, lam)
    prob = eq.family.problem(lam)
    state = float(np.max(np.abs(res[:-1]) / row_scales(prob.dae(prob.centre(z)), prob.state(z))))
    return eq.family.norm(z, lam, res), abs(res[-1]) / PIN_SCALE, state


def run_bice(label, max_steps=60, max_seconds=600.0, **options):
    """Step bice until the parameter turns (the fold passed) or a cap; report."""
    if QUICK:
        max_steps = min(max_steps, 3)
    say(f"\n## (b) bice: {label} ({options})")
    problem, eq, family, holder = bice_problem(**options)
    rows, lam_prev, stopped = [], holder.lam, "max_steps"
    # bice's bifurcation-diagram bookkeeping starts with the start point
    out = io.StringIO()
    t0 = time.perf_counter()
    try:
        for step in range(1, max_steps + 1):
            with contextlib.redirect_stdout(out):
                problem.continuation_step()
            sol = problem.bifurcation_diagram.current_solution()
            lam = holder.lam
            rows.append(
                {
                    "step": step,
                    "lam": lam,
                    "u": problem.u.copy(),
                    "newton": problem.continuation_stepper.nnewton_iter_taken,
                    "ds": problem.continuation_stepper.ds,
                    "unstable": sol.nunstable_eigenvalues,
                    "bif": sol.bifurcation_type(),
                    "eig": (
                        None
                        if problem.eigen_solver.latest_eigenvalues is None
                        or options.get("neigs", 6) == 0
                        else problem.eigen_solver.latest_eigenvalues[:3] / TIME_UNIT
                    ),
                    "t": time.perf_counter() - t0,
                }
            )
            if lam < lam_prev:
                stopped = "parameter turned (fold passed)"
                break
            lam_prev = lam
            if time.perf_counter() - t0 > max_seconds:
                stopped = f"time cap {max_seconds:g} s"
                break
    except Exception as exc:  # noqa: BLE001
        stopped = f"error: {type(exc).__name__}: {exc}"
        say(traceback.format_exc(limit=4))
    elapsed = time.perf_counter() - t0
    printed = [line for line in out.getvalue().splitlines() if line.strip()]
    stepper = problem.continuation_stepper
    say(
        f"{label}: {elapsed:.2f} s, {len(rows)} steps, stopped: {stopped}; Newton iterations "
        f"(successful attempts) {sum(r['newton'] or 0 for r in rows)}; rhs calls "
        f"{eq.calls['rhs']} ({eq.calls['rhs_s']:.2f} s), Jacobians {eq.calls['jacobian']} "
        f"({eq.calls['jacobian_s']:.2f} s), linear solves {stepper.linear_n} "
        f"({stepper.linear_s:.2f} s), eigenproblems {problem.eig_n} ({problem.eig_s:.2f} s)"
    )
    if printed:
        say(f"bice printed {len(printed)} lines, e.g.: {printed[:3]}")
    say(
        "step  g            front(L)  newton  ds        unstable bif  osmofilm_norm (pin, state"
        " rows)            eig(1/T)"
    )
    for r in rows:
        z = eq.z(r["u"])
        prob = family.problem(r["lam"])
        x = prob.dae(prob.centre(z)).grid.nodes
        r["front"] = float(front_position(x, prob.state(z)[H::NVAR]))
        r["norm"], pin, rows_part = osmofilm_norm(eq, r["u"], r["lam"])
        eig = "" if r["eig"] is None else " ".join(f"{e.real:+.3e}" for e in r["eig"])
        say(
            f"{r['step']:4d}  {10 ** r['lam']:.6e}  {r['front']:8.2f}  {r['newton']!s:>6}  "
            f"{r['ds']:.3e}  {r['unstable']!s:>8} {r['bif']!s:>4}  {r['norm']:.3e} ({pin:.2e}, "
            f"{rows_part:.2e})  {eig}"
        )
    if rows:
        zs = [eq.z(r["u"]) for r in rows]
        zs.insert(0, z0)
        raw = sum(float(np.linalg.norm(b - a)) for a, b in zip(zs[:-1], zs[1:]))
        bad = sum(r["norm"] >= 1e-3 for r in rows)
        say(
            f"{label}: points with osmofilm's scaled residual >= its tolerance 1e-3: {bad} of "
            f"{len(rows)}; Euclidean arclength of the branch in osmofilm's raw unknowns "
            f"{raw:.4g} (bice's arclength when the unknowns are not scaled)"
        )
    lams = np.array([r["lam"] for r in rows])
    if rows and stopped.startswith("parameter turned") and len(rows) >= 3:
        i = int(np.argmax(lams))
        pick = rows[max(i - 1, 0) : i + 2]
        fronts = np.array([r["front"] for r in pick])
        coef = np.polyfit(fronts, [r["lam"] for r in pick], 2)
        lam_fold = np.polyval(coef, -coef[1] / (2 * coef[0]))
        say(
            f"{label}: fold bracketed; largest g on the branch {10 ** lams.max():.6g}; "
            f"quadratic through the 3 points around it (lambda vs front) g_fold = "
            f"{10**lam_fold:.6g} (osmofilm {FOLD_REFERENCE:g}, relative difference "
            f"{10**lam_fold / FOLD_REFERENCE - 1:+.2e})"
        )
    bifs = [s for s in problem.bifurcation_diagram.active_branch.solutions if s.is_bifurcation()]
    for s in bifs:
        say(
            f"{label}: bice marks a bifurcation '{s.bifurcation_type()}' at g = {10**s.p:.6g} "
            f"(unstable eigenvalues {s.nunstable_eigenvalues})"
        )
    if not bifs and options.get("neigs", 6):
        say(f"{label}: bice marks no bifurcation on the branch")
    return problem, eq, rows, elapsed


# ---------------------------------------------------------------------------------------------
# (c) bice's EigenSolver against osmofilm's growth_rates at the start.
say("\n## (c) eigenvalues at the start (g = 1.3e-6), leading 4 real parts in 1/T")
problem0 = ParameterFamily(factory, params, "growth_rate", "log").problem(
    math.log10(params.growth_rate)
)
y0, c0 = problem0.state(z0), problem0.centre(z0)
dae0 = problem0.dae(c0)
J_fixed, M_fixed = dae0.jacobian_matrix(y0, 0.0), mass_matrix(dae0, y0)
J_border, M_border = problem0.jacobian(z0), problem0.mass()
say(f"osmofilm stability() on X(c) (the branch's leading_growth_rate): {stability(dae0, y0):+.6e}")
for name, J, M in (("fixed grid X(c)", J_fixed, M_fixed), ("bordered (y, c)", J_border, M_border)):
    sym = abs(M - M.T).max() == 0
    ref, ref_s = timed(growth_rates, J, M, 6)
    say(f"[{name}] M symmetric: {sym}; osmofilm growth_rates ({ref_s:.2f} s): {ref.real[:4]}")
    perm = row_permutation(M)
    for label, A, B in (
        ("bice EigenSolver, osmofilm's M as given", -TIME_UNIT * J, M),
        ("bice EigenSolver, rows permuted (M diagonal)", -TIME_UNIT * J[perm], M[perm]),
    ):
        solver = EigenSolver()
        try:
            (vals, _), s = timed(solver.solve, sp.csr_matrix(A), sp.csr_matrix(B), 6)
            vals = vals / TIME_UNIT
            err = np.min(np.abs(vals[:, None] - ref[None, :]), axis=1) / np.abs(ref).min()
            say(
                f"[{name}] {label} ({s:.2f} s): {vals.real[:4]}; max distance to the nearest "
                f"osmofilm eigenvalue / its smallest |sigma|: {err.max():.2e}"
            )
        except Exception as exc:  # noqa: BLE001
            say(f"[{name}] {label}: FAILED {type(exc).__name__}: {exc}")

# ---------------------------------------------------------------------------------------------
# (b) bice runs.
main, main_eq, main_rows, main_s = run_bice("scaled, rows permuted, neigs=6, locate")
run_bice("scaled, rows permuted, no eigenvalues", neigs=0, locate=False, max_seconds=400)
run_bice(
    "scaled, rows permuted, no eigenvalues, ndesired_newton_steps=4 (ds can grow)",
    neigs=0,
    locate=False,
    ndesired=4,
    max_seconds=400,
)
run_bice(
    "scaled, rows permuted, eigenproblem overridden to the fixed-grid DAE on X(c), locate",
    physical_eigs=True,
    max_seconds=400,
)
run_bice("scaled, M as given, neigs=6, locate", permute=False, max_steps=40, max_seconds=300)
run_bice(
    "raw unknowns (bice's Euclidean norm), bice's default ds=1e-3, ds_max=1",
    scaled=False,
    neigs=0,
    locate=False,
    ds=1e-3,
    ds_max=1.0,
    max_steps=10,
    max_seconds=150,
)

# Stability along bice's main branch against osmofilm's physical one (outside the timings).
say("\nbice main branch: bice's leading eigenvalue (bordered pencil) vs osmofilm on the same")
say("state: growth_rates(bordered) and stability() on X(c) (the leading_growth_rate column)")
family = main_eq.family
for r in main_rows:
    z = main_eq.z(r["u"])
    prob = family.problem(r["lam"])
    bordered = growth_rates(prob.jacobian(z), prob.mass(), 6)
    physical = stability(prob.dae(prob.centre(z)), prob.state(z))
    lead = "" if r["eig"] is None else f"{r['eig'][0].real:+.4e}"
    say(
        f"g = {10 ** r['lam']:.6e}: bice {lead}  osmofilm bordered "
        f"{bordered.real.max():+.4e}  osmofilm X(c) {physical:+.4e}"
    )

# ---------------------------------------------------------------------------------------------
# (d) the dense finite-difference fallbacks at this size.
say("\n## (d) bice's dense finite-difference fallbacks at this size")
problem, eq, family, holder = bice_problem()
u = eq.u.copy()
analytic = eq.jacobian(u)
N = u.size
t0 = time.perf_counter()
f0 = eq.rhs(u)
rhs_one = time.perf_counter() - t0
fd, fd_s = timed(Equation.jacobian, eq, u)  # bice's default: N forward differences, dense
diff = np.abs(fd - analytic.toarray()).max() / np.abs(analytic).max()
say(
    f"Equation.jacobian (the default when no jacobian is given): {fd_s:.1f} s for N = {N} "
    f"({N} rhs evaluations of {rhs_one * 1e3:.2f} ms), dense {fd.nbytes / 2**20:.0f} MiB; "
    f"max |FD - analytic| / max |analytic| = {diff:.2e} (eps = 1e-10); analytic sparse "
    f"Jacobian {eq.calls['jacobian_s'] / max(eq.calls['jacobian'], 1) * 1e3:.1f} ms"
)
ext = sp.vstack(
    [sp.hstack([analytic, sp.csr_matrix(f0[:, None])]), sp.csr_matrix(np.ones((1, N + 1)))]
).tocsr()
_, splu_s = timed(sp.linalg.spsolve, ext, np.ones(N + 1))
from osmofilm.solve.linear import factorize  # noqa: E402

_, own_s = timed(lambda: factorize(family.jacobian(eq.z(u), holder.lam)).solve(np.ones(N)))
say(
    f"one linear solve: bice's spsolve of the extended matrix (dense tangent row) {splu_s:.3f} s; "
    f"osmofilm's band-border LU of J + solve {own_s:.3f} s"
)
del fd
try:
    _, eigs = problem.solve_eigenproblem()
    phi = np.real(eigs[0])
    constraint = BifurcationConstraint(phi, (holder, "lam"))
    problem.add_equation(constraint)
    uu = problem.u.copy()
    _, one = timed(problem.rhs, uu)
    say(
        f"BifurcationConstraint (fold tracking): unknowns {uu.size}; one rhs evaluation "
        f"(builds the dense N x N Jacobian) {one:.2f} s; its Jacobian is Equation.jacobian, "
        f"{uu.size} such evaluations: ~{one * uu.size / 3600:.1f} h and a dense "
        f"{uu.size**2 * 8 / 2**30:.1f} GiB matrix per Newton iteration (not attempted)"
    )
except Exception as exc:  # noqa: BLE001
    say(f"BifurcationConstraint: FAILED {type(exc).__name__}: {exc}")
    say(traceback.format_exc())
    # What one of its rhs evaluations would cost if it ran: the dense N x N Jacobian with its
    # own rows and columns deleted, times phi (bifurcations.py original_jacobian + rhs).
    t0 = time.perf_counter()
    dense = analytic.toarray()
    dense = np.delete(np.delete(dense, [N - 1], axis=0), [N - 1], axis=1)
    _ = dense @ np.ones(dense.shape[0])
    one = time.perf_counter() - t0
    del dense
    M2 = 2 * N + 1
    say(
        f"BifurcationConstraint if it ran: unknowns 2N + 1 = {M2}; one rhs evaluation (dense "
        f"Jacobian, deletes, matvec) ~{one:.2f} s; its Jacobian is Equation.jacobian: {M2} "
        f"such evaluations, ~{one * M2 / 60:.0f} min and a dense {M2**2 * 8 / 2**30:.2f} GiB "
        f"matrix per Newton iteration"
    )
say("\ndone")
