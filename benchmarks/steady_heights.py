"""Gamma_0 of the bulk strip's steady states against the strip's height, next to the
model's own v -> 0 answer at each height (the wake column).

    .venv/bin/python benchmarks/steady_heights.py \
        docs/results/steady_state/2026-12-22_953d080/gamma0_nested_0.5_grading_0.0625.json \
        docs/results/steady_state/2026-12-22_4359294/gamma0_nested_0.5_grading_0.0625_H40.json \
        --column-heights 8 10 20 40 80 160 320 \
        --out docs/results/steady_state/2026-12-23_COMMIT/heights.json

A slow steady crack leaves behind it a column that is not the fully broken 1D profile:
opened by a finite delta, its line keeps phi slightly above 0 and carries a small
traction, and its energy, G at v -> 0, is closed_form.slow_crack_limit's (solved in 1D
to 1e-8; tests/verification/test_wake_column.py). Each steady_gamma0.py result (three
band sizes, h -> 0, then v -> 0) is set against it at its own height. `--column-heights`
adds the column's limit alone at more heights, with G counted both from the undeformed
state (G = W_eff H, as every G here is) and from the relaxed one (+ mu^2 H / (2K): the
prestressed form's wake relaxes below W = 0), the second tending to 2.0268 as H grows.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from steady_gamma0 import GAMMA_BULK  # the closed form the results were measured against

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app.case.loading import load_case
from softfoam_app.steady import strip_limit


def height_row(path: Path) -> dict:
    result = json.loads(path.read_text())
    case = load_case(result["case"], result["overrides"])
    column = result.get("strip_limit") or strip_limit(case)
    gamma, finest = result["gamma_0"], result["runs"][-1]
    # the larger of steady_gamma0's two estimates (the finest size's distance, the spread
    # against the order-2 extrapolation)
    estimate = max(result["error_estimate_distance"], result["error_estimate_order_spread"])
    return {
        "file": str(path),
        "height": case.geometry.height,
        "length": case.geometry.length,
        "gamma_0": gamma,
        "error_estimate_distance": result["error_estimate_distance"],
        "error_estimate_order_spread": result["error_estimate_order_spread"],
        "observed_orders": [q for q in result["observed_orders"] if q],
        "error_estimate": estimate,
        "strip_limit": column,
        "gamma_0_error_strip": gamma / column["gamma_0"] - 1,
        "bracketed": abs(gamma - column["gamma_0"]) <= estimate,
        "gamma_0_error": gamma / GAMMA_BULK - 1,
        # phi on the wake's line at the slowest speed, each size (none before it was recorded)
        "wake_line_phi": [(r.get("wake_line_phi") or [None])[0] for r in result["runs"]],
        "dofs": finest["dofs"],
        "seconds": result["seconds"],
    }


def column_row(case, height: float) -> dict:
    limit = strip_limit(case, height)
    mat = case.material
    relaxed = mat.shear_modulus**2 / (2 * mat.bulk_modulus) * height
    return {
        "height": height,
        **limit,
        "gamma_0_error": limit["gamma_0"] / GAMMA_BULK - 1,
        "gamma_0_relaxed": limit["gamma_0"] + relaxed,
        "gamma_0_relaxed_error": (limit["gamma_0"] + relaxed) / GAMMA_BULK - 1,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("results", nargs="*", type=Path)
    p.add_argument("--column-heights", type=float, nargs="*", default=[])
    p.add_argument(
        "--case", default="cases/bulk_steady.yaml", help="the material of --column-heights"
    )
    p.add_argument("--out", type=Path)
    args = p.parse_args()
    rows = sorted((height_row(f) for f in args.results), key=lambda q: q["height"])
    for r in rows:
        c = r["strip_limit"]
        print(
            f"H = {r['height']:g}: steady Gamma_0 = {r['gamma_0']:.4f} "
            f"+- {r['error_estimate']:.4f}, the strip's limit {c['gamma_0']:.5f}: "
            f"{r['gamma_0_error_strip']:+.2%}{'' if r['bracketed'] else ', NOT bracketed'} "
            f"({r['gamma_0_error']:+.2%} against {GAMMA_BULK}); "
            f"line phi {c['line_phi']:.4f} (steady, each size: {r['wake_line_phi']})"
        )
    base = load_case(args.case)
    columns = [column_row(base, H) for H in args.column_heights]
    for c in columns:
        print(
            f"column H = {c['height']:g}: Gamma_0 = {c['gamma_0']:.5f} ({c['gamma_0_error']:+.2%})"
            f", from the relaxed state {c['gamma_0_relaxed']:.5f} "
            f"({c['gamma_0_relaxed_error']:+.2%}); stretch {c['stretch']:.4f}, "
            f"line phi {c['line_phi']:.4f}, traction {c['traction']:.2e}"
        )
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        summary = {"rows": rows, "columns": columns, "analytic": GAMMA_BULK, "case": args.case}
        args.out.write_text(json.dumps(summary, indent=2) + "\n")


if __name__ == "__main__":
    main()
