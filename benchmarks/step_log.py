"""What set a run's time steps: a summary of its level_NN/steps.csv files.

    .venv/bin/python benchmarks/step_log.py results/NAME [results/NAME ...] [--before 3]
        [--json FILE]

For every level: steps tried, accepted, rejected (Newton failures and phi-drop rejections),
and, over the Newton failures, the accepted steps just before each one: their local error
estimate (where the run measured it: solver.error_tolerance set), its growth from one step
to the next, their largest phi drop and their Newton iterations. A failure that an error
estimate could see coming follows a growing estimate; one that follows a flat estimate
with the phi drop at its target (a new node of the band starting to break) does not.

Then what limited the size of each accepted step's successor, from the folder's own step
control (case.resolved.yaml's solver keys, through the integrator's step_growth): Newton's
iterations against target_iterations, the phi drop against damage_increment, the local
error against error_tolerance, or none of them (the step doubled, the most it may); for
each limit the steps, the Newton iterations they took and the time they covered. Also how
many steps the cap after a Newton failure held down (the integrator's CAP_AFTER_FAILURE
and CAP_RECOVERY, replayed), the Newton iterations' histogram over the short steps (the
shortest, which together cover a tenth of the level's time: a lattice's snaps), and the
steps and iterations per unit of crack advance (history.csv's tip). What was measured with
it is in docs/performance.md, "What was measured and not adopted".
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

LIMITS = ("newton", "damage", "error", "doubling")
SHORT = 0.1  # the short steps: the shortest that together cover this share of the time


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


def solver_of(folder: Path):
    """The step control a results folder ran with (its case.resolved.yaml's solver)."""
    import yaml

    from softfoam_app.case.schema import Solver

    resolved = folder / "case.resolved.yaml"
    if not resolved.is_file():
        raise SystemExit(f"{folder}: no case.resolved.yaml; not a results folder of softfoam run")
    return Solver(**yaml.safe_load(resolved.read_text())["solver"])


def step_limits(steps: dict[str, np.ndarray], solver) -> dict:
    """Over the accepted steps: what limited the next step's size (step_growth of each),
    with its count, Newton iterations and time covered; and the short steps' share."""
    from softfoam_app.solve.integrator import step_growth

    ok = steps["accepted"] == 1
    dt, its = steps["dt"][ok], steps["newton"][ok].astype(int)
    drops, errors = steps["phi_drop"][ok], steps["error_estimate"][ok]
    limits = np.array(
        [
            step_growth(solver, int(n), float(d), float(e) if np.isfinite(e) else None)[1]
            for n, d, e in zip(its, drops, errors)
        ]
    )
    out_capped = capped(steps)
    order = np.argsort(dt, kind="stable")
    short = np.zeros(len(dt), bool)
    short[order[np.cumsum(dt[order]) <= SHORT * dt.sum()]] = True
    out = {
        "accepted": int(ok.sum()),
        "newton_iterations": int(steps["newton"].sum()),
        "newton_in_rejected": int(steps["newton"][~ok].sum()),
        "short_steps": int(short.sum()),
        "short_newton": int(its[short].sum()),
        "short_time": float(dt[short].sum()),
        "time": float(dt.sum()),
        "short_newton_histogram": np.bincount(its[short], minlength=1).tolist(),
        "newton_failures": int((steps["converged"] == 0).sum()),
        "capped_steps": int(out_capped.sum()),
        "capped_newton": int(steps["newton"][out_capped].sum()),
    }
    for limit in LIMITS:
        mask = limits == limit
        out[limit] = {
            "steps": int(mask.sum()),
            "short_steps": int((mask & short).sum()),
            "newton": int(its[mask].sum()),
            "time": float(dt[mask].sum()),
        }
    return out


def capped(steps: dict[str, np.ndarray]) -> np.ndarray:
    """The accepted steps whose size was the cap a Newton failure left (CAP_AFTER_FAILURE of
    the failed size, growing CAP_RECOVERY an accepted step), replayed over steps.csv."""
    from softfoam_app.solve.integrator import CAP_AFTER_FAILURE, CAP_RECOVERY

    cap, out = np.inf, np.zeros(len(steps["t"]), bool)
    for k in range(len(steps["t"])):
        if steps["accepted"][k]:
            out[k] = np.isfinite(cap) and abs(steps["dt"][k] - cap) <= 1e-9 * cap
            cap *= CAP_RECOVERY
        elif not steps["converged"][k]:
            cap = CAP_AFTER_FAILURE * steps["dt"][k]
    return out


def advance(history: Path) -> float | None:
    """How far the crack tip moved over a level (its history.csv), None without one."""
    if not history.is_file():
        return None
    tip = load(history)["tip"]
    return float(tip[-1] - tip[0]) if len(tip) else None


def limits_line(name: str, found: dict) -> str:
    """One line of step_limits' result."""
    parts = ", ".join(
        f"{limit} {found[limit]['steps']} ({found[limit]['short_steps']} short)"
        for limit in LIMITS
        if found[limit]["steps"]
    )
    share = found["short_newton"] / max(found["newton_iterations"], 1)
    moved = found.get("advance")
    per = ""
    if moved:
        per = (
            f"; {found['accepted'] / moved:.3g} steps and "
            f"{found['newton_iterations'] / moved:.3g} Newton iterations a unit of crack advance"
        )
    return (
        f"{name}: next step set by {parts}; {found['capped_steps']} steps at the cap of "
        f"one of {found['newton_failures']} Newton failures; short steps {found['short_steps']} of "
        f"{found['accepted']}, covering {found['short_time']:.3g} of {found['time']:.3g} "
        f"time units with {100 * share:.0f} % of the {found['newton_iterations']} Newton "
        f"iterations; their iterations {found['short_newton_histogram']} (steps taking "
        f"0, 1, ...){per}"
    )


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
    parser.add_argument("folders", type=Path, nargs="+", help="results folders")
    parser.add_argument(
        "--before",
        type=int,
        default=3,
        help="accepted steps to look at before each failure (default 3)",
    )
    parser.add_argument("--json", type=Path, help="write each level's step limits here")
    args = parser.parse_args(argv)
    written = {}
    for folder in args.folders:
        lines = summarise(folder, args.before)
        if not lines:
            print(f"{folder}: no level_*/steps.csv", file=sys.stderr)
            return 2
        print("\n".join(lines))
        solver = solver_of(folder)
        for path in sorted(folder.glob("level_*/steps.csv")):
            found = step_limits(load(path), solver)
            found["advance"] = advance(path.parent / "history.csv")
            print(limits_line(f"{folder.name}/{path.parent.name}", found))
            written[str(path.parent)] = found
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(written, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
