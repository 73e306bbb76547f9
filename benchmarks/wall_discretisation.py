"""How many elements across a lattice wall, and of what order, the mirror cell's W_eff needs.

    .venv/bin/python benchmarks/wall_discretisation.py \
        --out docs/results/lattice/DATE_COMMIT/wall_discretisation.json
    .venv/bin/python benchmarks/wall_discretisation.py --structures thin --only P2P1:1.5

For each structure (cases/honeycomb_zigzag.yaml as shipped, 9 %, fillets 1 r; and the same
cell at 5 % without fillets) and each discretisation of the walls (elements, elements
across a wall: mesh.elements_across and mesh.elements_across_far both set, since the cell
is meshed at the far-field size), the mirror cell (measure.effective) is followed from
stretch 1 to the largest stretch, in steps of at most --max-step:

- the small-strain modulus E: the least-squares slope of the nominal stress
  (dW_eff/dstretch) over the stretches 1.01-1.04. The slope, not 2 W_eff/(stretch - 1)^2:
  the cell's undeformed state carries a small prestress (W_eff(1) is not zero), which the
  slope does not see. The JSON also has initial_modulus, `softfoam curve`'s one-sided
  slope at stretch 1 (the stress stiffens over 1.01-1.04);
- W_eff at the large stretches (default 1.5, 2, 2.5, 3).

Each is compared with the reference (--references: for each quantity the first of them
that reached it; default P2P1 at 6 elements across). Prints a table per structure with
the dofs of the cell, the seconds of the continuation to stretch 1.04 and to the end (the
mesh is generated, or read from the cache, and the forms compiled before the clock
starts) and the relative errors, and writes the JSON. MINI and P1_compressible are not
listed: the cell solves them as P1P1 (effective.CELL_ELEMENTS). A cell that stops before
the largest stretch keeps what it reached, with the error message.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import time
from pathlib import Path

import numpy as np
from mpi4py import MPI

import softfoam_app  # noqa: F401  (orders the MPI libraries before dolfinx)
from softfoam_app.case.loading import load_case
from softfoam_app.errors import SolverError
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.effective import Balancer, MirrorCell, mirror_rectangle
from softfoam_app.studies.curves import MODULUS_STEP as INITIAL_STEP
from softfoam_app.studies.curves import one_sided_slope

ROOT = Path(__file__).resolve().parents[1]
OUT = Path(__file__).parent / "out" / "wall_discretisation.json"
CASE = ROOT / "cases" / "honeycomb_zigzag.yaml"
STRUCTURES = {
    "shipped": ("9 %, fillets 1 r (the case as shipped)", []),
    "thin": ("5 %, no fillets", ["geometry.fillet_radius=0", "geometry.volume_fraction=0.05"]),
}
DISCRETISATIONS = [
    ("P1P1", 1.5),
    ("P1P1", 3.0),
    ("P1P1", 6.0),
    ("P1P1", 12.0),
    ("P2P1", 1.0),
    ("P2P1", 1.5),
    ("P2P1", 3.0),
    ("P2P1", 6.0),
]
REFERENCES = ["P2P1:6"]  # the first that reaches a quantity is its reference
SMALL = [1.01, 1.02, 1.03, 1.04]
INITIAL = [1.0, 1.0 + INITIAL_STEP, 1.0 + 2 * INITIAL_STEP]  # softfoam curve's initial modulus
# The largest continuation step, below effective.MAX_STEP (0.1): the 5 % cell has more
# than one solution near stretch 1.5, and steps of 0.25 could land on one whose W_eff is
# 1.7 % higher (or stop before stretch 3 on the finer meshes).
MAX_STEP = 0.05
LARGE = [1.5, 2.0, 2.5, 3.0]


def key(elements: str, across: float) -> str:
    return f"{elements}:{across:g}"


def parse_key(text: str) -> tuple[str, float]:
    elements, across = text.split(":")
    return elements, float(across)


def dof_count(mesh, elements: str) -> int:
    """Dofs of the cell's mixed (u, p) space: vector P1 or P2 displacement, P1 pressure."""
    topology = mesh.topology
    topology.create_entities(1)
    vertices = topology.index_map(0).size_global
    if elements == "P1P1":
        return 3 * vertices
    return 2 * (vertices + topology.index_map(1).size_global) + vertices


