"""One steady-state case: mesh -> moving-frame model -> continuation -> summary.json.

Each point is one steady state; the next starts from a linear extrapolation of the last
two (state and parameter) in the continuation variable, and falls back on the
moving-frame transient when the direct solve fails.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from mpi4py import MPI

from softfoam_app import log
from softfoam_app.geometry.cache import build_domain
from softfoam_app.io import figures, results
from softfoam_app.materials.closed_form import (
    bulk_fracture_energy,
    slow_crack_limit,
    stretch_for_energy,
    uniaxial_state,
)
from softfoam_app.models.steady import SteadyModel
from softfoam_app.solve.steady import BorderedNewton, NoSteadyState, guess_stretch, start


def _G(case, stretch: float) -> float:
    mat = case.material
    return (
        uniaxial_state(stretch, mat.shear_modulus, mat.bulk_modulus)["energy_density"]
        * case.geometry.height
    )


def strip_limit(case, height: float | None = None) -> dict:
    """The model's G at v -> 0 on this strip (closed_form.slow_crack_limit): what the
    steady states converge to as h -> 0 and v -> 0, below the 1D profile's
    gamma_bulk_analytic by what the finite opening leaves unbroken on the line. A
    material whose column is not found gets {"error": why}, not a failed run. `height`:
    the same material on a strip of that height instead of the case's."""
    mat = case.material
    try:
        limit = slow_crack_limit(
            height or case.geometry.height,
            mat.shear_modulus,
            mat.bulk_modulus,
            mat.fracture_energy_density,
            mat.kappa,
        )
    except (RuntimeError, ValueError) as exc:
        return {"error": str(exc)}
    keys = ("gamma_0", "stretch", "line_phi", "traction", "crack_energy", "strain_energy")
    return {k: limit[k] for k in keys}


def solve_points(case, comm: MPI.Comm = MPI.COMM_WORLD, domain=None, on_point=None) -> dict:
    """Every steady state of case.steady, fastest (highest G) first. Returns the points
    and the statistics; raises NoSteadyState where none is found."""
    steady, mat = case.steady, case.material
    t0 = time.perf_counter()
    domain = domain or build_domain(case, comm)
    model = SteadyModel(domain, case)
    newton = BorderedNewton(model)
    setup = time.perf_counter() - t0
    speed_mode = steady.mode == "speed"
    values = sorted(steady.speeds if speed_mode else steady.hold_G, reverse=True)
    points, history = [], []  # history: (value, parameter, state) of converged points
    for index, value in enumerate(values):
        t_point = time.perf_counter()
        before = dict(newton.stats)
        if speed_mode:
            model.v.value = value
        else:
            stretch = stretch_for_energy(
                value / case.geometry.height, mat.shear_modulus, mat.bulk_modulus
            )
            newton.stretch = stretch
            model.set_stretch(stretch)
        how, info = "continuation", {}
        if history:
            ok, substeps = _continue(newton, model, case, history, value, speed_mode)
            info = {"continuation_substeps": substeps}
            if not ok:
                how = "transient"
                (v1, p1, w1) = history[-1]
                _set_value(newton, model, case, value, speed_mode)
                model.w.x.array[:] = w1
                newton.set_parameter(p1)
                info.update(newton.pseudo_transient())
                ok = info["converged"] and _plausible(newton, speed_mode)
        else:
            how = "transient from the guess"
            if speed_mode:
                info = start(newton, value, guess_stretch(case, value))
                ok = info["converged"] and _plausible(newton, speed_mode)
            else:
                info = _start_at_G(newton, model, case, value, history)
                ok = False
                if history:
                    ok, substeps = _continue(newton, model, case, history, value, speed_mode)
                    info["continuation_substeps"] = substeps
                    ok = ok and _plausible(newton, speed_mode)
        if not ok:
            what = f"v = {value:g}" if speed_mode else f"G = {value:g} r Wc"
            slowest = min(history, key=lambda h: h[0]) if history else None
            hint = (
                ""
                if speed_mode
                else " (the speed-given start did not converge)"
                if slowest is None
                else f": below the arrest threshold (the slowest steady crack reached has "
                f"G = {slowest[0]:.4f} r Wc at v = {slowest[1]:.3g} r m Wc)"
            )
            raise NoSteadyState(
                f"steady: no steady crack found at {what}{hint}; "
                f"{newton.stats['newton_iterations'] - before['newton_iterations']}"
                f" Newton iterations ({how})"
            )
        v = float(model.v.value)
        stretch = newton.stretch
        point = {
            "v": v,
            "stretch": stretch,
            "G": _G(case, stretch),
            "start": how,
            **{k: newton.stats[k] - before[k] for k in newton.stats},
            **{k: val for k, val in info.items() if k != "newton_iterations"},
            "wall_seconds": time.perf_counter() - t_point,
        }
        point.update(model.measure())
        points.append(point)
        history.append((value, newton.get_parameter(), model.w.x.array.copy()))
        log.info(
            f"steady {index + 1}/{len(values)}: v = {v:.4g}, G = {point['G']:.5f} "
            f"(balance {point['G_balance']:.5f}), stretch {stretch:.5f}, "
            f"{point['newton_iterations']} Newton, {how}, {point['wall_seconds']:.1f} s"
        )
        if on_point:
            on_point(points)
    return {
        "points": points,
        "setup_seconds": setup,
        "model": model,
        "domain": domain,
        "totals": dict(newton.stats),
    }


