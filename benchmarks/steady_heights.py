"""Gamma_0 of the bulk strip's steady states against the strip's height, and its limit
H -> infinity, from benchmarks/steady_gamma0.py results at several heights.

    .venv/bin/python benchmarks/steady_heights.py \
        docs/results/steady_state/2026-12-22_953d080/gamma0_nested_0.5_grading_0.0625.json \
        docs/results/steady_state/2026-12-22_4359294/gamma0_nested_0.5_grading_0.0625_H40.json \
        --out docs/results/steady_state/2026-12-22_953d080/heights.json

The steady wake keeps its mid-line slightly unbroken (wake_line_phi > 0), which lowers
its energy below the fully broken 1D profile's by about A^2 / (16 mu c delta^2) a side
(A = sqrt(2 kappa Wc), c = sqrt(2 Wc / kappa), delta = (stretch - 1) H/2 the crack's
opening; docs/steady_state.md). So Gamma_0(H) = Gamma_inf - B / delta^2: the limit from
each pair of heights by that law, and, with three or more, the law's own check (each
pair's limit against the others', and the exponent p of Gamma_inf - B / delta^p fitted
through three heights).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.optimize import brentq
from steady_gamma0 import GAMMA_BULK  # the closed form the results were measured against

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app.case.loading import load_case
from softfoam_app.materials.closed_form import stretch_for_energy


def height_row(path: Path) -> dict:
    result = json.loads(path.read_text())
    case = load_case(result["case"], result["overrides"])
    mat, H = case.material, case.geometry.height
    gamma = result["gamma_0"]
    # the stretch at which the far field holds Gamma_0 (G = W_eff H at v -> 0)
    stretch = stretch_for_energy(gamma / H, mat.shear_modulus, mat.bulk_modulus)
    finest = result["runs"][-1]
    slowest = int(np.argmin(result["speeds"]))
    line = finest.get("wake_line_phi")
    opening = (stretch - 1) * H / 2  # each face's, the strip's span over two
    return {
        "file": str(path),
        "height": H,
        "length": case.geometry.length,
        "gamma_0": gamma,
        "gamma_0_error": gamma / GAMMA_BULK - 1,
        "finest_size_distance": result["error_estimate_distance"],
        "observed_orders": [q for q in result["observed_orders"] if q],
        "stretch": stretch,
        "opening": opening,
        "wake_line_phi": line[slowest] if line else None,
        "dofs": finest["dofs"],
        "seconds": result["seconds"],
        "deficit_estimate": deficit_estimate(case, opening),
    }


def deficit_estimate(case, opening: float) -> float:
    """Both sides' A^2 / (16 mu c delta^2), the partly broken line's saving."""
    mat = case.material
    A = np.sqrt(2 * mat.kappa * mat.fracture_energy_density)
    c = np.sqrt(2 * mat.fracture_energy_density / mat.kappa)
    return 2 * A**2 / (16 * mat.shear_modulus * c * opening**2)


def pair_limit(a: dict, b: dict, p: float = 2.0) -> float:
    """Gamma_inf of Gamma_inf - B / delta^p through two heights."""
    wa, wb = a["opening"] ** -p, b["opening"] ** -p
    return (a["gamma_0"] * wb - b["gamma_0"] * wa) / (wb - wa)


def fitted_exponent(rows: list[dict]) -> float | None:
    """p with the three heights on one curve Gamma_inf - B / delta^p."""
    r = sorted(rows, key=lambda q: q["opening"])[-3:]

    def mismatch(p):
        return pair_limit(r[0], r[1], p) - pair_limit(r[1], r[2], p)

    try:
        return brentq(mismatch, 0.2, 8.0)
    except ValueError:  # no sign change: the three do not follow one such law
        return None


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("results", nargs="+", type=Path)
    p.add_argument("--out", type=Path)
    args = p.parse_args()
    rows = sorted((height_row(f) for f in args.results), key=lambda q: q["height"])
    pairs = [
        {"heights": [a["height"], b["height"]], "gamma_inf": pair_limit(a, b)}
        for a, b in zip(rows, rows[1:])
    ]
    exponent = fitted_exponent(rows) if len(rows) >= 3 else None
    limit_p = None
    if exponent is not None:
        top = sorted(rows, key=lambda q: q["opening"])
        limit_p = pair_limit(top[-2], top[-1], exponent)
    for r in rows:
        line = "-" if r["wake_line_phi"] is None else f"{r['wake_line_phi']:.4f}"
        print(
            f"H = {r['height']:g}: Gamma_0 = {r['gamma_0']:.4f} ({r['gamma_0_error']:+.2%}), "
            f"stretch {r['stretch']:.4f}, opening {r['opening']:.3f}, deficit "
            f"{GAMMA_BULK - r['gamma_0']:.4f} (estimate {r['deficit_estimate']:.4f}), "
            f"line phi {line}"
        )
    for q in pairs:
        print(
            f"H = {q['heights']}: Gamma_inf = {q['gamma_inf']:.4f} "
            f"({q['gamma_inf'] / GAMMA_BULK - 1:+.2%}) with p = 2"
        )
    if exponent is not None:
        print(
            f"three heights: p = {exponent:.2f}, Gamma_inf = {limit_p:.4f} "
            f"({limit_p / GAMMA_BULK - 1:+.2%})"
        )
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        summary = {
            "rows": rows,
            "pairs_p2": pairs,
            "fitted_exponent": exponent,
            "gamma_inf_fitted": limit_p,
            "analytic": GAMMA_BULK,
        }
        args.out.write_text(json.dumps(summary, indent=2) + "\n")


if __name__ == "__main__":
    main()
