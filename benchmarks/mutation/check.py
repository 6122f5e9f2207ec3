"""Plant each mutant of ``mutants.py`` in a copy of the sources and run the default suite.

    python benchmarks/mutation/check.py            # every mutant, writes RESULTS.md
    python benchmarks/mutation/check.py --list     # the mutants, nothing run
    python benchmarks/mutation/check.py --only to_si --baseline

For each mutant the sources (``src/``) are copied to a temporary folder, the one
expression is replaced, and ``python -m pytest`` (the README's default command,
with ``-x`` and ``-n 0``: one process, in a fixed order) runs the repository's tests
against the copy (``PYTHONPATH``; the
compiled kernels get a cache folder of their own).  The physics and numerics test
files run first and the doctests last, so the test that reports a mutant is the
first physical check that sees it.  A mutant is *caught* when a test fails, and
*survives* when the whole default suite passes; ``--baseline`` first runs the
unmutated copy, which must pass.  Exit status 1 if a mutant survives.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))
from mutants import MUTANTS, Mutant  # noqa: E402

#: Test files run first, in this order (the rest follow sorted, doctests last).
FIRST = [
    "test_dae.py",
    "test_kernels.py",
    "test_surfactant_terms.py",
    "test_passive.py",
    "test_radial.py",
    "test_mesh.py",
    "test_regrid.py",
    "test_grid.py",
    "test_growth_flux.py",
    "test_biomass_diffusion.py",
    "test_wetting_23.py",
    "test_surfactant.py",
    "test_physical_range.py",
    "test_to_si_every_kind.py",
    "test_regression.py",
]
LAST = ["test_docstrings.py"]


def commit() -> str:
    """The checked-out commit (short hash, '-dirty' if src/ or tests/ differ from it)."""

    def git(*args):
        return subprocess.run(
            ["git", "-C", str(ROOT), *args], capture_output=True, text=True
        ).stdout.strip()

    dirty = bool(git("status", "--porcelain", "--", "src", "tests"))
    return git("rev-parse", "--short", "HEAD") + ("-dirty" if dirty else "")


def test_order() -> list[str]:
    where = {p.name: p.relative_to(ROOT).as_posix() for p in (ROOT / "tests").rglob("test_*.py")}
    rest = sorted((f for f in where if f not in FIRST and f not in LAST), key=where.get)
    return [where[f] for f in [*FIRST, *rest, *LAST] if f in where]


def planted(mutant: Mutant | None, dest: Path) -> Path:
    """A copy of src/ in ``dest`` with ``mutant`` applied; returns the copy's src."""
    src = dest / "src"
    shutil.copytree(ROOT / "src", src, ignore=shutil.ignore_patterns("__pycache__"))
    if mutant is not None:
        path = src / "osmofilm" / mutant.file
        text = path.read_text()
        count = text.count(mutant.find)
        if count != 1:
            raise SystemExit(f"{mutant.name}: the text to replace occurs {count} times in {path}")
        path.write_text(text.replace(mutant.find, mutant.replace))
    return src


def run_suite(mutant: Mutant | None, timeout: float, keyword: str | None = None) -> dict:
    with tempfile.TemporaryDirectory(prefix="osmofilm-mutant-") as tmp:
        src = planted(mutant, Path(tmp))
        env = dict(
            os.environ,
            PYTHONPATH=str(src),
            OSMOFILM_CACHE_DIR=str(Path(tmp) / "cache"),
            MPLBACKEND="Agg",
        )
        started = time.perf_counter()
        try:
            proc = subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "pytest",
                    "-x",
                    "-q",
                    "-p",
                    "no:cacheprovider",
                    "--durations=0",
                    "-n",
                    "0",  # in one process, in the order above (the suite runs on -n auto)
                    *(["-k", keyword] if keyword else []),
                    *test_order(),
                ],
                cwd=ROOT,
                env=env,
                capture_output=True,
                text=True,
                timeout=timeout,
            )
            out, code = proc.stdout + proc.stderr, proc.returncode
        except subprocess.TimeoutExpired as exc:
            out, code = str(exc.stdout or ""), "timeout"
        elapsed = time.perf_counter() - started
    failed = re.findall(r"^FAILED (\S+)", out, flags=re.M)
    errors = re.findall(r"^ERROR (\S+)", out, flags=re.M)
    if code == 0:
        verdict = "survived"
    elif failed or errors:
        verdict = "caught"
    else:
        verdict = f"error (exit {code})"
    # the last line: "N passed, ... in S s" (-q drops the ===== borders)
    summary = re.findall(
        r"^(?:=+ )?(\d+ (?:passed|failed|error).*? in [\d.]+s.*?)(?: =+)?$", out, flags=re.M
    )
    return {
        "verdict": verdict,
        "by": (failed or errors or ["-"])[0],
        "seconds": elapsed,
        "summary": summary[-1] if summary else out[-300:].replace("\n", " "),
    }


