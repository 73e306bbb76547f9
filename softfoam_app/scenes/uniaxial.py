"""Homogeneous incompressible uniaxial tension of the DN gel (docs/theory/dn_gel.md, Fig. 5.8).

A material point, no mesh: F = diag(l, l^-1/2, l^-1/2), I1 = l^2 + 2/l, nominal stress
s = 2 (l - l^-2) (d mu1/2 + dW2nd/dI1), with d = dmg(max I1 - 3) following the history on
loading and frozen at its turning value on unloading. One curve per 2nd-network modulus
(family), so one run draws the whole Fig. 5.8 set. Per curve it reports the yield (the
loading curve's peak), the plateau of the Maxwell construction at the yield stress between
the intact (d = 1) and fully damaged (d = 0) branches, theta_T / theta_e, and W_hys twice:
the area between loading and unloading (trapezoids over the sampled curves) and the
dissipated work of the damage, int W1st(xi) (-d dmg) (scipy quad), which an exact energy
balance makes equal.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from softfoam_app.case.material import DNGel
from softfoam_app.case.scenes.uniaxial import CASE, UniaxialLoading
from softfoam_app.io import figures
from softfoam_app.materials import dn_gel as law


def _branch_stretch(material: DNGel, d: float, stress: float) -> float | None:
    """The stretch at which the branch of constant damage d carries the nominal stress."""
    from scipy.optimize import brentq

    mu2, c2, c3 = material.yeoh

    def excess(s):
        return law.uniaxial_stress(s, d, material.first_network_modulus, mu2, c2, c3) - stress

    hi = 2.0
    while excess(hi) < 0:
        hi *= 2
        if hi > 1e6:
            return None
    return float(brentq(excess, 1.0, hi, xtol=1e-13))


def _loading_stress(material: DNGel, stretch):
    mu2, c2, c3 = material.yeoh
    d = material.damage(law.uniaxial_invariant(stretch) - 3)
    return law.uniaxial_stress(stretch, d, material.first_network_modulus, mu2, c2, c3)


def _turning_stretch(material: DNGel, loading: UniaxialLoading) -> float:
    if loading.max_stretch is not None:
        return loading.max_stretch
    from scipy.optimize import brentq

    final = law.uniaxial_stretch(material.damage_final_value)
    peak = law.uniaxial_peak(
        material.first_network_modulus,
        *material.yeoh,
        material.damage_onset_value,
        material.damage_final_value,
        material.damage_shape,
    )
    start = final if peak is not None else 1.0
    if _loading_stress(material, start) >= loading.max_stress:
        return start
    hi = 2 * start
    while _loading_stress(material, hi) < loading.max_stress:
        hi *= 2
    return float(
        brentq(lambda s: _loading_stress(material, s) - loading.max_stress, start, hi, xtol=1e-12)
    )


def curve(material: DNGel, loading: UniaxialLoading) -> dict:
    """One loading-unloading curve and its measures (plain floats and lists)."""
    from scipy.integrate import quad

    mu1 = material.first_network_modulus
    mu2, c2, c3 = material.yeoh
    onset, final = material.damage_onset_value, material.damage_final_value
    turn = _turning_stretch(material, loading)
    kinks = [law.uniaxial_stretch(x) for x in (onset, final)]
    stretch = np.unique(
        np.concatenate(
            [np.linspace(1.0, turn, loading.points), [k for k in kinks if 1.0 < k < turn]]
        )
    )
    xi = law.uniaxial_invariant(stretch) - 3
    history = np.maximum.accumulate(xi)  # monotone loading: the history maximum is xi
    d_load = material.damage(history)
    s_load = law.uniaxial_stress(stretch, d_load, mu1, mu2, c2, c3)
    xi_turn = float(xi[-1])
    d_turn = float(material.damage(xi_turn))
    s_unload = law.uniaxial_stress(stretch, d_turn, mu1, mu2, c2, c3)  # same stretches

    work_in = float(np.trapezoid(s_load, stretch))
    stored = float(law.elastic_energy(xi_turn + 3, d_turn, mu1, mu2, c2, c3))
    dissipated, _ = quad(
        lambda x: law.first_network_energy(x + 3, mu1) * -float(material.damage_slope(x)),
        onset,
        max(onset, min(xi_turn, final)),
        epsabs=1e-14,
        epsrel=1e-12,
        limit=200,
    )
    area = float(np.trapezoid(s_load - s_unload, stretch)) if loading.unload else None

    result: dict = {
        "second_network_modulus": mu2,
        "damage_onset": onset,
        "damage_final": final,
        "turning_stretch": float(turn),
        "damage_at_turn": d_turn,
        "W_hys_area": area,
        "W_hys_damage_integral": float(dissipated),
        "W_hys_energy_balance": work_in - stored,
        "W_hys_relative_difference": (
            abs(area - dissipated) / dissipated if area is not None and dissipated > 0 else None
        ),
        "yield_stress": None,
        "yield_stretch": None,
        "intact_stretch": None,
        "damaged_stretch": None,
        "theta_e": None,
        "theta_T": None,
        "theta_T_over_theta_e": None,
        "plateau_reached": None,
    }
    peak = law.uniaxial_peak(mu1, mu2, c2, c3, onset, final, material.damage_shape)
    if peak is not None:
        yield_stress, yield_stretch = peak
        intact = _branch_stretch(material, 1.0, yield_stress)
        damaged = _branch_stretch(material, 0.0, yield_stress)
        result.update(
            yield_stress=yield_stress,
            yield_stretch=yield_stretch,
            intact_stretch=intact,
            damaged_stretch=damaged,
            theta_e=intact - 1,
        )
        if damaged is not None:
            result.update(
                theta_T=damaged - intact,
                theta_T_over_theta_e=(damaged - intact) / (intact - 1),
                plateau_reached=bool(turn >= damaged),
            )
    result["_curves"] = (stretch, s_load, s_unload if loading.unload else None, xi, d_load)
    return result


def _thin(values: np.ndarray, most: int = 600) -> list[float]:
    """At most about `most` evenly strided samples, always with the last one."""
    step = max(1, int(np.ceil(len(values) / most)))
    index = np.unique(np.append(np.arange(0, len(values), step), len(values) - 1))
    return [float(v) for v in values[index]]


def run(case: CASE, folder: Path) -> dict:
    moduli = case.second_network_moduli or [case.material.second_network_modulus]
    results, stress_series, damage_series = [], [], []
    for index, mu2 in enumerate(moduli):
        material = case.material_of(mu2)
        result = curve(material, case.loading)
        stretch, s_load, s_unload, xi, d_load = result.pop("_curves")
        color = f"C{index % 10}"
        stress_series.append(
            {
                "label": f"mu2 = {mu2:g}",
                "x": _thin(stretch),
                "y": _thin(s_load),
                "style": f"{color}-",
            }
        )
        if s_unload is not None:
            stress_series.append(
                {
                    "label": None,
                    "x": _thin(stretch[::-1]),
                    "y": _thin(s_unload[::-1]),
                    "style": f"{color}--",
                }
            )
        if result["theta_T"] is not None:  # the plateau of the Maxwell construction
            stress_series.append(
                {
                    "label": None,
                    "x": [result["intact_stretch"], result["damaged_stretch"]],
                    "y": [result["yield_stress"]] * 2,
                    "style": f"{color}:",
                }
            )
        damage_series.append(
            {"label": f"mu2 = {mu2:g}", "x": _thin(xi), "y": _thin(d_load), "style": f"{color}-"}
        )
        results.append(result)
    mu1 = case.material.first_network_modulus
    figs = [
        {
            "file": "stress_stretch.png",
            "title": "DN gel, uniaxial tension (loading -, unloading --, plateau :)",
            "x_label": "stretch",
            "y_label": f"nominal stress / mu1 (mu1 = {mu1:g})",
            "series": [dict(s, y=[v / mu1 for v in s["y"]]) for s in stress_series],
        },
        {
            "file": "damage.png",
            "title": "1st-network damage along the loading",
            "x_label": "max I1 - 3",
            "y_label": "dmg",
            "series": damage_series,
        },
    ]
    for figure in figs:
        figures.draw(figure, folder)
    thetas = [r["theta_T"] for r in results if r["theta_T"] is not None]
    yields = [r["yield_stress"] for r in results if r["yield_stress"] is not None]
    return {
        "status": "done",
        "curves": results,
        "transformation_strain_range": [min(thetas), max(thetas)] if thetas else None,
        "yield_stress_range": [min(yields), max(yields)] if yields else None,
        "figures": figs,
    }
