"""The headline, arrest and passive runs with the code of an earlier commit and with the
working tree, each in a fresh process: are the results equal (bitwise or to round-off)?

    python benchmarks/studies/behaviour_unchanged.py REV [--quick]

Cases: headline (s = 1e4, g = 5.3e-6, 0 -> 4e7, regrid), arrest (s = 1e4, g = 1.3e-6,
0 -> 1e9, moving mesh), passive (s = 1e2 drop, 0 -> 1e6, regrid); numba residual.
Prints one JSON line per case: steps and final front of both, the largest difference
of the final h, psi, xi (absolute, units of h_a) and whether they are bitwise equal.
Both APIs are handled: before the run configuration (0.2: shorthands such as
``residual=``, ``mesh=``) and after it (``solver=SolverSettings(...)``).
``--quick``: every run to 1e5.
"""

import json
import subprocess
import sys

from _harness import quick_flag, source_of, taken_at

RUN = r"""
import sys, json
import numpy as np
if sys.argv[1]:
    sys.path.insert(0, sys.argv[1])
import osmofilm
case = sys.argv[2]
p = {"headline": osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6),
     "arrest": osmofilm.Parameters(softness=1e4, growth_rate=1.3e-6),
     "passive": osmofilm.Parameters(softness=1e2)}[case]
t_end = {"headline": 4e7, "arrest": 1e9, "passive": 1e6}[case] if sys.argv[3] == "0" else 1e5
mesh = "moving" if case == "arrest" else "regrid"
if hasattr(osmofilm, "RunConfig"):
    ds = osmofilm.simulate(p, t_end, mesh=mesh,
                           solver=osmofilm.SolverSettings(residual="numba"))
else:
    ds = osmofilm.simulate(p, t_end, residual="numba", mesh=mesh)
out = {k: ds[f"checkpoint_{k}"].values.tolist() for k in ("h", "psi", "xi")}
out["steps"] = int(ds.attrs["stats_steps"])
out["front"] = float(ds.tracked_front[-1])
out["time"] = float(ds.time[-1])
print(json.dumps(out))
"""


def run(path: str, case: str, quick: bool) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", RUN, path, case, str(int(quick))],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    import numpy as np

    quick = quick_flag()
    rev = sys.argv[1]
    with source_of(rev) as src:
        for case in ("headline", "arrest", "passive"):
            old, new = run(src, case, quick), run("", case, quick)
            row = {
                "case": case,
                "rev": rev,
                "steps": [old["steps"], new["steps"]],
                "front": [old["front"], new["front"]],
                "time": [old["time"], new["time"]],
            }
            same = len(old["h"]) == len(new["h"])
            for k in ("h", "psi", "xi"):
                if same:
                    a, b = np.array(old[k]), np.array(new[k])
                    row[f"max_abs_diff_{k}"] = float(np.max(np.abs(a - b)))
                    row[f"bitwise_{k}"] = bool(np.array_equal(a, b))
                else:
                    row[f"bitwise_{k}"] = False
            row["taken_at"] = taken_at()
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
