"""One factorisation of a travelling front's bordered Jacobian (s = 1e4, g = 8e-6, the
co-moving grid of the v(s) curve: far field to spacing 32, 27 000 L ahead): SuperLU
with its orderings against osmofilm.solve.linear's band LU plus border.

    python benchmarks/studies/steady_lu.py

Prints the best of 5 per method (ms), the relative residual of one solve and the
fill of SuperLU's factors.  ``--quick``: one factorisation per method.
"""

import time

import numpy as np
import scipy.sparse.linalg as spla
from _harness import quick_flag

import osmofilm
from osmofilm.solve.linear import factorize

ROUNDS = 1 if quick_flag() else 5

params = osmofilm.Parameters(softness=1e4, growth_rate=8e-6)
front = osmofilm.travelling_front(params, max_spacing=32.0, ahead=27000.0)
J = front.problem.jacobian(front.z).tocsc()
rhs = np.random.default_rng(0).standard_normal(J.shape[0])
print(f"unknowns {J.shape[0]}, nonzeros {J.nnz}")


def best(function, rounds=ROUNDS):
    times, out = [], None
    for _ in range(rounds):
        t0 = time.perf_counter()
        out = function()
        times.append(time.perf_counter() - t0)
    return 1e3 * min(times), out


for spec in ("COLAMD", "NATURAL"):
    ms, lu = best(lambda spec=spec: spla.splu(J, permc_spec=spec))
    x = lu.solve(rhs)
    print(
        f"SuperLU {spec}: {ms:.1f} ms, residual {np.abs(J @ x - rhs).max() / np.abs(rhs).max():.1e}, "
        f"L+U nonzeros {lu.L.nnz + lu.U.nnz}"
    )
ms, lu = best(lambda: factorize(J))
x = lu.solve(rhs)
print(
    f"band LU + border ({type(lu).__name__}, border {lu.border}, kl {lu.lband}, ku {lu.uband}): "
    f"{ms:.1f} ms, residual {np.abs(J @ x - rhs).max() / np.abs(rhs).max():.1e}"
)