def solve(case, domain, stretches, max_step) -> dict:
    """Follow the cell through the stretches (effective.effective_energy_curve's
    continuation), timing each; stop at the first stretch it does not reach."""
    _, _, width, height = mirror_rectangle(case.geometry)
    mat = case.material
    cell = MirrorCell(
        domain.mesh,
        domain.facet_tags,
        domain.markers,
        mat.shear_modulus,
        mat.bulk_modulus,
        (width, height),
        case.solver.elements,
    )
    out = {"stretch": [], "W_eff": [], "nominal_stress": [], "seconds": []}
    start = time.perf_counter()  # after the forms are compiled
    balancer = Balancer(cell, max_step)
    try:
        balancer.start()
        for target in sorted(stretches):
            balancer.advance_to(target)
            out["stretch"].append(target)
            out["W_eff"].append(cell.energy_density())
            out["nominal_stress"].append(cell.nominal_stress())
            out["seconds"].append(time.perf_counter() - start)
    except SolverError as error:
        out["error"] = str(error)
    out["statistics"] = {
        "solves": cell.solves,
        "newton_iterations": cell.newton_iterations,
        "halved_steps": balancer.halved_steps,
    }
    return out


def measure(case_path, overrides, elements, across, large, max_step=MAX_STEP) -> dict:
    case = load_case(
        case_path,
        [
            *overrides,
            f"mesh.elements_across={across}",
            f"mesh.elements_across_far={across}",
            f"solver.elements={elements}",
            "solver.pressure_stabilisation=0",
        ],
    )
    domain = build_domain(case, MPI.COMM_WORLD, part="cell")
    row = {
        "elements": elements,
        "elements_across": across,
        "cells": domain.mesh.topology.index_map(2).size_global,
        "dofs": dof_count(domain.mesh, elements),
    }
    curve = solve(case, domain, [*INITIAL, *SMALL, *large], max_step)
    row["curve"] = curve
    if "error" in curve:
        row["error"] = curve["error"]
    at = dict(zip(curve["stretch"], range(len(curve["stretch"]))))
    if all(s in at for s in SMALL):
        small = [at[s] for s in SMALL]
        stress = np.asarray(curve["nominal_stress"])
        row["modulus"] = float(np.polyfit(SMALL, stress[small], 1)[0])
        row["initial_modulus"] = one_sided_slope(stress[[at[s] for s in INITIAL]], INITIAL_STEP)
        row["seconds_small"] = curve["seconds"][small[-1]]
    row["W_eff_large"] = {f"{s:g}": curve["W_eff"][at[s]] for s in large if s in at}
    if curve["stretch"]:
        row["seconds_large"] = curve["seconds"][-1]
    return row


def references(rows: list[dict], order, large) -> dict:
    """For each quantity, the first discretisation of order that has it: the reference."""
    by_key = {key(r["elements"], r["elements_across"]): r for r in rows}
    ranked = [by_key[k] for k in order if k in by_key]
    out = {}
    for quantity in ("modulus", "initial_modulus"):
        found = [r for r in ranked if quantity in r]
        if found:
            out[quantity] = (
                key(found[0]["elements"], found[0]["elements_across"]),
                found[0][quantity],
            )
    for s in large:
        found = [r for r in ranked if f"{s:g}" in r["W_eff_large"]]
        if found:
            ref = found[0]
            out[f"W_eff {s:g}"] = (
                key(ref["elements"], ref["elements_across"]),
                ref["W_eff_large"][f"{s:g}"],
            )
    return out


