"""The headline numbers of one run of the benchmark suite, as a markdown table.

Reads the JSON summaries that ``pytest benchmarks -n 0 --benchmark-only`` writes to
``benchmarks/results/`` (or to the folder given) and prints, for each benchmark, the
quantities BENCHMARKS.md quotes, with the time each was taken and the version.

Usage (from the repository root)::

    python benchmarks/release/summarise_benchmarks.py [RESULTS_DIR]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

#: benchmark -> (what it is, [(key, label, format)])
QUOTED = {
    "headline": (
        "headline run (s = 1e4, g = 5.3e-6 to 4e7, the default mesh) against scipy BDF on the same discretisation with regridding",
        [
            ("osmofilm_wall_s", "osmofilm s", ".1f"),
            ("osmofilm_steps", "steps", "d"),
            ("scipy_wall_s", "scipy s", ".1f"),
            ("speedup_vs_scipy", "speed-up", ".2f"),
            ("front_rel_diff", "front difference", ".1e"),
            ("cost_per_step_over_floor", "cost per step / band LU", ".2f"),
        ],
    ),
    "default_mesh": (
        "the headline run on the default mesh against 0.2's default (regridding)",
        [
            ("default_wall_s", "default s", ".2f"),
            ("default_steps", "steps", "d"),
            ("regrid_0_2_wall_s", "0.2's s", ".1f"),
            ("regrid_0_2_steps", "0.2's steps", "d"),
            ("wall_ratio", "wall ratio", ".2f"),
            ("default_front_error_4e+07", "front error at 4e7", ".1e"),
        ],
    ),
    "default_mesh_arrest": (
        "the arrest run (g = 1.3e-6 to 1e9), default mesh against 0.2's",
        [
            ("default_wall_s", "default s", ".2f"),
            ("regrid_0_2_wall_s", "0.2's s", ".1f"),
            ("wall_ratio", "wall ratio", ".2f"),
            ("default_front_error", "front error", ".1e"),
        ],
    ),
    "default_mesh_passive": (
        "a passive drop to 1e6, default mesh against 0.2's",
        [
            ("planar_wall_ratio_default_over_0_2", "planar wall ratio (default / 0.2)", ".2f"),
            ("radial_wall_ratio_default_over_0_2", "radial", ".2f"),
        ],
    ),
    "sweep": (
        "a small sweep on 2 workers (4 points to 1e7)",
        [("wall_s", "wall s", ".1f"), ("parallel_efficiency", "parallel efficiency", ".2f")],
    ),
    "memory_numba": ("peak memory of the headline run, numba", [("peak_rss_mb", "MB", ".0f")]),
    "memory_numpy": ("peak memory of the headline run, numpy", [("peak_rss_mb", "MB", ".0f")]),
    "steady_arrested": (
        "an arrested state by Newton from a short run",
        [
            ("solve_s_best_of_3", "solve s", ".3f"),
            ("solve_over_guess_run", "solve / guess run", ".2f"),
        ],
    ),
    "steady_front": (
        "a travelling front from a short run",
        [
            ("solve_s_best_of_3", "solve s", ".3f"),
            ("solve_over_guess_run", "solve / guess run", ".3f"),
        ],
    ),
    "steady_speed_softness": (
        "v(s), one front continued through the softnesses",
        [("seconds", "s", ".1f"), ("points", "points", "d")],
    ),
    "steady_boundary": (
        "the phase boundaries at 19 softnesses on 2 workers",
        [
            ("seconds", "s", ".1f"),
            ("speed_up_over_one_process", "speed-up over one process", ".2f"),
        ],
    ),
}


def summarise(results: Path) -> str:
    """The markdown table of the quoted quantities found in ``results``."""
    rows = ["| benchmark | quantities | taken (UTC), version |", "|---|---|---|"]
    for name, (what, keys) in QUOTED.items():
        path = results / f"{name}.json"
        if not path.exists():
            continue
        info = json.loads(path.read_text())
        parts = [f"{label} {format(info[key], fmt)}" for key, label, fmt in keys if key in info]
        taken = f"{info.get('taken_at', '?')}, {info.get('osmofilm_version', '?')}"
        rows.append(f"| {what} (`{name}`) | {'; '.join(parts) or '-'} | {taken} |")
    return "\n".join(rows)


if __name__ == "__main__":
    print(summarise(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("benchmarks/results")))
