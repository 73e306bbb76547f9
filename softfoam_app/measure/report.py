"""`softfoam report DIR`: the per-level table and the fit of a finished results folder
(fracture runs), the G(v) table of a steady-state run, or the scalar results of another
scene."""

from __future__ import annotations

import copy
import json
from pathlib import Path

from softfoam_app.errors import SoftfoamError
from softfoam_app.measure.crack import (
    batch_means,
    far_field_message,
    fracture_energy_fit,
    release_message,
    unsteady_message,
)


def _num(value, fmt: str) -> str:
    if value is not None:
        return format(value, fmt)
    width = "".join(ch for ch in fmt.split(".")[0] if ch.isdigit())
    return "-".rjust(int(width or 0))


def _without_batches(level: dict) -> bool:
    fit = level.get("velocity_fit") or {}
    return "speed_spread" not in fit and bool(fit.get("t_used"))


def with_speed_batches(summary: dict) -> dict:
    """The summary with each level's batch means of v (speed_batches) and the fit's
    gamma_0_speed_error filled in from the fitted tip records where a folder was written
    before they were measured (a copy; the folder is not touched)."""
    if not any(_without_batches(lv) for lv in summary.get("levels") or []):
        return summary
    summary = copy.deepcopy(summary)
    for lv in summary["levels"]:
        if _without_batches(lv):
            fit = lv["velocity_fit"]
            fit.update(batch_means(fit["t_used"], fit["tip_used"]))
    error = fracture_energy_fit(summary["levels"]).get("gamma_0_speed_error")
    if error is not None and summary.get("fit"):
        summary["fit"]["gamma_0_speed_error"] = error
    return summary


def format_summary(summary: dict) -> str:
    if summary.get("scene") == "steady":
        return format_steady(summary)
    if "levels" not in summary:
        return format_scene(summary)
    summary = with_speed_batches(summary)
    lines = [
        f"{'stretch':>8} {'G':>7} {'G_rel':>7} {'status':>17} {'v':>8} {'far/near':>8} "
        f"{'spread':>6} "
        f"{'band':>7} {'steps':>6} {'rejected':>8} {'newton/step':>11} {'wall_s':>7}"
    ]
    for lv in summary["levels"]:
        s = lv["solver"]
        lines.append(
            f"{lv['stretch']:8.3f} {lv['G']:7.3f} {_num(lv.get('G_released'), '7.3f')} "
            f"{lv['status']:>17} {_num(lv.get('v'), '8.4f')} "
            f"{_num((lv.get('velocity_fit') or {}).get('speed_change'), '8.3f')} "
            f"{_num((lv.get('velocity_fit') or {}).get('speed_spread'), '6.3f')} "
            f"{_num(lv.get('band_energy'), '7.4f')} {s['accepted_steps']:6d} "
            f"{s['rejected_steps']:8d} {s['newton_per_accepted_step']:11.2f} "
            f"{lv['wall_seconds']:7.0f}"
        )
    for lv in summary["levels"]:
        if "ruptures" in lv:
            events = lv["ruptures"]
            fitted = lv.get("velocity_fit", {}).get("points", 0)
            times = ", ".join(f"{e['t']:.2f}@{e['x']:.1f}" for e in events[:12])
            lines.append(
                f"stretch {lv['stretch']:.3f}: {len(events)} ruptures (t@x: {times}"
                f"{', ...' if len(events) > 12 else ''}), {fitted} fitted for v"
            )
    for lv in summary["levels"]:
        balance = lv.get("energy_balance")
        if balance:
            lines.append(
                f"stretch {lv['stretch']:.3f}, per unit advance: G_rel {lv['G_released']:.4f} "
                f"= band {lv['band_energy']:.4f} + phase kinetics "
                f"{lv['kinetic_dissipation']:.4f} + viscous {lv['viscous_dissipation']:.4f} "
                + (
                    f"+ 1st network {lv['first_network_dissipation']:.4f} "
                    if lv.get("first_network_dissipation") is not None
                    else ""
                )
                + f"+ rest {balance['rest']:+.4f} ({balance['relative_rest']:+.2%})"
            )
    lines.append(
        "G = W_eff H; G_rel: the strain energy released per unit crack advance over "
        "the steady window (equal to G in a steady state of an elastic strip); "
        "far/near: v over the window's far half / over its near half (1 when "
        "steady); spread: (max - min) / mean of v over four equal stretches of the "
        "window (0 for a crack that runs evenly); rest: the released energy that the "
        "band and the dissipation do not account for (0 in an exact steady state: the "
        "time steps' own error)"
    )
    for lv in summary["levels"]:  # from speed_change: folders made before `unsteady` too
        unsteady = lv.get("v") is not None and unsteady_message(
            (lv.get("velocity_fit") or {}).get("speed_change")
        )
        if unsteady:
            lines.append(f"stretch {lv['stretch']:.3f}: {unsteady}")
        off = lv.get("v") is not None and release_message(lv.get("G"), lv.get("G_released"))
        if off:
            lines.append(f"stretch {lv['stretch']:.3f}: {off}")
        far = far_field_message(lv.get("G"), lv.get("G_far_field"))
        if far:
            lines.append(f"stretch {lv['stretch']:.3f}: {far}")
    fit = summary["fit"]
    if summary.get("gamma_0") is not None:
        lines.append(
            f"Gamma_0 = {summary['gamma_0']:.4f} +- {_num(summary['gamma_0_stderr'], '.4f')} r Wc"
            + (
                f" ({summary['gamma_0_error']:+.1%} against {summary['gamma_bulk_analytic']:.4f}), "
                if summary.get("gamma_0_error") is not None
                else ", "
            )
            + f"slope {summary['slope']:.3f}, from stretches {fit['levels_used']}"
        )
        if fit.get("gamma_0_speed_error") is not None:
            lines.append(
                f"Gamma_0's error from the levels' speeds (batch means over the window): "
                f"+- {fit['gamma_0_speed_error']:.4f} r Wc"
            )
        if fit.get("band_energy_0") is not None:
            lines.append(f"band energy at v -> 0: {fit['band_energy_0']:.4f} r Wc")
        # from the levels, for folders written before the fit carried it too
        released = fit.get("gamma_0_released")
        if released is None:
            released = fracture_energy_fit(summary["levels"]).get("gamma_0_released")
        if released is not None:
            lines.append(
                f"Gamma_0 by the energy the strip released (G_rel against v): {released:.4f} "
                f"r Wc ({released / summary['gamma_0'] - 1:+.1%} against G = W_eff H's)"
            )
    else:
        lines.append(f"no Gamma_0: {fit['status']}")
    mesh = summary["mesh"]
    lines.append(
        f"{mesh['cells']} cells, {mesh['dofs']} dofs, {summary['ranks']} rank(s), "
        f"{summary['wall_seconds']['total']:.0f} s, status {summary['status']}"
    )
    return "\n".join(lines)