def compare(rows: list[dict], refs: dict) -> None:
    """Add each row's modulus ratios and large-stretch W_eff errors against refs."""
    for row in rows:
        for quantity in ("modulus", "initial_modulus"):
            if quantity in row and quantity in refs:
                row[f"{quantity}_ratio"] = row[quantity] / refs[quantity][1]
        row["W_eff_error"] = {
            s: w / refs[f"W_eff {s}"][1] - 1
            for s, w in row["W_eff_large"].items()
            if f"W_eff {s}" in refs
        }


def table(name: str, title: str, rows: list[dict], large) -> str:
    header = ["elements", "across", "dofs", "E (Wc)", "E / E_ref", "E_0 / E_0,ref"]
    header += [f"W_eff err {s:g}" for s in large] + ["s to 1.04", "s to end"]
    lines = [f"{name}: {title}", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows:
        cells = [row["elements"], f"{row['elements_across']:g}", str(row["dofs"])]
        cells.append(f"{row['modulus']:.5g}" if "modulus" in row else "-")
        for quantity in ("modulus_ratio", "initial_modulus_ratio"):
            cells.append(f"{row[quantity]:.4f}" if quantity in row else "-")
        errors = row["W_eff_error"]
        cells += [f"{100 * errors[f'{s:g}']:+.2f} %" if f"{s:g}" in errors else "-" for s in large]
        cells.append(f"{row['seconds_small']:.2f}" if "seconds_small" in row else "-")
        cells.append(f"{row['seconds_large']:.2f}" if "seconds_large" in row else "-")
        lines.append("| " + " | ".join(cells) + " |")
    failed = [r for r in rows if "error" in r]
    for row in failed:
        lines.append(f"{key(row['elements'], row['elements_across'])}: {row['error']}")
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", type=Path, default=CASE)
    parser.add_argument(
        "--structures", nargs="+", choices=list(STRUCTURES), default=list(STRUCTURES)
    )
    parser.add_argument(
        "--only", nargs="+", metavar="ELEMENTS:ACROSS", help="these discretisations only"
    )
    parser.add_argument(
        "--references",
        nargs="+",
        default=REFERENCES,
        metavar="ELEMENTS:ACROSS",
        help="for each quantity, the first of these that has it is the reference",
    )
    parser.add_argument("--large", nargs="+", type=float, default=LARGE)
    parser.add_argument(
        "--max-step", type=float, default=MAX_STEP, help="largest continuation step in stretch"
    )
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)

    chosen = [parse_key(k) for k in args.only] if args.only else DISCRETISATIONS
    chosen += [parse_key(k) for k in args.references if parse_key(k) not in chosen]
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    out = {
        "case": str(args.case),
        "commit": commit,
        "small_stretches": SMALL,
        "large_stretches": args.large,
        "references": args.references,
        "max_step": args.max_step,
        "modulus": "least-squares slope of the nominal stress over the small stretches",
        "initial_modulus": "one-sided second-order slope at stretch 1 (softfoam curve's)",
        "W_eff_error": "W_eff / the reference's - 1 at each large stretch",
        "structures": {},
    }
    for name in args.structures:
        title, overrides = STRUCTURES[name]
        rows = []
        for elements, across in chosen:
            rows.append(measure(args.case, overrides, elements, across, args.large, args.max_step))
            print(f"  {name} {key(elements, across)}: {rows[-1]['dofs']} dofs", flush=True)
        refs = references(rows, args.references, args.large)
        compare(rows, refs)
        out["structures"][name] = {
            "title": title,
            "overrides": overrides,
            "references": {q: k for q, (k, _) in refs.items()},
            "rows": rows,
        }
        print(table(name, title, rows, args.large), flush=True)
        print("references: " + ", ".join(f"{q} {k}" for q, (k, _) in refs.items()), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
