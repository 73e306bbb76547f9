"""The fabric-mesh / VHB-tape DN composite (docs/theory/composites.md, 3.1-3.4): 1D shear lag.

Per unit width and per mesh layer (tape thickness H = (b/a) layer thicknesses for a mesh-to-tape
ratio a:b), nominal composite stress s = force / H:

- Stage I, coherent layers, rule of mixtures (3.1): s = (k/H + 3 mu)(Lambda - 1), until the mesh
  force k(Lambda - 1) reaches f*: the peak (3.2), s_peak = (f*/H)(1 + 3 mu H / k).
- Stage II, stick-slip: each mesh rupture adds Delta = 2 lambda_s L_s / D to the stretch at
  the peak stress, lambda_s = alpha f*/(mu H), with the source's fit alpha L_s / D; at fixed
  Lambda the stress drops by Delta (k/H + 3 mu) and reloads with the stage-I slope. The mean
  over a tooth is the plateau (3.4), s_peak - (Delta / 2)(k/H + 3 mu).
- Stage III, fully fragmented: equal islands of reference length l0 (the largest that slides
  over its whole length below f*) under the constant sliding stress tau. At low load an
  island's centre sticks and its ends slide; above that, the whole island slides and its
  mesh force is a fixed tent of peak f_max = k(exp(tau l0 / 2k) - 1) < f*. The
  incompressible neo-Hookean tape carries the rest, the bare tape between islands all of it.
  The tape's reference length balance over a period gives Lambda(s) in closed form
  (docs/scenes/dn_composite.md), up to the tape's strength in the gaps.
Stage II ends where its sawtooth meets the stage-III curve. If s_peak already exceeds the tape
strength, the bare tape over the first mesh crack breaks: the composite fails at the peak.

The sliding stress tau is not given by the source; it follows from the fit alpha L_s / D once
alpha is fixed by the linear shear lag (alpha = 1/6) and D is the 50 mm gauge length:
L_s = (fit / alpha) D and tau = f*/L_s (Eq. 3.3). Both are case values.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from softfoam_app.case.scenes.dn_composite import CASE
from softfoam_app.errors import SolverError
from softfoam_app.io import figures

KPA = 1e-3  # Pa -> kPa


def tape_thickness(ratio: str, layer: float) -> float:
    mesh_layers, tape_layers = (float(x) for x in ratio.split(":"))
    return tape_layers / mesh_layers * layer


# --- the closed forms of the source --------------------------------------------------------


def peak_stress(k: float, f_star: float, mu: float, h: float) -> float:
    """Eq. 3.2."""
    return f_star / h * (1.0 + 3.0 * mu * h / k)


def rupture_increment(f_star: float, mu: float, h: float, fit: float) -> float:
    """Delta lambda = 2 (alpha L_s / D) f*/(mu H): the stretch one mesh rupture adds."""
    return 2.0 * fit * f_star / (mu * h)


def plateau_stress(k: float, f_star: float, mu: float, h: float, fit: float) -> float:
    """Eq. 3.4."""
    return peak_stress(k, f_star, mu, h) - 0.5 * rupture_increment(f_star, mu, h, fit) * (
        k / h + 3.0 * mu
    )


# --- the tape and the stage-III cell ---------------------------------------------------------


def tape_stretch(nominal: float, mu: float) -> float:
    """The uniaxial neo-Hookean stretch at nominal stress s: mu (l - l^-2) = s, l >= 1."""
    from scipy.optimize import brentq

    if nominal <= 0:
        return 1.0
    return brentq(
        lambda x: mu * (x - x**-2) - nominal, 1.0, nominal / mu + 2.0, xtol=1e-14, rtol=1e-14
    )


def _reference_per_force(stretch: float) -> float:
    """G(l) = ln l - (2/3) l^-3: int dF/l(F) = H mu [G] for the neo-Hookean tape."""
    return math.log(stretch) - 2.0 / 3.0 * stretch**-3


class FragmentedCell:
    """One period of the fully fragmented composite: an island in full slip and a bare gap."""

    def __init__(
        self, k: float, mu: float, h: float, tau: float, sample_length: float, f_star: float
    ):
        self.k, self.mu, self.h, self.tau = k, mu, h, tau
        # the longest island that slides over its whole length with its peak force below f*
        longest = 2.0 * k / tau * math.log1p(f_star / k)
        self.islands = math.ceil(sample_length / longest * (1.0 + 1e-12))
        self.island = sample_length / self.islands  # reference length l0
        self.peak_force = k * math.expm1(tau * self.island / (2.0 * k))  # f_max < f*
        self.half_deformed = self.peak_force / tau  # a: the island's deformed half-length

    def stretch(self, nominal: float) -> dict:
        """Overall stretch at nominal stress s, with the state of the period.

        Below the load at which a coherent island centre would carry f_max, the centre of
        each island sticks (mesh and tape at one stretch, as in stage I) and slides only over
        f_c / tau at either end; above it the whole island slides.
        """
        from scipy.optimize import brentq

        force = nominal * self.h
        if force <= 0:
            return {"stretch": 1.0, "gap_stretch": 1.0, "full_slip": False}
        coherent = brentq(
            lambda x: self.k * (x - 1.0) + self.h * self.mu * (x - x**-2) - force,
            1.0,
            1.0 + force / self.k + 1.0,
            xtol=1e-14,
            rtol=1e-14,
        )
        full_slip = self.k * (coherent - 1.0) >= self.peak_force
        centre_force = self.peak_force if full_slip else self.k * (coherent - 1.0)
        centre = tape_stretch((force - centre_force) / self.h, self.mu)  # = coherent if stuck
        gap = tape_stretch(nominal, self.mu)
        half = 0.5 * self.island
        slipping_mesh = self.k / self.tau * math.log1p(centre_force / self.k)  # reference
        stuck = 0.0 if full_slip else max(half - slipping_mesh, 0.0)
        under_slip = (
            self.h * self.mu / self.tau * (_reference_per_force(gap) - _reference_per_force(centre))
        )
        gap_reference = half - stuck - under_slip
        if gap_reference < -1e-12 * half:
            raise SolverError(
                f"stage III at s = {nominal * KPA:.4g} kPa: the tape under an "
                "island is shorter than the island; the shear-lag cell fails"
            )
        deformed = centre * stuck + centre_force / self.tau + gap * max(gap_reference, 0.0)
        return {"stretch": deformed / half, "gap_stretch": gap, "full_slip": bool(full_slip)}


# --- one composition ----------------------------------------------------------------------


def composition_curve(case: CASE, ratio: str) -> dict:
    """The stress-stretch curve of one mesh-to-tape ratio and its summary numbers."""
    from scipy.optimize import brentq

    k, f_star = case.mesh.stiffness, case.mesh.strength
    mu, strength = case.tape.shear_modulus, case.tape.strength
    h = tape_thickness(ratio, case.tape.layer_thickness)
    tau = sliding_stress(case)
    modulus = k / h + 3.0 * mu
    peak = peak_stress(k, f_star, mu, h)
    onset = 1.0 + f_star / k
    increment = rupture_increment(f_star, mu, h, case.sliding.fit)
    drop = increment * modulus
    stretch, stress = [1.0, onset], [0.0, peak]
    result = {
        "ratio": ratio,
        "tape_thickness_mm": h * 1e3,
        "peak_stress_kpa": peak * KPA,
        "damage_stretch": onset,
        "rupture_increment": increment,
        "eq_3_4_plateau_kpa": plateau_stress(k, f_star, mu, h, case.sliding.fit) * KPA,
    }
    if peak >= strength:  # the bare tape over the first mesh crack carries s_peak
        stretch.append(onset)
        stress.append(0.0)
        result.update(
            status="tape ruptures at the first mesh crack",
            ruptures=0,
            plateau_stress_kpa=None,
            failure_stress_kpa=peak * KPA,
            failure_stretch=onset,
        )
        return {**result, "stretch": stretch, "stress": stress}
    cell = FragmentedCell(k, mu, h, tau, case.sliding.sample_length, f_star)

    def stage_iii(s):
        return cell.stretch(s)["stretch"]

    fragmented_at_peak = stage_iii(peak)
    ruptures, at = 0, onset
    low = peak - drop
    while True:  # one tooth: a drop at fixed Lambda, then the stage-I slope back to the peak
        ruptures += 1
        stretch.append(at)
        floor = max(low, 0.0)
        if stage_iii(floor) <= at:
            # the last rupture drops the stress onto the fragmented composite's curve
            s_join = brentq(lambda s: stage_iii(s) - at, floor, peak)
            stress.append(s_join)
            break
        stress.append(low)
        top = at + increment
        if top < fragmented_at_peak:
            stretch.append(top)
            stress.append(peak)
            at = top
            continue
        # the reloading ramp meets the stage-III curve before the peak: stage II ends there
        s_join = brentq(lambda s: low + modulus * (stage_iii(s) - at) - s, low, peak)
        stretch.append(stage_iii(s_join))
        stress.append(s_join)
        break
    full_teeth = ruptures - 1  # teeth that reached the peak again
    plateau = None
    if full_teeth >= 1:
        x = np.array(stretch[1 : 2 + 2 * full_teeth])
        y = np.array(stress[1 : 2 + 2 * full_teeth])
        plateau = float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)) / (x[-1] - x[0]))
    stage_ii_end = stretch[-1]
    for s in np.linspace(stress[-1], strength, case.curves.stage_iii_points)[1:]:
        stretch.append(stage_iii(float(s)))
        stress.append(float(s))
    final = cell.stretch(strength)
    result.update(
        status="tape ruptures in stage III",
        ruptures=ruptures,
        plateau_stress_kpa=None if plateau is None else plateau * KPA,
        stage_ii_end_stretch=stage_ii_end,
        fragmented_stretch_at_peak=fragmented_at_peak,
        islands=cell.islands,
        island_length_mm=cell.island * 1e3,
        island_peak_force=cell.peak_force,
        full_slip_from_stress_kpa=_full_slip_onset(cell, strength) * KPA,
        failure_stress_kpa=strength * KPA,
        failure_stretch=final["stretch"],
        gap_stretch_at_failure=final["gap_stretch"],
    )
    return {**result, "stretch": stretch, "stress": stress}


def _full_slip_onset(cell: FragmentedCell, strength: float) -> float:
    """The nominal stress above which whole islands slide (their centres stop sticking)."""
    from scipy.optimize import brentq

    return brentq(lambda s: 0.5 - cell.stretch(s)["full_slip"], 1.0, strength)


def sliding_stress(case: CASE) -> float:
    if case.sliding.stress is not None:
        return case.sliding.stress
    sliding_zone = case.sliding.fit / case.sliding.shape_factor * case.sliding.sample_length
    return case.mesh.strength / sliding_zone  # Eq. 3.3


def run(case: CASE, folder: Path) -> dict:
    tau = sliding_stress(case)
    curves = [composition_curve(case, ratio) for ratio in case.composite.ratios]
    summary: dict = {
        "status": "done",
        "sliding_stress_kpa": tau * KPA,
        "sliding_zone_mm": case.mesh.strength / tau * 1e3,
        "compositions": [
            {key: value for key, value in c.items() if key not in ("stretch", "stress")}
            for c in curves
        ],
    }
    summary["figures"] = _figures(case, curves)
    for figure in summary["figures"]:
        figures.draw(figure, folder)
    return summary


def _figures(case: CASE, curves: list[dict]) -> list[dict]:
    k, f_star, mu = case.mesh.stiffness, case.mesh.strength, case.tape.shear_modulus
    thickness = [c["tape_thickness_mm"] * 1e-3 for c in curves]
    inverse = np.linspace(0.9 / max(thickness), 1.1 / min(thickness), 200)  # 1/H, 1/m
    h = 1.0 / inverse
    eq_peak = peak_stress(k, f_star, mu, h) * KPA
    eq_plateau = plateau_stress(k, f_star, mu, h, case.sliding.fit) * KPA
    points = [
        (1e-3 / t, c["peak_stress_kpa"], c["plateau_stress_kpa"]) for t, c in zip(thickness, curves)
    ]
    strength_figure = {
        "file": "peak_plateau_vs_inverse_thickness.png",
        "title": "Peak and plateau stress (Fig. 3.10)",
        "x_label": "1 / H (1/mm)",
        "y_label": "nominal stress (kPa)",
        "series": [
            {
                "label": "Eq. 3.2 peak",
                "x": (inverse * 1e-3).tolist(),
                "y": eq_peak.tolist(),
                "style": "b-",
            },
            {
                "label": f"Eq. 3.4 plateau, alpha L_s/D = {case.sliding.fit}",
                "x": (inverse * 1e-3).tolist(),
                "y": eq_plateau.tolist(),
                "style": "r-",
            },
            {
                "label": "computed peak",
                "x": [p[0] for p in points],
                "y": [p[1] for p in points],
                "style": "bo",
            },
            {
                "label": "computed plateau (mean over the stick-slip teeth)",
                "x": [p[0] for p in points if p[2] is not None],
                "y": [p[2] for p in points if p[2] is not None],
                "style": "rs",
            },
            {
                "label": "tape strength",
                "x": [float(inverse[0] * 1e-3), float(inverse[-1] * 1e-3)],
                "y": [case.tape.strength * KPA] * 2,
                "style": "k--",
            },
        ],
    }
    curve_figure = {
        "file": "stress_stretch.png",
        "title": "DN composite, shear-lag model (Fig. 3.11)",
        "x_label": "overall stretch Lambda",
        "y_label": "nominal stress (kPa)",
        "series": [
            {
                "label": c["ratio"],
                "x": list(map(float, c["stretch"])),
                "y": [float(s) * KPA for s in c["stress"]],
                "style": "-",
            }
            for c in curves
        ],
    }
    return [strength_figure, curve_figure]
