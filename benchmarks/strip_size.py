"""How tall a fracture strip is against the length its crack tip deforms: Gamma_0 / E_t.

    .venv/bin/python benchmarks/strip_size.py RESULTS_FOLDER [RESULTS_FOLDER ...]
        [--out benchmarks/out/strip_size.json]
    .venv/bin/python benchmarks/strip_size.py --profile RESULTS_FOLDER [...] [--bins 8]
        [--out benchmarks/out/crack_speed_profile.json]

For each finished run (a folder `softfoam run` wrote, with a fitted Gamma_0), the tangent
modulus E_t = d(nominal stress)/d(stretch) of the uncracked structure in plane-strain
uniaxial tension at each fitted hold stretch (central differences of +-0.01 on the same
W_eff solve the run used: the mirror cell for a lattice, the closed form for a solid),
the fracto-elastic length Gamma_0 / E_t, and the strip height H in units of it. Where H
is not large against Gamma_0 / E_t, the whole strip height deforms with the crack tip
and a pure-shear strip's Gamma_0 can depend on H. Also prints each level's G = W_eff H
next to G_released, the strain energy released per unit advance (computed from the
level's history.csv for runs made before summary.json had it), and the phase-field crack
energy left per unit advance. Prints a table and writes the JSON.

--profile: has the crack settled? For each level of each run (no fit needed) that has a
crack speed: the speed between consecutive ruptures that advanced the crack (a lattice),
or over equal parts of the path from the pre-crack to the far end (a solid, --bins parts,
from the tip in history.csv), with the level's fitted v, its steady window and its
speed_change (v over the window's far half / over its near half). A crack that has
settled runs at one speed through the window; one that still speeds up or slows down
there (near a clamped far end, say) has not, and a longer strip is needed before its v
belongs to G(v). The speeds inside the steady window are marked *.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import yaml

import softfoam_app  # noqa: F401  (orders the MPI libraries before dolfinx)
from softfoam_app.case.loading import case_from_dict
from softfoam_app.io import results
from softfoam_app.measure.crack import crack_velocity, front_events, released_per_length
from softfoam_app.runner import effective_energies_at

OUT = Path(__file__).parent / "out" / "strip_size.json"
PROFILE_OUT = Path(__file__).parent / "out" / "crack_speed_profile.json"
STEP = 0.01


def tangent_moduli(case, stretches: list[float]) -> list[float]:
    """d(nominal stress)/d(stretch) at each stretch, by central differences of STEP."""
    points = sorted({round(s + k * STEP, 9) for s in stretches for k in (-1, 1)})
    curve = effective_energies_at(case, points)
    sigma = dict(zip((round(s, 9) for s in curve["stretch"]), curve["nominal_stress"]))
    return [(sigma[round(s + STEP, 9)] - sigma[round(s - STEP, 9)]) / (2 * STEP) for s in stretches]


def per_length(folder: Path, level: dict, sides: int) -> tuple[float | None, float | None]:
    """(G_released, crack energy left per unit advance) over the level's steady window,
    from its history (G_released from summary.json where it has it)."""
    history = results.read_columns(folder / level["folder"] / "history.csv", {})
    if not history:
        return level.get("G_released"), None
    fit = level["velocity_fit"]
    crack = released_per_length(history["t"], history["crack_energy"], fit, sides)
    released = level.get("G_released")
    if released is None:
        released = released_per_length(history["t"], history["strain_energy"], fit, sides)
        released = released and released["value"]
    return released, crack and -crack["value"]


def measure(folder: Path) -> dict:
    summary = json.loads((folder / "summary.json").read_text())
    if summary.get("gamma_0") is None:
        raise SystemExit(f"{folder}: no fitted Gamma_0 ({summary['fit'].get('status')})")
    case = case_from_dict(yaml.safe_load((folder / "case.resolved.yaml").read_text()))
    height = case.geometry.height  # what G = W_eff H used
    used = [lv for lv in summary["levels"] if lv["stretch"] in summary["fit"]["levels_used"]]
    moduli = tangent_moduli(case, [lv["stretch"] for lv in used])
    gamma = summary["gamma_0"]
    sides = 2 if case.geometry.half_model else 1
    rows = []
    for lv, e in zip(used, moduli):
        released, crack = per_length(folder, lv, sides)
        rows.append(
            {
                "stretch": lv["stretch"],
                "G": lv["G"],
                "G_released": released,
                "crack_energy": crack,
                "v": lv["v"],
                "tangent_modulus": e,
                "length": gamma / e,
                "height_over_length": height * e / gamma,
            }
        )
    return {
        "folder": str(folder),
        "name": case.name,
        "height": height,
        "gamma_0": gamma,
        "gamma_0_stderr": summary.get("gamma_0_stderr"),
        "levels": rows,
    }


def _markdown(header: list[str], runs: list[dict], head, row) -> str:
    """A markdown table with a line per level: head(run) (its columns) on a run's first
    line, blank cells below it, then row(level)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for run in runs:
        first = head(run)
        blank = " |" * first.count("|")
        for k, lv in enumerate(run["levels"]):
            lines.append(f"| {first if k == 0 else blank} | {row(lv)} |")
    return "\n".join(lines)


