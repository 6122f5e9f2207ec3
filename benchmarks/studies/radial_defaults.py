"""Default mesh strategies in radial geometry: the headline case (s = 1e4, g = 5.3e-6)
as a round colony to t = 2e7 with mesh='regrid' (the default) and mesh='moving', the
default layout (fine spacing 0.25) on Domain(2000, 'radial'); fronts, h_max, volume
and steps.

    python benchmarks/studies/radial_defaults.py [--quick]

``--quick``: to 1e6.
"""

import json
import time

import numpy as np
from _harness import quick_flag

import osmofilm

quick = quick_flag()
params = osmofilm.Parameters(softness=1e4, growth_rate=5.3e-6)
check = [2.5e5, 5e5, 1e6] if quick else [5e6, 1e7, 2e7]
out = {}
for mesh in ("regrid", "moving"):
    t0 = time.perf_counter()
    ds = osmofilm.simulate(
        params,
        check[-1],
        times=np.union1d(osmofilm.default_times(check[-1]), check),
        domain=osmofilm.Domain(geometry="radial"),
        mesh=mesh,
    )
    obs = osmofilm.observables(ds).sel(time=check)
    out[mesh] = {
        "wall_s": round(time.perf_counter() - t0, 1),
        "steps": int(ds.attrs["stats_steps"]),
        "regrids": int(ds.attrs["stats_regrids"]),
        "radius": obs.front_position.values.tolist(),
        "h_max": obs.h_max.values.tolist(),
        "volume": obs.volume.values.tolist(),
        "biomass_over_disc": obs.biomass.values.tolist(),
    }
rel = {
    k: (np.array(out["moving"][k]) / np.array(out["regrid"][k]) - 1).tolist()
    for k in ("radius", "h_max", "volume")
}
print(
    json.dumps(
        {
            "case": "radial_default_meshes",
            "times": check,
            **out,
            "moving_over_regrid_minus_1": rel,
            "osmofilm_version": osmofilm.__version__,
            "taken_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        }
    )
)
