"""The chapter-2 claims against the sweeps' results, as one table.

    .venv/bin/python benchmarks/chapter2_claims.py [--sweeps results/sweeps] [--earlier [DIR]]
        [--out results/chapter2]

Reads SWEEPS/NAME/sweep.json of sweeps/fig2_5a_small.yaml, fig2_5b_small.yaml and
fig2_7_small.yaml (run them first with `softfoam sweep ... --out SWEEPS/NAME`), prints,
next to the source's claims (docs/theory/foam.md): the armchair/zigzag ratio of Gamma_0 at
each ligament length (ligament-density argument: 2/sqrt(3) = 1.155), the linear fits of
Gamma_0 against l/r (R^2) and against the volume fraction (intercept), Gamma_0 and its
geometry factor alpha for each cell geometry. Where SWEEPS holds fig2_5a_tall and
fig2_5b_tall (the zigzag points on 8-row reduced strips), their Gamma_0 stand in a column
beside the small strip's, with their own fits. Writes OUT/claims.md and claims.json.
Points not finished yet are listed as missing. --earlier DIR fills points without a
Gamma_0 from the tables kept there (default: the committed small-strip run).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
EARLIER = ROOT / "docs" / "results" / "chapter2" / "2026-12-15_60500f7"


def points(folder: Path, earlier: Path | None = None) -> list[dict]:
    """The rows of folder/sweep.json. With earlier (a sweep.json kept from an earlier run of
    the same sweep, e.g. EARLIER/fig2_5a_small.json), a row without a Gamma_0 takes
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


def _cell(folder: Path, row: dict, earlier: Path | None) -> tuple[float, float]:
    """The volume fraction and ligament length of a sweep point: from its run's summary,
    else (a point kept from an earlier run) from the sweep table's point values, its set
    and its base case."""
    summary = folder / row["folder"] / "summary.json"
    if summary.exists():
        geo = json.loads(summary.read_text())["case"]["geometry"]
        return geo["volume_fraction"], geo["ligament_length"]
    table = json.loads((earlier / f"{folder.name}.json").read_text())
    case = yaml.safe_load((ROOT / table["base"]).read_text())["geometry"]
    given = {**table["set"], **row["values"]}
    return (
        given.get("geometry.volume_fraction", case.get("volume_fraction")),
        given.get("geometry.ligament_length", case.get("ligament_length")),
    )


def _shown(path: Path) -> str:
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def _stderr(row: dict) -> str:
    """The fit's error, else (two levels leave no residual) the error from the speeds."""
    err = row.get("gamma_0_stderr") or row.get("gamma_0_speed_error")
    return f" +- {err:.4f}" if err else ""


def tall(base: Path, small_a: dict, small_b: dict, out: dict) -> list[str]:
    """The zigzag's Fig. 2.5a and 2.5b points on 8-row reduced strips (sweeps
    fig2_5a_tall, fig2_5b_tall), each beside the small strip's, with the fits of both."""
    lines = []
    for name, key, small, what in (
        ("fig2_5a_tall", "geometry.ligament_length", small_a, "l/r"),
        ("fig2_5b_tall", "geometry.volume_fraction", small_b, "volume fraction"),
    ):
        rows = points(base / name)
        if not rows:
            continue
        lines += [
            "",
            f"{name} (zigzag, {what} varied, on 8 rows of the reduced strip at 0.5 elements "
            "across every wall, against the small strip at the shipped mesh):",
            "",
            f"| {what} | small strip | 8 rows | 8 rows / small strip |",
            "|---|---|---|---|",
        ]
        done = []
        for row in sorted(rows, key=lambda r: r["values"][key]):
            x, g = row["values"][key], row.get("gamma_0")
            g_small = small.get(x)
            g_small = g_small.get("gamma_0") if isinstance(g_small, dict) else g_small
            why = {"failed": "failed", "done": "no fit"}.get(row.get("status"), "not run")
            ratio = f"{g / g_small:.3f}" if g and g_small else "-"
            lines.append(
                f"| {x} | {f'{g_small:.4f}' if g_small else '-'} | "
                f"{f'{g:.4f}{_stderr(row)}' if g else why} | {ratio} |"
            )
            if g:
                done.append((x, g))
        f = fit(*zip(*done)) if len(done) >= 3 else None
        out[name] = {"points": done, "fit": f}
        if f:
            lines.append(
                f"\n8 rows: Gamma_0 = {f['intercept']:.4f} + {f['slope']:.4f} x {what} "
                f"(R^2 = {f['r2']:.4f}, {f['points']} points); intercept / Gamma_0 at the "
                f"smallest = {f['intercept'] / done[0][1]:+.2f}"
            )
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweeps", default=str(ROOT / "results" / "sweeps"))
    parser.add_argument(
        "--earlier",
        nargs="?",
        const=str(EARLIER),
        default=None,
        metavar="DIR",
        help="fill points without a Gamma_0 from the sweep tables kept in DIR (an earlier "
        f"run of the same sweeps), marked * (default DIR: {EARLIER.relative_to(ROOT)})",
    )
    parser.add_argument(
        "--out", default=str(ROOT / "results" / "chapter2"), help="folder for claims.md/json"
    )
    args = parser.parse_args()
    base = Path(args.sweeps)
    out, lines = {}, []

    docs = Path(args.earlier) if args.earlier else None
    a = points(base / "fig2_5a_small", docs / "fig2_5a_small.json" if docs else None)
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
    b = points(base / "fig2_5b_small", docs / "fig2_5b_small.json" if docs else None)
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
    lines += tall(base, by.get("honeycomb_zigzag", {}), dict(done), out)
    c = points(base / "fig2_7_small", docs / "fig2_7_small.json" if docs else None)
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
            fraction, length = _cell(base / "fig2_7_small", p, docs)
            alpha = g / (fraction * length)
        why = {"failed": "failed", "done": "no fit", "interrupted": "stopped"}.get(
            p.get("status"), "not run"
        )
        err = f" +- {p['gamma_0_stderr']:.4f}" if p.get("gamma_0_stderr") else ""
        steady = p.get("steady_levels")
        lines.append(
            f"| {kind} | {'-' if steady is None else steady} | "
            f"{f'{g:.4f}{err}' if g else why}{'*' if p.get('earlier') else ''} | "
            f"{f'{alpha:.3f}' if alpha else '-'} |"
        )
        out["fig2_7"][kind] = {"gamma_0": g, "alpha": alpha, "status": p.get("status")}
    if docs and any(p.get("earlier") for p in [*a, *b, *c]):
        lines += [
            "",
            f"\\* from the sweep tables kept in {_shown(docs)} (an earlier run of the "
            "same sweep; --earlier)",
        ]
    lines += [
        "",
        "no fit: the point ran, but fewer than two levels were steady; failed: it "
        "stopped before any level (its message is in the sweep's sweep.json)",
    ]
    folder = Path(args.out)
    folder.mkdir(parents=True, exist_ok=True)
    if docs:  # keep the merged tables, so that an --earlier OUT starts from them
        for name, rows in (("fig2_5a_small", a), ("fig2_5b_small", b), ("fig2_7_small", c)):
            current = base / name / "sweep.json"
            if rows and current.exists():
                table = json.loads(current.read_text())
                table["points"] = rows
                (folder / f"{name}.json").write_text(json.dumps(table, indent=1))
    text = "\n".join(lines)
    print(text)
    (folder / "claims.md").write_text(text + "\n")
    (folder / "claims.json").write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