def format_steady(summary: dict) -> str:
    """One line per steady state (fast to slow), then the small-v fit and what the strip's
    G tends to as h -> 0 and v -> 0 (its wake column)."""
    lines = [
        f"{'v':>8} {'G':>8} {'G_balance':>9} {'stretch':>8} {'line_phi':>8} "
        f"{'newton':>6} {'start':>24}"
    ]
    for pt in summary.get("points", []):
        lines.append(
            f"{pt['v']:8.4g} {pt['G']:8.4f} {_num(pt.get('G_balance'), '9.4f')} "
            f"{pt['stretch']:8.4f} {_num(pt.get('wake_line_phi'), '8.4f')} "
            f"{pt['newton_iterations']:6d} {pt.get('start', ''):>24}"
        )
    lines.append(
        "G = W_eff H; G_balance: the wake's energy + dissipation / v (equal to G in an exact "
        "steady state); line_phi: phi on the wake's crack line"
    )
    fit = summary.get("fit")
    if fit:
        lines.append(
            f"Gamma_0 = {fit['gamma_0']:.4f} r Wc (the line through the "
            f"{len(fit['speeds'])} slowest points), slope {fit['slope']:.3f}"
        )
    limit = summary.get("strip_limit") or {}
    if "gamma_0" in limit:
        lines.append(
            f"this strip's G at v -> 0, h -> 0 (its wake column): {limit['gamma_0']:.4f} r Wc; "
            f"the 1D profile's (an infinitely tall strip's): "
            f"{summary['gamma_bulk_analytic']:.4f}"
        )
    elif "error" in limit:
        lines.append(f"no wake column for this strip: {limit['error']}")
    if summary.get("status") != "done":
        lines.append(f"status {summary.get('status')}: {summary.get('message', '')}".rstrip(": "))
    mesh, cont = summary.get("mesh"), summary.get("continuation")
    if mesh and cont:
        lines.append(
            f"{mesh['cells']} cells, {mesh['dofs']} dofs, {summary['ranks']} rank(s), "
            f"{cont['newton_iterations']} Newton iterations, {cont['transient_starts']} "
            f"transient start(s), {summary['seconds']['total']:.0f} s, status {summary['status']}"
        )
    return "\n".join(lines)


def format_scene(summary: dict) -> str:
    """A scene without fracture levels (a material point, a chain, a neck): its scalar
    results, one a line; lists and tables stay in summary.json."""
    skip = {"softfoam_summary_version", "scene", "case", "versions"}
    lines = [f"scene {summary.get('scene', '?')}: status {summary.get('status', '?')}"]
    for key, value in summary.items():
        if key in skip or key == "status":
            continue
        if isinstance(value, bool) or isinstance(value, (int, float, str)):
            lines.append(f"{key}: {format(value, '.6g') if isinstance(value, float) else value}")
    total = (summary.get("wall_seconds") or {}).get("total")
    if total is not None:
        lines.append(f"{total:.1f} s")
    lines.append("lists, tables and figures: summary.json in the same folder")
    return "\n".join(lines)


def report(folder: str) -> str:
    path = Path(folder) / "summary.json"
    try:
        summary = json.loads(path.read_text())
    except OSError as exc:
        raise SoftfoamError(f"{path}: cannot read ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise SoftfoamError(f"{path}: not valid JSON ({exc})") from None
    return format_summary(summary)