def write_results(
    rows: list,
    path: Path,
    started: str,
    ended: str,
    baseline,
    keyword: str | None = None,
    load: float = math.nan,
) -> None:
    caught = sum(r["verdict"] == "caught" for _, r in rows)
    lines = [
        "# Mutation check of the default test suite",
        "",
        f"Made by `python benchmarks/mutation/check.py` at commit {commit()} ({started} - "
        f"{ended} UTC, load average {load:.2f} at the start); mutants: "
        "`benchmarks/mutation/mutants.py`.",
        "Each mutant is planted alone in a copy of `src/`; the default suite runs on it with `-x`",
        "(physics and numerics files first, doctests last), so 'caught by' is the first test",
        "that fails.",
        "",
    ]
    if keyword:
        lines[2] = lines[2].replace("check.py`", f"check.py -k '{keyword}'`")
        lines += [f"Only the tests selected by `-k '{keyword}'` run.", ""]
    if baseline is not None:
        passes = "passes" if baseline["verdict"] == "survived" else "FAILS"
        lines += [f"Baseline (no mutant): the suite {passes}, {baseline['summary']}.", ""]
    lines += [
        f"**{caught} of {len(rows)} caught.**",
        "",
        "| group | mutant | verdict | caught by | seconds |",
        "|---|---|---|---|---|",
    ]
    for m, r in rows:
        lines.append(
            f"| {m.group} | {m.name} | {r['verdict']} | `{r['by']}` | {r['seconds']:.0f} |"
        )
    path.write_text("\n".join(lines) + "\n")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--list", action="store_true", help="list the mutants and stop")
    parser.add_argument("--only", help="only mutants whose name or group contains this")
    parser.add_argument("--baseline", action="store_true", help="first run the unmutated copy")
    parser.add_argument("--timeout", type=float, default=1800.0, help="seconds per suite run")
    parser.add_argument("--results", default=str(HERE / "RESULTS.md"), help="table written")
    parser.add_argument(
        "-k",
        dest="keyword",
        help="pytest -k expression: run only part of the suite (e.g. without the consistency"
        " checks, to see which physics test catches each mutant)",
    )
    args = parser.parse_args(argv)
    chosen = [m for m in MUTANTS if not args.only or args.only in m.name or args.only in m.group]
    if args.list:
        for m in chosen:
            print(f"{m.group:12s} {m.name}")
        return 0
    for m in chosen:  # every replacement applies before anything runs
        with tempfile.TemporaryDirectory() as tmp:
            planted(m, Path(tmp))
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    load = os.getloadavg()[0]
    baseline = None
    if args.baseline:
        baseline = run_suite(None, args.timeout, args.keyword)
        print(f"baseline: {baseline['verdict']} ({baseline['summary']})", flush=True)
    rows = []
    for i, m in enumerate(chosen, 1):
        r = run_suite(m, args.timeout, args.keyword)
        rows.append((m, r))
        print(
            f"[{i}/{len(chosen)}] {r['verdict']:9s} {m.name}  <- {r['by']} ({r['seconds']:.0f} s)",
            flush=True,
        )
    ended = datetime.datetime.now(datetime.timezone.utc).strftime("%H:%M")
    write_results(rows, Path(args.results), started, ended, baseline, args.keyword, load)
    print(f"wrote {args.results}")
    survived = [m.name for m, r in rows if r["verdict"] != "caught"]
    return 1 if survived or (baseline and baseline["verdict"] != "survived") else 0


if __name__ == "__main__":
    sys.exit(main())
