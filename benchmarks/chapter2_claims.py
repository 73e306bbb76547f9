"""The chapter-2 claims against the small sweeps' results, as one table.

    .venv/bin/python benchmarks/chapter2_claims.py [--sweeps results/sweeps]

Reads OUT/sweep.json of sweeps/fig2_5a_small.yaml, fig2_5b_small.yaml and fig2_7_small.yaml
(run them first with `softfoam sweep`), prints, next to the source's claims (docs/theory/foam.md):
the armchair/zigzag ratio of Gamma_0 at each ligament length (ligament-density argument:
2/sqrt(3) = 1.155), the linear fits of Gamma_0 against l/r (R^2) and against the volume
fraction (intercept), Gamma_0 and its geometry factor alpha for each cell geometry, and
writes docs/chapter2/claims.md and claims.json. Points not
finished yet are listed as missing.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def points(folder: Path, earlier: Path | None = None) -> list[dict]:
    """The rows of folder/sweep.json. With earlier (a sweep.json kept from an earlier run of
    the same sweep, e.g. docs/chapter2/fig2_5a_small.json), a row without a Gamma_0 takes
    the earlier row of the same point values, marked "earlier": True."""
    path = folder / "sweep.json"
    rows = json.loads(path.read_text())["points"] if path.exists() else []
    if earlier is None or not earlier.exists():
        return rows
    before = {
        json.dumps(r["values"], sort_keys=True): r
        for r in json.loads(earlier.read_text())["points"]
        if r.get("gamma_0")
    }
    if not rows:
        return [{**r, "earlier": True} for r in before.values()]
    merged = []
    for row in rows:
        old = before.get(json.dumps(row["values"], sort_keys=True))
        merged.append({**old, "earlier": True} if not row.get("gamma_0") and old else row)
    return merged


def fit(x, y) -> dict | None:
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 2:
        return None
    slope, intercept = np.polyfit(x, y, 1)
    resid = y - (intercept + slope * x)
    ss = float(((y - y.mean()) ** 2).sum())
    r2 = 1 - float((resid**2).sum()) / ss if ss > 0 else math.nan
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2, "points": int(x.size)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweeps", default=str(ROOT / "results" / "sweeps"))
    parser.add_argument(
        "--earlier",
        action="store_true",
        help="fill points without a Gamma_0 from the tables committed in "
        "docs/chapter2 (an earlier run of the same sweeps), marked *",
    )
    args = parser.parse_args()
    base = Path(args.sweeps)
    out, lines = {}, []

    docs = ROOT / "docs" / "chapter2"
    a = points(base / "fig2_5a_small", docs / "fig2_5a_small.json" if args.earlier else None)
    by = {}
    for p in a:
        v = p["values"]
        by.setdefault(v["geometry.kind"], {})[v["geometry.ligament_length"]] = p
    lines += [
        "Fig. 2.5a (9 %, l/r varied; source: Gamma_0 about linear in l, armchair tougher,",
        "ligament density ratio 2/sqrt(3) = 1.155):",
        "",
        "| l/r | zigzag Gamma_0 | armchair Gamma_0 | armchair/zigzag |",
        "|---|---|---|---|",
    ]
    ratios = {}
    for l in sorted({*by.get("honeycomb_zigzag", {}), *by.get("honeycomb_armchair", {})}):
        z = by.get("honeycomb_zigzag", {}).get(l, {}).get("gamma_0")
        r = by.get("honeycomb_armchair", {}).get(l, {}).get("gamma_0")
        ratio = r / z if z and r else None
        ratios[l] = ratio

        def cell(kind, value):
            row = by.get(kind, {}).get(l, {})
            if value is None:  # say why there is no Gamma_0
                return {"failed": "failed", "done": "no fit"}.get(row.get("status"), "not run")
            return f"{value:.4f}{'*' if row.get('earlier') else ''}"

        lines.append(
            f"| {l} | {cell('honeycomb_zigzag', z)} | {cell('honeycomb_armchair', r)} "
            f"| {'-' if ratio is None else f'{ratio:.3f}'} |"
        )
    out["fig2_5a"] = {"ratios": ratios}
    for kind, pts in by.items():
        done = [(l, p["gamma_0"]) for l, p in sorted(pts.items()) if p.get("gamma_0")]
        f = fit(*zip(*done)) if len(done) >= 3 else None  # two points always fit exactly
        out["fig2_5a"][kind] = {"points": done, "fit": f}
        if f:
            lines.append(
                f"\n{kind}: Gamma_0 = {f['intercept']:.4f} + {f['slope']:.4f} l/r "
                f"(R^2 = {f['r2']:.4f}, {f['points']} points)"
            )
    b = points(base / "fig2_5b_small", docs / "fig2_5b_small.json" if args.earlier else None)
    done = [(p["values"]["geometry.volume_fraction"], p["gamma_0"]) for p in b if p.get("gamma_0")]
    lines += [
        "",
        "Fig. 2.5b (zigzag, l = 4.2 r; source: Gamma_0 about proportional to the "
        "volume fraction at small fractions):",
        "",
        "| volume fraction | Gamma_0 | Gamma_0 / volume fraction |",
        "|---|---|---|",
    ]
    earlier_b = {p["values"]["geometry.volume_fraction"] for p in b if p.get("earlier")}
    for vf, g in done:
        lines.append(f"| {vf} | {g:.4f}{'*' if vf in earlier_b else ''} | {g / vf:.3f} |")
    f = fit(*zip(*done)) if len(done) >= 2 else None
    out["fig2_5b"] = {
        "points": done,
        "fit": f,
        "missing": [p["values"]["geometry.volume_fraction"] for p in b if not p.get("gamma_0")],
    }
    if f:
        lines.append(
            f"\nlinear fit: Gamma_0 = {f['intercept']:.4f} + {f['slope']:.3f} x volume "
            f"fraction (R^2 = {f['r2']:.4f}); intercept / Gamma_0 at the smallest "
            f"fraction = {f['intercept'] / done[0][1]:+.2f}"
        )
    c = points(base / "fig2_7_small")
    lines += [
        "",
        "Fig. 2.7 (cell geometries at one volume fraction and l; source: Gamma_0 = "
        "alpha x volume fraction x Wc x l, square 0 degrees high, triangle and square 45 "
        "lower):",
        "",
        "| cells | steady levels | Gamma_0 | alpha = Gamma_0 / (fraction l) |",
        "|---|---|---|---|",
    ]
    out["fig2_7"] = {}
    for p in c:
        kind, g = p["values"]["geometry.kind"], p.get("gamma_0")
        alpha = None
        if g:
            geo = json.loads((base / "fig2_7_small" / p["folder"] / "summary.json").read_text())[
                "case"
            ]["geometry"]
            alpha = g / (geo["volume_fraction"] * geo["ligament_length"])
        why = {"failed": "failed", "done": "no fit", "interrupted": "stopped"}.get(
            p.get("status"), "not run"
        )
        err = f" +- {p['gamma_0_stderr']:.4f}" if p.get("gamma_0_stderr") else ""
        steady = p.get("steady_levels")
        lines.append(
            f"| {kind} | {'-' if steady is None else steady} | "
            f"{f'{g:.4f}{err}' if g else why} | {f'{alpha:.3f}' if alpha else '-'} |"
        )
        out["fig2_7"][kind] = {"gamma_0": g, "alpha": alpha, "status": p.get("status")}
    if args.earlier and any(p.get("earlier") for p in [*a, *b]):
        lines += [
            "",
            "\\* from the sweep tables kept in docs/chapter2 (an earlier run of the "
            "same sweep; --earlier)",
        ]
    lines += [
        "",
        "no fit: the point ran, but fewer than two levels were steady; failed: it "
        "stopped before any level (its message is in the sweep's sweep.json)",
    ]
    if args.earlier:  # keep the merged tables, so the next --earlier starts from them
        for name, rows in (("fig2_5a_small", a), ("fig2_5b_small", b)):
            current = base / name / "sweep.json"
            if rows and current.exists():
                table = json.loads(current.read_text())
                table["points"] = rows
                (ROOT / "docs" / "chapter2" / f"{name}.json").write_text(
                    json.dumps(table, indent=1)
                )
    text = "\n".join(lines)
    print(text)
    folder = ROOT / "docs" / "chapter2"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "claims.md").write_text(text + "\n")
    (folder / "claims.json").write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
