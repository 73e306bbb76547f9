"""What came before each rejected step: a summary of a run's level_NN/steps.csv files.

    .venv/bin/python benchmarks/step_log.py results/NAME [--before 3]

For every level: steps tried, accepted, rejected (Newton failures and phi-drop rejections),
and, over the Newton failures, the accepted steps just before each one: their local error
estimate (where the run measured it: solver.error_tolerance set), its growth from one step
to the next, their largest phi drop and their Newton iterations. A failure that an error
estimate could see coming follows a growing estimate; one that follows a flat estimate
with the phi drop at its target (a new node of the band starting to break) does not.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np


def load(path: Path) -> dict[str, np.ndarray]:
    """steps.csv's columns as arrays (softfoam_app.io.results.read_columns reads it)."""
    from softfoam_app.io.results import read_columns

    return {name: np.asarray(values) for name, values in read_columns(path, {}).items()}


def before_failures(steps: dict[str, np.ndarray], before: int) -> list[dict]:
    """For each Newton failure that follows at least `before` accepted steps (counted
    since the last rejection), those steps' estimates, drops and iterations."""
    out, run = [], []
    for k in range(len(steps["t"])):
        if steps["accepted"][k]:
            run.append(k)
            continue
        if not steps["converged"][k] and len(run) >= before:
            ks = run[-before:]
            out.append(
                {key: steps[key][ks] for key in ("error_estimate", "phi_drop", "newton", "dt")}
            )
        run = []
    return out


def summarise(folder: Path, before: int) -> list[str]:
    lines = []
    for path in sorted(folder.glob("level_*/steps.csv")):
        steps = load(path)
        accepted = int(steps["accepted"].sum())
        failed = int((steps["converged"] == 0).sum())
        dropped = int(((steps["converged"] == 1) & (steps["accepted"] == 0)).sum())
        tried = len(steps["t"])
        line = (
            f"{path.parent.name}: {tried} steps tried, {accepted} accepted, "
            f"{failed} Newton failures, {dropped} phi-drop rejections "
            f"({100 * (tried - accepted) / max(tried, 1):.1f} % rejected)"
        )
        runs = before_failures(steps, before)
        if runs:
            errors = np.array([r["error_estimate"] for r in runs])
            drops = np.array([r["phi_drop"] for r in runs])
            newton = np.array([r["newton"] for r in runs])
            line += f"; the {before} accepted steps before {len(runs)} of the failures:"
            if np.isfinite(errors).all():
                growth = errors[:, 1:] / errors[:, :-1]
                line += (
                    f" error estimate {np.median(errors[:, 0]):.2g} -> "
                    f"{np.median(errors[:, -1]):.2g} (median), growing "
                    f"{np.median(growth):.2f}x a step;"
                )
            line += (
                f" phi drop {np.median(drops[:, -1]):.3g} (median of the last),"
                f" Newton {newton.mean(axis=0).round(2).tolist()} (mean)"
            )
        lines.append(line)
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="a run's results folder")
    parser.add_argument(
        "--before",
        type=int,
        default=3,
        help="accepted steps to look at before each failure (default 3)",
    )
    args = parser.parse_args(argv)
    lines = summarise(args.folder, args.before)
    if not lines:
        print(f"{args.folder}: no level_*/steps.csv", file=sys.stderr)
        return 2
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