def _set_value(newton, model, case, value: float, speed_mode: bool) -> None:
    """Set the given quantity: the speed, or the stretch of the given G."""
    mat = case.material
    if speed_mode:
        model.v.value = value
        return
    newton.stretch = stretch_for_energy(
        value / case.geometry.height, mat.shear_modulus, mat.bulk_modulus
    )
    model.set_stretch(newton.stretch)


MAX_SUBSTEP_DEPTH = 8


def _continue(newton, model, case, history, value, speed_mode, depth=0) -> tuple[bool, int]:
    """Newton at value from the secant predictor through the last two converged points;
    a failure solves halfway first (geometric mean of speeds, mean of G), then retries.
    Intermediate states join history (the predictor), not the reported points.
    Returns (converged, intermediate solves)."""
    (v1, p1, w1) = history[-1]
    _set_value(newton, model, case, value, speed_mode)
    if len(history) > 1:
        (v0, p0, w0) = history[-2]
        s = (value - v1) / (v1 - v0)
        model.w.x.array[:] = w1 + s * (w1 - w0)
        mu = p1 + s * (p1 - p0)
    else:
        model.w.x.array[:] = w1
        mu = p1
    if not speed_mode:
        mu = max(mu, 1e-3 * p1)
    newton.set_parameter(mu)
    ok, its, _ = newton.solve()
    if ok and _plausible(newton, speed_mode):
        return True, 0
    if depth >= MAX_SUBSTEP_DEPTH:
        return False, 0
    middle = float(np.sqrt(value * v1)) if speed_mode else 0.5 * (value + v1)
    ok, n = _continue(newton, model, case, history, middle, speed_mode, depth + 1)
    if not ok:
        return False, n + 1
    history.append((middle, newton.get_parameter(), model.w.x.array.copy()))
    ok, m = _continue(newton, model, case, history, value, speed_mode, depth + 1)
    return ok, n + m + 1


def _plausible(newton, speed_mode: bool) -> bool:
    """A converged state that is a crack: positive speed, stretch above 1."""
    if speed_mode:
        return newton.stretch > 1.0
    return float(newton.model.v.value) > 0.0


def _start_at_G(newton, model, case, G, history) -> dict:
    """G given: a steady state at a guessed speed first (the stretch solved for, which
    the transient holds more robustly), then the parameter switched to v; the caller
    continues in G from there to the asked G."""
    mat = case.material
    gamma = bulk_fracture_energy(mat.fracture_energy_density, mat.kappa)
    v_guess = max((G / (1.25 * gamma) - 1) / 0.2, 0.3)
    newton.mode = "speed"
    try:
        info = start(newton, v_guess, guess_stretch(case, v_guess))
    finally:
        newton.mode = "G"
    if info["converged"]:
        history.append((_G(case, newton.stretch), v_guess, model.w.x.array.copy()))
    return info


