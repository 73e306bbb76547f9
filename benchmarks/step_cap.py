"""softfoam with another cap after a failed Newton step, to measure what the cap costs.

    .venv/bin/python benchmarks/step_cap.py RECOVERY AFTER_FAILURE run CASE [softfoam args]

After a step whose Newton solve fails, the integrator caps later steps at AFTER_FAILURE
times the failed size and lifts the cap by RECOVERY each accepted step
(softfoam_app.solve.integrator's CAP_AFTER_FAILURE = 0.7 and CAP_RECOVERY = 1.05). This
runs the softfoam command line with the two replaced: 1.05 1e30 runs without a cap, 1.25
0.7 lifts it 25 % a step. `benchmarks/step_log.py` then counts the steps and iterations
against a run with the shipped constants (docs/performance.md, "What was measured and not
adopted").
"""

from __future__ import annotations

import sys


def main(argv: list[str]) -> int:
    if len(argv) < 3:
        raise SystemExit(__doc__.split("\n\n")[1])
    from softfoam_app.solve import integrator

    integrator.CAP_RECOVERY = float(argv[0])
    integrator.CAP_AFTER_FAILURE = float(argv[1])
    from softfoam_app.cli import main as softfoam

    return softfoam(argv[2:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
