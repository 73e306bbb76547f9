"""Uncracked serpentine foam in plane-strain uniaxial tension (the source's Fig. 2.10).

    .venv/bin/python benchmarks/serpentine_curve.py [--volume-fraction 0.75] [--folds 3]
        [--top 4.0] [--quick]

Nominal stress against stretch of the mirror cell (softfoam_app.studies.curves.stress_stretch),
its tangent modulus, and the ratio of its initial modulus to the solid's (the closed-form
plane-strain uniaxial curve, differenced the same way). The source says the curve starts
over 100 times softer than the solid and stiffens as the ligaments straighten; both are
checked here (exit status 1 if not). The cell is solved at the strip's far-field mesh
(what W_eff of a fracture case uses) and, for the initial modulus, also at a finer mesh
and with P2 displacements, to show how much the coarse walls stiffen it. The peak damage
driving energy (curves.peak_driving_energy) gives the stretch at which the intact foam
starts to break by itself. Prints a table and writes benchmarks/out/serpentine_curve.json.
About 45 s on one core (--quick: the far-field mesh only, about 10 s).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import softfoam_app  # noqa: F401  (orders the MPI libraries before dolfinx)
from softfoam_app.case.loading import case_from_dict
from softfoam_app.geometry import serpentine_layout
from softfoam_app.studies.curves import onset_stretch, peak_driving_energy, stress_stretch

OUT = Path(__file__).parent / "out" / "serpentine_curve.json"


def make_case(volume_fraction: float, folds: int, cache: str, mesh=None, elements="P1P1"):
    return case_from_dict(
        {
            "name": "serpentine_curve",
            "geometry": {"kind": "serpentine", "volume_fraction": volume_fraction, "folds": folds},
            "mesh": {"cache_dir": cache, **(mesh or {})},
            "material": {},
            "loading": {},
            "solver": {"elements": elements},
            "output": {},
        }
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--volume-fraction", type=float, default=0.75)
    parser.add_argument("--folds", type=int, default=3)
    parser.add_argument("--top", type=float, default=4.0, help="largest stretch")
    parser.add_argument("--quick", action="store_true", help="far-field mesh only")
    parser.add_argument("--out", default=str(OUT))
    args = parser.parse_args(argv)

    start = time.perf_counter()
    cache = tempfile.mkdtemp(prefix="serpentine_curve_")
    case = make_case(args.volume_fraction, args.folds, cache)
    lay = serpentine_layout.layout(case.geometry)
    stretches = sorted(
        set(
            np.round(
                np.concatenate([np.arange(1.05, 2.0, 0.05), np.arange(2.0, args.top + 1e-9, 0.1)]),
                6,
            )
        )
    )
    curve = stress_stretch(case, stretches)
    peaks = peak_driving_energy(case, [s for s in stretches if s >= 2.0])
    onset = onset_stretch(peaks)

    resolution = [
        {
            "mesh": "h = t/1.5, the strip's far field",
            "elements": "P1P1",
            "cells": curve["mesh"]["cells"],
            "modulus_ratio": curve["modulus_ratio"],
        }
    ]
    if not args.quick:
        for across, elements in ((3.0, "P1P1"), (6.0, "P1P1"), (3.0, "P2P1"), (6.0, "P2P1")):
            mesh = {"elements_across": across, "elements_across_far": across}
            label = f"h = t/{across:g} everywhere"
            fine = stress_stretch(
                make_case(args.volume_fraction, args.folds, cache, mesh, elements), [1.05]
            )
            resolution.append(
                {
                    "mesh": label,
                    "elements": elements,
                    "cells": fine["mesh"]["cells"],
                    "modulus_ratio": fine["modulus_ratio"],
                }
            )

    stretch = np.asarray(curve["stretch"])
    tangent = np.asarray(curve["tangent_modulus"])
    initial = curve["initial_modulus"]
    k_max = int(np.argmax(tangent))
    # Stiffening: the tangent grows from the initial modulus while the ligaments straighten.
    rising = stretch <= stretch[k_max]
    monotone = bool(np.all(np.diff(tangent[rising]) > -1e-6 * abs(tangent[k_max])))
    stiffening = {
        "tangent_at_1": initial,
        "tangent_max": float(tangent[k_max]),
        "stretch_of_tangent_max": float(stretch[k_max]),
        "stiffening_ratio": float(tangent[k_max] / initial),
        "monotone_up_to_max": monotone,
    }
    for s in (1.5, 2.0, 2.5, 3.0):
        k = int(np.argmin(abs(stretch - s)))
        stiffening[f"tangent_at_{s:g}"] = float(tangent[k])

    result = {
        "geometry": case.geometry.model_dump(mode="json"),
        "layout": {
            "serpentine_width": lay.width,
            "gap": lay.gap,
            "pitch": lay.pitch,
            "fold_offset": lay.fold_offset,
            "span": lay.span,
            "volume_fraction": lay.volume_fraction,
        },
        "material": {
            "shear_modulus": curve["shear_modulus"],
            "bulk_modulus": curve["bulk_modulus"],
        },
        "curve": {
            key: curve[key]
            for key in (
                "stretch",
                "nominal_stress",
                "tangent_modulus",
                "W_eff",
                "lateral_stretch",
                "solid_nominal_stress",
            )
        },
        "initial_modulus": initial,
        "solid_initial_modulus": curve["solid_initial_modulus"],
        "solid_initial_modulus_over_mu": curve["solid_initial_modulus"] / curve["shear_modulus"],
        "modulus_ratio": curve["modulus_ratio"],
        "softer_by": 1 / curve["modulus_ratio"],
        "resolution": resolution,
        "stiffening": stiffening,
        "damage_onset": {"stretch": onset, "peak_driving_energy": peaks},
        "statistics": curve["statistics"],
        "wall_seconds": time.perf_counter() - start,
    }
    if onset is not None:
        result["damage_onset"]["W_eff"] = float(np.interp(onset, peaks["stretch"], peaks["W_eff"]))

    print(
        f"serpentine, volume fraction {lay.volume_fraction:.4f}, folds {lay.folds}: "
        f"w = {lay.width:.4f} r, slits {lay.gap:.4f} r, pitch {lay.pitch:.4f} r"
    )
    print(f"{'stretch':>8} {'s/Wc':>12} {'ds/dstretch':>12} {'W_eff/Wc':>12} {'solid s':>10}")
    for s, sig, tm, w, solid in zip(
        *(
            result["curve"][k]
            for k in (
                "stretch",
                "nominal_stress",
                "tangent_modulus",
                "W_eff",
                "solid_nominal_stress",
            )
        )
    ):
        print(f"{s:8.3f} {sig:12.4e} {tm:12.4e} {w:12.4e} {solid:10.4f}")
    print(
        f"solid initial modulus {curve['solid_initial_modulus']:.5f} = "
        f"{result['solid_initial_modulus_over_mu']:.4f} mu (plane strain: 4 mu as K -> inf)"
    )
    for row in resolution:
        print(
            f"modulus ratio {row['modulus_ratio']:.4e} (1/{1 / row['modulus_ratio']:.0f}), "
            f"{row['mesh']}, {row['elements']}, {row['cells']} cells"
        )
    print(
        f"stiffening: tangent {initial:.3e} at 1 -> {stiffening['tangent_max']:.3e} at "
        f"{stiffening['stretch_of_tangent_max']:.2f} (x{stiffening['stiffening_ratio']:.0f}), "
        f"monotone {monotone}"
    )
    if onset is not None:
        print(
            f"peak driving energy reaches Wc at stretch {onset:.3f} "
            f"(W_eff {result['damage_onset']['W_eff']:.4g} Wc)"
        )
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1))
    print(f"wrote {out} ({result['wall_seconds']:.0f} s)")
    ok = curve["modulus_ratio"] < 0.01 and monotone and stiffening["stiffening_ratio"] > 2
    if not ok:
        print("FAILED: the curve does not start over 100 times softer and stiffen", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