def table(runs: list[dict]) -> str:
    def row(lv):
        released, crack = (
            "-" if lv[key] is None else f"{lv[key]:.4f}" for key in ("G_released", "crack_energy")
        )
        return (
            f"{lv['stretch']:.4f} | {lv['G']:.4f} | {released} | {crack} | "
            f"{lv['v']:.3f} | {lv['tangent_modulus']:.5f} | {lv['length']:.1f} | "
            f"{lv['height_over_length']:.2f}"
        )

    return _markdown(
        [
            "run",
            "H (r)",
            "Gamma_0 (r Wc)",
            "stretch",
            "G",
            "G_released",
            "crack energy",
            "v",
            "E_t (Wc)",
            "Gamma_0/E_t (r)",
            "H / (Gamma_0/E_t)",
        ],
        runs,
        lambda r: f"{r['folder']} | {r['height']:.1f} | {r['gamma_0']:.4f}",
        row,
    )


def segments(level: dict, history: dict | None, start: float, end: float, bins: int) -> list[dict]:
    """[{x0, x1, v}] along the path: between consecutive front ruptures, or over bins."""
    if "ruptures" in level:
        front = [e for e in front_events(level["ruptures"]) if e["x"] > start]
        return [
            {"x0": a["x"], "x1": b["x"], "v": (b["x"] - a["x"]) / (b["t"] - a["t"])}
            for a, b in zip(front, front[1:])
            if b["t"] > a["t"]
        ]
    if not history:
        return []
    t, tip = np.asarray(history["t"], float), np.asarray(history["tip"], float)
    edges = np.linspace(start, end, bins + 1)
    rows = []
    for x0, x1 in zip(edges, edges[1:]):
        # up to the first time the tip reaches x1 (not while it stands there, arrested)
        reached = np.nonzero(tip >= x1)[0]
        until = reached[0] + 1 if reached.size else tip.size
        fit = crack_velocity(t[:until], tip[:until], (x0, x1), min_points=3)
        if fit["status"] == "ok":
            rows.append({"x0": float(x0), "x1": float(x1), "v": fit["v"]})
    return rows


def profile(folder: Path, bins: int) -> dict:
    summary = json.loads((folder / "summary.json").read_text())
    geometry = summary["case"]["geometry"]
    extent = summary.get("lattice") or geometry  # a lattice's as meshed
    start, end = extent["precrack_length"], extent["length"]
    levels = []
    for level in summary["levels"]:
        if level.get("v") is None:
            continue
        fit = level["velocity_fit"]
        history = results.read_columns(folder / level["folder"] / "history.csv", {})
        levels.append(
            {
                "stretch": level["stretch"],
                "G": level["G"],
                "v": level["v"],
                "window": fit["window"],
                "speed_change": fit.get("speed_change"),
                "segments": segments(level, history, start, end, bins),
            }
        )
    size = (
        f"{geometry['cells_x']} x {geometry['cells_y']} cells"
        if "cells_x" in geometry
        else f"{geometry['length']:g} x {geometry['height']:g} r"
    )
    return {"folder": str(folder), "size": size, "levels": levels}


def profile_table(runs: list[dict]) -> str:
    def row(lv):
        lo, hi = lv["window"]
        path = ", ".join(
            f"{0.5 * (s['x0'] + s['x1']):.0f}: {s['v']:.2f}"
            + ("*" if s["x0"] >= lo - 1e-9 and s["x1"] <= hi + 1e-9 else "")
            for s in lv["segments"]
        )
        change = "-" if lv["speed_change"] is None else f"{lv['speed_change']:.3f}"
        return f"{lv['G']:.3f} | {lv['v']:.3f} | {change} | {path}"

    return _markdown(
        [
            "run",
            "strip",
            "G",
            "v (fit)",
            "far/near",
            "speed along the path: x (r): v (* in the steady window)",
        ],
        runs,
        lambda r: f"{r['folder']} | {r['size']}",
        row,
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help=f"default {OUT.name}, or {PROFILE_OUT.name} with --profile",
    )
    parser.add_argument(
        "--profile",
        action="store_true",
        help="the crack speed along the path instead (no fit needed)",
    )
    parser.add_argument("--bins", type=int, default=8, help="--profile: parts of a solid's path")
    args = parser.parse_args(argv)
    if args.profile:
        runs = [profile(folder, args.bins) for folder in args.folders]
        print(profile_table(runs))
    else:
        runs = [measure(folder) for folder in args.folders]
        print(table(runs))
    args.out = args.out or (PROFILE_OUT if args.profile else OUT)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"runs": runs}, indent=1) + "\n")
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