def run_steady(case, folder: Path, comm: MPI.Comm = MPI.COMM_WORLD) -> dict:
    """Solve the case's steady states into folder (the runner holds its lock)."""
    t0 = time.perf_counter()
    results.prepare_folder(folder, case.model_dump(mode="json"), comm, fresh=True)
    mat = case.material
    # kappa = Wc r^2 already carries r: 2 sqrt(2 kappa Wc) int sqrt(1 - g) = 2.0268 r Wc
    gamma = bulk_fracture_energy(mat.fracture_energy_density, mat.kappa)
    summary = {
        "softfoam_summary_version": 1,
        "scene": "steady",
        "versions": results.versions(),
        "case": case.model_dump(mode="json"),
        "ranks": comm.size,
        "units": "lengths in r, energies in Wc, time in 1/(m Wc); Gamma in r Wc",
        "gamma_bulk_analytic": gamma,
        "strip_limit": strip_limit(case),
        "status": "running",
        "points": [],
    }

    def write(points):
        summary["points"] = points
        results.write_json_atomic(folder / "summary.json", summary, comm)

    try:
        result = solve_points(case, comm, on_point=write)
    except NoSteadyState as exc:
        summary["status"] = "no_steady_state"
        summary["message"] = str(exc)
        summary["seconds"] = time.perf_counter() - t0
        results.write_json_atomic(folder / "summary.json", summary, comm)
        raise
    model, points = result["model"], result["points"]
    summary.update(
        {
            "status": "done",
            "mesh": {
                "file": str(result["domain"].mesh_file),
                "cells": model.base.num_cells(),
                "dofs": model.base.num_dofs(),
            },
            "tip_x": model.tip_x,
            "points": points,
            "G": [p["G"] for p in points],
            "v": [p["v"] for p in points],
            "continuation": {
                **result["totals"],
                "points": len(points),
                "transient_starts": sum(p["start"] != "continuation" for p in points),
            },
            "seconds": {"setup": result["setup_seconds"], "total": time.perf_counter() - t0},
        }
    )
    summary["fit"] = linear_fit(points)
    summary["figures"] = [g_of_v_figure(summary)]
    if comm.rank == 0:  # a finished run is never failed by its figure
        try:
            (folder / "figures").mkdir(exist_ok=True)
            figures.draw(summary["figures"][0], folder / "figures")
        except (OSError, ValueError) as exc:
            log.warn(f"figure not drawn: {exc}")
    results.write_json_atomic(folder / "summary.json", summary, comm)
    log.info(
        f"steady: {len(points)} points in {summary['seconds']['total']:.1f} s; results in {folder}"
    )
    return summary


def g_of_v_figure(summary: dict) -> dict:
    """G against v of the steady states, the small-v line and the strip's own v -> 0
    value (its wake column), in the scenes' stored-figure form (`softfoam plot` redraws
    it from summary.json)."""
    pts = sorted(summary["points"], key=lambda p: p["v"])
    v_max = pts[-1]["v"]
    series = [
        {
            "label": "steady states",
            "x": [p["v"] for p in pts],
            "y": [p["G"] for p in pts],
            "style": "ko-",
        },
    ]
    fit = summary.get("fit")
    if fit:
        v_fit = max(fit["speeds"])
        series.append(
            {
                "label": f"line through the slowest: Gamma_0 = {fit['gamma_0']:.4f}",
                "x": [0.0, v_fit],
                "y": [fit["gamma_0"], fit["gamma_0"] + fit["slope"] * v_fit],
                "style": "b--",
            }
        )
    limit = (summary.get("strip_limit") or {}).get("gamma_0")
    if limit:
        series.append(
            {
                "label": f"this strip at v, h -> 0 (wake column): {limit:.4f}",
                "x": [0.0, v_max],
                "y": [limit, limit],
                "style": "g:",
            }
        )
    gamma = summary["gamma_bulk_analytic"]
    series.append(
        {"label": f"1D profile: {gamma:.4f}", "x": [0.0, v_max], "y": [gamma, gamma], "style": "k:"}
    )
    return {
        "file": "G_v.png",
        "title": f"{summary['case']['name']}: steady states",
        "x_label": "v / (r m Wc)",
        "y_label": "G / (r Wc)",
        "series": series,
    }


def linear_fit(points, slowest: int = 3) -> dict | None:
    """G = Gamma_0 + c v through the slowest points (the small-v shape, not the fit's
    purpose: the steady G(v) reaches small v directly)."""
    pts = sorted(points, key=lambda p: p["v"])[:slowest]
    if len(pts) < 2:
        return None
    v = np.array([p["v"] for p in pts])
    G = np.array([p["G"] for p in pts])
    slope, intercept = np.polyfit(v, G, 1)
    return {"gamma_0": float(intercept), "slope": float(slope), "speeds": v.tolist()}
