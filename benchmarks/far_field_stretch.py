"""How tall a strip must be for its far field to be linear: the height study against the
structure's own curve.

    .venv/bin/softfoam curve CASE [--set ...] --no-reference --stretches S ... --out CURVE
    .venv/bin/python benchmarks/far_field_stretch.py HEIGHTS_JSON CURVE/curve.json \
        [--rows 64 128 ...] [--out JSON]

HEIGHTS_JSON: a height study (`softfoam converge --heights`, or the lattice study's JSON);
curve.json: the same structure's mirror-cell curve at the same mesh. A pure-shear strip
holds G = (W_eff(lambda) - W_eff(1)) H in its far field, so a crack's Gamma_0 on a strip of
height H fixes the far-field stretch lambda at which the slowest crack runs. The crack tip
deforms the strip nonlinearly over a zone whose size, against H, is set by how far that
far field lies from the structure's linear range (small-scale nonlinearity: with a linear
far field of strain e, G = E0 e^2 H / 2, and the near-tip strain sqrt(G / (E0 d)) falls to
the end of the linear range e_lin at d = H e^2 / (2 e_lin^2), a fraction of H only once
e << e_lin). Printed per height: lambda, the tangent modulus E_t there over the initial E0,
Gamma_0 / E_t (the length the tip deforms) and H over it, H over Gamma_0 / E0. For the
heights in --rows (beyond the study) Gamma_0 is taken from the study's fitted logarithm
(and, as a bound, held at the tallest measured value). Also printed: the stretch where E_t
first departs from E0 by 10 % and by 50 %, and the height whose far field sits there at
the tallest Gamma_0 (docs/strip_size.md, "How tall a linear far field is"), and Gamma_0
against the far-field strain at e -> 0 by the fits of `softfoam converge --heights`
(studies.heights.strain_laws; here with W_eff(1), the energy's prestress, taken off G,
as a linear far field needs: the runs' G = W_eff H keeps it).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from softfoam_app.studies.heights import format_strain_laws, strain_laws


def load_curve(path: Path) -> dict:
    curve = json.loads(path.read_text())
    stretch = np.asarray(curve["stretch"], float)
    order = np.argsort(stretch)
    return {
        "stretch": stretch[order],
        "W": np.asarray(curve["W_eff"], float)[order],
        "E_t": np.asarray(curve["tangent_modulus"], float)[order],
        "E0": float(curve["initial_modulus"]),
    }


def far_field(curve: dict, gamma: float, height: float) -> dict:
    """The far-field stretch where (W_eff - W_eff(1)) H = gamma, and the lengths there."""
    w1 = float(np.interp(1.0, curve["stretch"], curve["W"]))
    rise = curve["W"] - w1
    target = gamma / height
    if target > rise[-1] or target <= rise[0]:
        return {"stretch": None}
    stretch = float(np.interp(target, rise, curve["stretch"]))
    tangent = float(np.interp(stretch, curve["stretch"], curve["E_t"]))
    return {
        "stretch": stretch,
        "E_t_over_E0": tangent / curve["E0"],
        "tip_length": gamma / tangent,
        "H_over_tip_length": height * tangent / gamma,
        "H_over_gamma_E0": height * curve["E0"] / gamma,
    }


def linear_range(curve: dict, departure: float) -> float:
    """The smallest stretch where E_t differs from E0 by the relative departure."""
    off = np.abs(curve["E_t"] / curve["E0"] - 1.0)
    beyond = np.nonzero(off >= departure)[0]
    if not len(beyond):
        return float(curve["stretch"][-1])
    i = int(beyond[0])
    if i == 0:
        return float(curve["stretch"][0])
    return float(np.interp(departure, off[i - 1 : i + 1], curve["stretch"][i - 1 : i + 1]))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("heights", type=Path)
    parser.add_argument("curve", type=Path)
    parser.add_argument("--rows", type=float, nargs="*", default=[])
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    study = json.loads(args.heights.read_text())
    curve = load_curve(args.curve)
    measured = [r for r in study["rows"] if r.get("gamma_0") is not None]
    if not measured:
        raise SystemExit(f"{args.heights}: no height has a Gamma_0")
    # H in r per row (a lattice's rows are uniform: the study's own ratio)
    per_row = measured[-1]["height_r"] / measured[-1]["height"]
    law = study["laws"]["logarithm"]
    tallest = measured[-1]["gamma_0"]
    rows = []
    for r in measured:
        rows.append(
            {
                "height": r["height"],
                "height_r": r["height_r"],
                "gamma_0": r["gamma_0"],
                "source": "measured",
                **far_field(curve, r["gamma_0"], r["height_r"]),
            }
        )
    for n in args.rows:
        h = n * per_row
        for source, gamma in (
            ("logarithm", law["a"] + law["b"] * math.log(h)),
            ("held at the tallest", tallest),
        ):
            rows.append(
                {
                    "height": n,
                    "height_r": h,
                    "gamma_0": gamma,
                    "source": source,
                    **far_field(curve, gamma, h),
                }
            )
    measured_rows = [r for r in rows if r["source"] == "measured" and r["stretch"] is not None]
    laws = strain_laws(
        [r["height_r"] for r in measured_rows],
        [r["stretch"] - 1.0 for r in measured_rows],
        [r["gamma_0"] for r in measured_rows],
    )
    ranges = {}
    for departure in (0.1, 0.5):
        stretch = linear_range(curve, departure)
        w1 = float(np.interp(1.0, curve["stretch"], curve["W"]))
        rise = float(np.interp(stretch, curve["stretch"], curve["W"])) - w1
        ranges[f"{departure:g}"] = {
            "stretch": stretch,
            "height_r_at_tallest_gamma": tallest / rise if rise > 0 else None,
        }
    print(
        "| rows | H (r) | Gamma_0 | from | far-field stretch | E_t / E0 | Gamma_0 / E_t (r) "
        "| H / (Gamma_0 / E_t) | H / (Gamma_0 / E0) |"
    )
    print("|---:|---:|---:|---|---:|---:|---:|---:|---:|")
    for r in rows:
        if r["stretch"] is None:
            print(
                f"| {r['height']:g} | {r['height_r']:.4g} | {r['gamma_0']:.4f} | "
                f"{r['source']} | beyond the curve | | | | |"
            )
            continue
        print(
            f"| {r['height']:g} | {r['height_r']:.4g} | {r['gamma_0']:.4f} | {r['source']} | "
            f"{r['stretch']:.3f} | {r['E_t_over_E0']:.2f} | {r['tip_length']:.1f} | "
            f"{r['H_over_tip_length']:.1f} | {r['H_over_gamma_E0']:.2f} |"
        )
    print(f"E0 = {curve['E0']:.4g} Wc; Gamma_0 / E0 = {tallest / curve['E0']:.0f} r at the tallest")
    for departure, lin in ranges.items():
        h = lin["height_r_at_tallest_gamma"]
        print(
            f"E_t departs from E0 by {float(departure):.0%} at stretch {lin['stretch']:.3f}: "
            f"a far field there needs H = {h:.3g} r ({h / per_row:.0f} rows) at Gamma_0 = "
            f"{tallest:.4f}"
        )
    print("\n".join(format_strain_laws(laws)))
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        result = {
            "far_field_strain_laws": laws,
            "heights": str(args.heights),
            "curve": str(args.curve),
            "E0": curve["E0"],
            "rows": rows,
            "linear_range": ranges,
        }
        args.out.write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
