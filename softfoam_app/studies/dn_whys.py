"""Gamma_0 against W_hys over a DN-gel sweep (the source's Gamma ~ W_hys^0.52).

python -m softfoam_app.studies.dn_whys results/sweeps/dn_gamma_whys_small
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from softfoam_app.case.material import DNGel
from softfoam_app.io.plots import read_history
from softfoam_app.materials.dn_gel import hysteresis_energy
from softfoam_app.measure import crack
from softfoam_app.measure.crack import linear_fit
from softfoam_app.scenes.uniaxial import UniaxialLoading, curve


def power_fit(w_hys, gamma, gamma_stderr=None) -> dict:
    """Gamma/(r Wc) = A (W_hys/Wc)^n by least squares in logs: n with its standard error.

    The error of n is that of the log-log regression (from the scatter about the line,
    n - 2 degrees of freedom); with gamma_stderr given, also the error that the fitted
    Gamma_0 uncertainties alone propagate into n (weighted in logs).
    """

    x, y = np.log(np.asarray(w_hys, float)), np.log(np.asarray(gamma, float))
    fit = linear_fit(x, y)
    out = {
        "power": fit["slope"],
        "power_stderr": fit["slope_stderr"],
        "prefactor": float(np.exp(fit["intercept"])),
        "points": fit["points"],
        "source_power": 0.52,
    }
    if gamma_stderr is not None and all(s is not None for s in gamma_stderr):
        sigma = np.asarray(gamma_stderr, float) / np.asarray(gamma, float)  # of log Gamma
        if np.all(sigma > 0):
            weights = 1 / sigma**2
            xm = np.sum(weights * x) / np.sum(weights)
            out["power_stderr_from_gamma_0"] = float(np.sqrt(1 / np.sum(weights * (x - xm) ** 2)))
    return out


SPEED_TOLERANCE = 0.2


def steady_state_fit(summary: dict, folder, tolerance: float = SPEED_TOLERANCE) -> dict:
    """Gamma_0 refitted over the levels whose crack ran at a constant speed through the
    steady window: a level the run called steady whose speed over the window's far half
    differs from that over its near half by more than tolerance (crack.speed_change) is
    set aside as not_steady. On this model's rising R-curve a slowing crack has not
    reached steady state, and its v does not belong to the quasi-static G(v).

    Returns the fit (crack.fracture_energy_fit) with levels: G, v, speed_change, status."""

    levels = []
    for level in summary["levels"]:
        level = dict(level)
        vel = level.get("velocity_fit") or {}
        change = vel.get("speed_change")
        history = Path(folder) / level.get("folder", "") / "history.csv"
        if change is None and level.get("status") == "steady" and history.is_file():
            columns = read_history(history)
            change = crack.speed_change(columns["t"], columns["tip"], vel["window"])
        if level.get("status") == "steady" and change is not None and abs(change - 1.0) > tolerance:
            level["status"] = "not_steady"
        level["speed_change"] = change
        levels.append(level)
    fit = crack.fracture_energy_fit(levels)
    fit["levels"] = [
        {"G": lv["G"], "v": lv.get("v"), "speed_change": lv["speed_change"], "status": lv["status"]}
        for lv in levels
    ]
    return fit


def sweep_report(sweep_json, speed_tolerance: float = SPEED_TOLERANCE) -> dict:
    """From a dn_gamma_whys sweep.json: per point W_hys, theta_T, Gamma_0, process zone and
    the Budiansky-Hutchinson height; the toughening against the point without a 1st
    network (first_network_modulus below 1e-6), and the power fit of Gamma_0 on W_hys.

    Gamma_0 here is steady_state_fit's (levels at a constant speed only, within
    speed_tolerance); the run's own fit is kept as gamma_0_run."""

    sweep = json.loads(Path(sweep_json).read_text())
    base = Path(sweep_json).parent
    rows, second = [], None
    for row in sweep["points"]:
        folder = base / row["folder"] if row.get("folder") else None
        summary = (
            json.loads((folder / "summary.json").read_text())
            if folder and (folder / "summary.json").is_file()
            else None
        )
        if summary is None:
            continue
        material = DNGel.model_validate(
            {k: v for k, v in summary["case"]["material"].items() if k in DNGel.model_fields}
        )
        dn = summary.get("dn_gel", {})
        steady = steady_state_fit(summary, folder, speed_tolerance)
        entry = {
            "point": row["point"],
            "values": row["values"],
            "gamma_0": steady.get("gamma_0"),
            "gamma_0_stderr": steady.get("gamma_0_stderr"),
            "gamma_0_run": summary.get("gamma_0"),
            "levels": steady["levels"],
            "process_zone_height": dn.get("process_zone_height"),
            "budiansky_hutchinson_height": dn.get("budiansky_hutchinson", {}).get("height"),
        }
        if material.first_network_modulus < 1e-6:
            second = entry
            entry["role"] = "second network alone"
        else:
            uni = curve(material, UniaxialLoading())
            entry.update(
                W_hys=hysteresis_energy(material),
                theta_T=uni["theta_T"],
                theta_T_over_theta_e=uni["theta_T_over_theta_e"],
            )
        rows.append(entry)
    fitted = [r for r in rows if r.get("W_hys") and r["gamma_0"]]
    report = {
        "speed_tolerance": speed_tolerance,
        "points": rows,
        "gamma_second_network": second["gamma_0"] if second else None,
    }
    if report["gamma_second_network"]:
        for r in rows:
            if r.get("W_hys") and r["gamma_0"]:
                r["toughening"] = r["gamma_0"] / report["gamma_second_network"]
    report["fit"] = (
        power_fit(
            [r["W_hys"] for r in fitted],
            [r["gamma_0"] for r in fitted],
            [r["gamma_0_stderr"] for r in fitted],
        )
        if len({r["W_hys"] for r in fitted}) >= 2
        else {"status": "fewer than two points with a Gamma_0"}
    )
    return report


def main(argv=None) -> int:
    """python -m softfoam_app.studies.dn_whys SWEEP_FOLDER: the Gamma-W_hys report of a sweep."""

    parser = argparse.ArgumentParser(prog="python -m softfoam_app.studies.dn_whys")
    parser.add_argument("sweep", help="results folder of a dn_gamma_whys sweep (or its sweep.json)")
    parser.add_argument(
        "--speed-tolerance",
        type=float,
        default=SPEED_TOLERANCE,
        help="a steady level's crack speed may change by this fraction from "
        "the near to the far half of the steady window (default "
        f"{SPEED_TOLERANCE}; inf keeps every level the run fitted)",
    )
    args = parser.parse_args(argv)
    path = Path(args.sweep)
    path = path / "sweep.json" if path.is_dir() else path
    report = sweep_report(path, args.speed_tolerance)
    text = json.dumps(report, indent=2)
    (path.parent / "gamma_whys.json").write_text(text + "\n")
    print(text)
    return 0
