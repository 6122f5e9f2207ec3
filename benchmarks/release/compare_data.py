"""How far the regenerated data files moved from the ones they replace.

For every ``*.nc`` in OLD that NEW also has, print the largest change of each
numeric variable relative to that variable's largest magnitude in OLD, every
numeric attribute that changed by more than ``--rtol`` (relative), and every text
variable (regime classes) whose values differ, cell by cell.  Files are opened
with plain xarray, without osmofilm, so this is also a check that they stand
alone.

Usage (from the repository root)::

    python benchmarks/release/compare_data.py OLD_DIR NEW_DIR [--rtol 1e-6]

OLD_DIR is typically ``git worktree add /tmp/old <rev>``'s ``data`` folder.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr


def _numeric(values) -> bool:
    return np.issubdtype(np.asarray(values).dtype, np.number)


def compare(old: xr.Dataset, new: xr.Dataset, rtol: float) -> list[str]:
    """Lines describing what moved from ``old`` to ``new`` (empty: nothing did)."""
    lines = []
    for name in sorted(set(old.variables) | set(new.variables)):
        if name not in new.variables or name not in old.variables:
            where = "new" if name not in old.variables else "old"
            lines.append(f"  {name}: only in the {where} file")
            continue
        a, b = old[name], new[name]
        if a.shape != b.shape:
            lines.append(f"  {name}: shape {a.shape} -> {b.shape}")
            continue
        if _numeric(a.values) and _numeric(b.values):
            x, y = np.asarray(a.values, float), np.asarray(b.values, float)
            both = np.isfinite(x) & np.isfinite(y)
            nan_moved = int(np.sum(np.isfinite(x) != np.isfinite(y)))
            scale = np.max(np.abs(x[both])) if both.any() else 0.0
            change = np.max(np.abs(x[both] - y[both])) / scale if scale > 0 else 0.0
            if change > rtol or nan_moved:
                extra = f", {nan_moved} entries finite in one file only" if nan_moved else ""
                lines.append(f"  {name}: max change {change:.2e} of its largest value{extra}")
        else:
            x, y = np.asarray(a.values).astype(str), np.asarray(b.values).astype(str)
            differ = np.argwhere(x != y)
            for index in differ[:20]:
                at = tuple(int(i) for i in index)
                lines.append(f"  {name}{list(at)}: {x[at]!r} -> {y[at]!r}")
            if len(differ) > 20:
                lines.append(f"  {name}: {len(differ) - 20} more cells differ")
    for key in sorted(set(old.attrs) & set(new.attrs)):
        a, b = old.attrs[key], new.attrs[key]
        if _numeric(a) and _numeric(b) and np.shape(a) == np.shape(b):
            x, y = np.asarray(a, float), np.asarray(b, float)
            finite_x, finite_y = np.isfinite(x), np.isfinite(y)
            both = finite_x & finite_y
            if np.any(finite_x != finite_y) or np.any(
                np.abs(x[both] - y[both]) > rtol * np.abs(x[both])
            ):
                lines.append(f"  attribute {key}: {a} -> {b}")
    return lines


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--rtol", type=float, default=1e-6)
    args = parser.parse_args(argv)
    for path in sorted(args.old.glob("*.nc")):
        other = args.new / path.name
        if not other.exists():
            print(f"{path.name}: not regenerated")
            continue
        with xr.open_dataset(path) as old, xr.open_dataset(other) as new:
            lines = compare(old, new, args.rtol)
        print(f"{path.name}: " + ("unchanged to rtol" if not lines else f"{len(lines)} changes"))
        for line in lines:
            print(line)


if __name__ == "__main__":
    main()
