"""Rerun the documentation's fast numbers and fail where one drifts beyond its tolerance.

    python docs/tools/reproduce_quick.py [--skip-bulk] [--out DIR]

Each check runs a shipped case as a user would (`softfoam run CASE --out DIR`) and reads
its summary.json. The scenes take seconds; the bulk strip about 1.5 minutes on one core.
Tolerances: the closed-form and event-driven scenes are deterministic, so they are held
to the digits the docs quote; the bulk strip's Gamma_0 to 1 % (its fit error is 2 %).
Exit 0 when every number is within its tolerance, 1 otherwise. `make reproduce-quick`.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOFTFOAM = Path(sys.executable).with_name("softfoam")


def _compositions(summary, key):
    return [c[key] for c in summary["compositions"]]


def _curves(summary, key):
    return [c[key] for c in summary["curves"]]


# case -> [(what, how to read it from summary.json, documented value, tolerance, page)]
CHECKS = {
    "cases/dn_gel_uniaxial.yaml": [
        (
            "yield stress of every curve (mu1)",
            lambda s: _curves(s, "yield_stress"),
            [0.75] * 4,
            1e-4,
            "docs/examples/dn_gel.md",
        ),
        (
            "transformation strains theta_T",
            lambda s: _curves(s, "theta_T"),
            [0.143, 0.665, 2.00, 4.43],
            5e-3,
            "docs/verification/index.md",
        ),
        (
            "W_hys of each curve (mu1)",
            lambda s: _curves(s, "W_hys_area"),
            [0.0575, 0.153, 0.184, 0.188],
            5e-3,
            "docs/examples/dn_gel.md",
        ),
    ],
    "cases/magnet_chain.yaml": [
        (
            "contact stress",
            lambda s: s["contact_stress"],
            16.0,
            1e-9,
            "docs/examples/composites.md",
        ),
        (
            "branch trough stretch",
            lambda s: s["trough_stretch"],
            1.9032,
            1e-4,
            "docs/examples/composites.md",
        ),
        ("loop area", lambda s: s["loop_area"], 171.10, 1e-4, "docs/examples/composites.md"),
    ],
    "cases/dn_composite.yaml": [
        (
            "peak stresses 2:3 to 1:5 (kPa)",
            lambda s: _compositions(s, "peak_stress_kpa"),
            [320.9, 250.9, 180.9, 145.9, 124.9],
            5e-4,
            "docs/examples/composites.md",
        ),
        (
            "plateau stresses 1:2 to 1:5 (kPa)",
            lambda s: _compositions(s, "plateau_stress_kpa")[1:],
            [212.3, 162.4, 134.7, 117.2],
            5e-4,
            "docs/examples/composites.md",
        ),
    ],
    "cases/bulk_strip.yaml": [
        (
            "Gamma_0 of the bulk strip (r Wc)",
            lambda s: s["gamma_0"],
            2.4457,
            1e-2,
            "docs/examples/bulk_strip.md",
        ),
    ],
}


def _within(measured, documented, tolerance) -> bool:
    if isinstance(documented, list):
        return (
            isinstance(measured, list)
            and len(measured) == len(documented)
            and all(_within(m, d, tolerance) for m, d in zip(measured, documented))
        )
    return measured is not None and abs(measured - documented) <= tolerance * abs(documented)


def _fmt(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return "None" if value is None else f"{value:.6g}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-bulk", action="store_true", help="only the scenes (seconds)")
    parser.add_argument("--out", help="results folder (default: a temporary one)")
    args = parser.parse_args(argv)
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="softfoam_reproduce_"))
    failures = 0
    for case, checks in CHECKS.items():
        if args.skip_bulk and "bulk_strip" in case:
            continue
        folder = out / Path(case).stem
        start = time.perf_counter()
        run = subprocess.run(
            [str(SOFTFOAM), "run", case, "--out", str(folder), "--quiet"],
            cwd=ROOT,
            capture_output=True,
            text=True,
        )
        seconds = time.perf_counter() - start
        if run.returncode != 0:
            print(f"FAIL {case}: softfoam run exited {run.returncode}\n{run.stderr[-2000:]}")
            failures += 1
            continue
        summary = json.loads((folder / "summary.json").read_text())
        print(f"{case} ({seconds:.0f} s)")
        for what, read, documented, tolerance, page in checks:
            measured = read(summary)
            ok = _within(measured, documented, tolerance)
            failures += not ok
            print(
                f"  {'ok  ' if ok else 'FAIL'} {what}: {_fmt(measured)} against {_fmt(documented)} "
                f"(tolerance {tolerance:g} relative; {page})"
            )
    verdict = "all numbers within tolerance" if not failures else f"{failures} drifted"
    print(f"reproduce-quick: {verdict} ({out})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
