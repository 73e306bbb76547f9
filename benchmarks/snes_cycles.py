"""Why Newton solves fail: read a run's PETSc SNES monitor and sort its failed solves.

Run a case with the time integrator's SNES monitor on (its options prefix is softfoam_),
then read the log:

    PETSC_OPTIONS="-softfoam_snes_monitor -softfoam_snes_converged_reason" \\
        .venv/bin/softfoam run CASE ... > run.log
    .venv/bin/python benchmarks/snes_cycles.py run.log [--json OUT.json]

Each failed solve is classed by its residual norms: a two-cycle (the last six norms
alternate between two values, each repeated to 1 %: Newton jumps back and forth between
two iterates and more iterations cannot help), not a number (the residual of an iterate
was not finite: a wall or cell stepped past what its law allows), or other (still
falling, or anything else, at the iteration limit). Prints the counts and the norms of the
first failures of each class.
"""

from __future__ import annotations

import argparse
import json
import re
from collections import Counter

NORM = re.compile(r"^\s*(\d+) SNES Function norm (\S+)")
REASON = re.compile(r"solve (converged|did not converge|diverged) due to (\w+) iterations (\d+)")


def solves(lines) -> list[dict]:
    """Every solve of the log: converged, PETSc's reason and the residual norms."""
    out, norms = [], []
    for line in lines:
        match = NORM.match(line)
        if match:
            norms.append(float(match.group(2)))
            continue
        match = REASON.search(line)
        if match:
            out.append(
                {
                    "converged": match.group(1) == "converged",
                    "reason": match.group(2),
                    "norms": norms,
                }
            )
            norms = []
    return out


def two_cycle(norms, tail: int = 6, rtol: float = 0.01) -> bool:
    """The last `tail` norms alternate between two values, each repeated within rtol."""
    if len(norms) < tail:
        return False
    last = norms[-tail:]
    repeated = all(abs(last[i] - last[i - 2]) <= rtol * last[i - 2] for i in range(2, tail))
    return repeated and abs(last[-1] - last[-2]) > rtol * last[-2]


def kind(solve: dict) -> str:
    if solve["reason"] == "DIVERGED_FUNCTION_NANORINF":
        return "not_a_number"
    return "two_cycle" if two_cycle(solve["norms"]) else "other"


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log", help="a run's output with the SNES monitor and reasons")
    parser.add_argument("--json", help="write the counts and the failures' norms here")
    parser.add_argument("--show", type=int, default=3, help="failures shown of each class")
    args = parser.parse_args(argv)
    with open(args.log) as handle:
        found = solves(handle)
    failed = [s for s in found if not s["converged"]]
    kinds = Counter(kind(s) for s in failed)
    result = {
        "log": args.log,
        "solves": len(found),
        "failed": len(failed),
        "kinds": dict(kinds),
        "reasons": dict(Counter(s["reason"] for s in found)),
        "failures": [{"kind": kind(s), **s} for s in failed],
    }
    print(f"{args.log}: {len(found)} solves, {len(failed)} failed: {dict(kinds)}")
    for name in kinds:
        for s in [s for s in failed if kind(s) == name][: args.show]:
            print(f"  {name}: " + " ".join(f"{n:.3g}" for n in s["norms"]))
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(result, handle, indent=1)
    return result


if __name__ == "__main__":
    main()
