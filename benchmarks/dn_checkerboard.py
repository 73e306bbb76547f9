"""Pressure-checkerboard indicator of the DN gel model per discretisation, tiny strip.

    .venv/bin/python benchmarks/dn_checkerboard.py        # about 15 s

Runs tests/cases/tiny_dn_strip.yaml at stretch 1.25 from t = 0 to 6 with step control
(on_failure warn, so a checkerboard never ends it) for P1P1, P1P1 stabilised (0.1, 0.3),
MINI and P2P1, and prints the largest indicator model.pressure_oscillation() reached
(docs/stability.md defines it; solver.checkerboard_bound is 1.0 by default).
"""

from __future__ import annotations

import json
import sys
import tempfile
import time

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx, where present)
from softfoam_app import log
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.models.dn_gel import DNGelModel
from softfoam_app.solve.integrator import TimeIntegrator

CASE = "tests/cases/tiny_dn_strip.yaml"
CONFIGS = [("P1P1", 0.0), ("P1P1", 0.1), ("P1P1", 0.3), ("MINI", 0.0), ("P2P1", 0.0)]
STRETCH, T_END = 1.25, 6.0


def main() -> int:
    log.set_quiet(True)  # the indicator warnings are what is printed here
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        for elements, alpha in CONFIGS:
            case = load_case(
                CASE,
                [
                    f"mesh.cache_dir={cache}",
                    "output.fields=false",
                    f"solver.elements={elements}",
                    f"solver.pressure_stabilisation={alpha}",
                    "solver.on_failure=warn",
                ],
            )
            model = DNGelModel(build_domain(case), case)
            model.initial_state()
            integrator = TimeIntegrator(model, prefix=f"cb_{elements}_{alpha:g}_".replace(".", ""))
            start, t, worst = time.perf_counter(), 0.0, 0.0
            while t < T_END - 1e-12:
                t, _ = integrator.advance(t, STRETCH, T_END)
                worst = max(worst, model.pressure_oscillation())
            rows.append(
                {
                    "elements": elements,
                    "pressure_stabilisation": alpha,
                    "max_indicator": worst,
                    "accepted_steps": integrator.stats.accepted,
                    "seconds": time.perf_counter() - start,
                }
            )
            print(
                f"{elements:5s} stabilisation {alpha:3.1f}: largest indicator {worst:.3f} "
                f"({integrator.stats.accepted} steps, {rows[-1]['seconds']:.1f} s)",
                flush=True,
            )
    if "--json" in sys.argv:
        print(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
