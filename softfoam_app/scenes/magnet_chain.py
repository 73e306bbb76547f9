"""The magnet-chain DN composite (docs/theory/composites.md, Eqs. 4.1-4.8): N unit cells in series.

Each cell is a pair of dipoles in parallel with a neo-Hookean matrix spring; in units of the
contact-free magnetic stress 3 mu0 m^2 / (2 pi A L^4) an open cell at stretch lambda carries

    s(lambda) = c (lambda - 1/2)^-4 + alpha (lambda - lambda^-2),

c the cell's link strength (1 for identical magnets), so a closed link (lambda = 1, magnets
rigid) holds any stress up to its contact attraction 16 c. For alpha < 128 c / 3, s falls from
16 c to one trough and then rises: the cell law is non-monotonic, which makes the chain jump.

The overall stretch Lambda is imposed. Cells in series carry the same stress; with M open,
N Lambda = (N - M) + sum of the open stretches (Eq. 4.7). Equilibria kept along the path:
- one open cell (the others rigid) is stable on its whole curve, falling part included;
- two or more open cells are stable only all on their rising parts (a cell on a falling part
  in series with a positive-stiffness neighbour snaps), so the common stress s solves
  sum_i lambda_i^+(s) = N Lambda - (N - M), lambda_i^+ the rising-branch inverse (brentq).
Loading: a closed link opens when s reaches its contact attraction and the stress drops at
fixed Lambda to the next branch. Unloading: the open cells relax until the first reaches its
trough, which then snaps shut at fixed Lambda. Every event is located exactly (Lambda is an
explicit function of s on a branch), so jumps are vertical segments of the path.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from softfoam_app.case.scenes.magnet_chain import CASE, Chain, Loading
from softfoam_app.errors import SolverError
from softfoam_app.io import figures

CONTACT = 16.0  # (1 - 1/2)^-4: the contact attraction of a unit-strength link


# --- the cell law ------------------------------------------------------------------------


def cell_stress(stretch, alpha: float, strength=1.0):
    """s(lambda) of an open cell (Eq. 4.4), dimensionless."""
    stretch = np.asarray(stretch, dtype=float)
    return strength * (stretch - 0.5) ** -4 + alpha * (stretch - stretch**-2)


def cell_energy(stretch, alpha: float, strength=1.0):
    """U(lambda) = integral of s from 1 to lambda: the energy stored in an opened cell."""
    stretch = np.asarray(stretch, dtype=float)
    magnetic = strength * (8.0 - (stretch - 0.5) ** -3) / 3.0
    elastic = alpha * (stretch**2 / 2.0 + 1.0 / stretch - 1.5)
    return magnetic + elastic


def trough_stretch(alpha: float, strength: float = 1.0) -> float:
    """The one minimum of s on lambda > 1: ds/dlambda = 0."""
    from scipy.optimize import brentq

    def slope(x):
        return -4.0 * strength * (x - 0.5) ** -5 + alpha * (1.0 + 2.0 * x**-3)

    if slope(1.0) >= 0:
        raise SolverError(
            f"chain.alpha = {alpha} >= 128 c / 3 for a link of strength {strength}:"
            " the cell law does not soften, there is no plateau"
        )
    upper = 2.0
    while slope(upper) < 0:
        upper *= 2.0
    return brentq(slope, 1.0, upper, xtol=1e-14, rtol=1e-14)


def rising_stretch(stress: float, alpha: float, strength: float, trough: float) -> float:
    """lambda^+(s): the stretch on the rising part of s(lambda), s >= s(trough)."""
    from scipy.optimize import brentq

    low_stress = float(cell_stress(trough, alpha, strength))
    if stress <= low_stress:
        return trough
    upper = max(stress / alpha + 1.0, trough) + 1.0  # s(lambda) >= alpha (lambda - 1)
    return brentq(
        lambda x: float(cell_stress(x, alpha, strength)) - stress,
        trough,
        upper,
        xtol=1e-13,
        rtol=1e-14,
    )


def _rising_newton(
    stress: float, alpha: float, strength: float, trough: float, guess: float | None
) -> float:
    """lambda^+(s) by Newton kept inside a shrinking bracket (plain floats: called often)."""
    low, high = trough, max(stress / alpha + 1.0, trough) + 1.0  # s >= alpha (lambda - 1)
    if strength * (trough - 0.5) ** -4 + alpha * (trough - trough**-2) >= stress:
        return trough
    x = guess if guess is not None and low < guess < high else high
    for _ in range(200):
        residual = strength * (x - 0.5) ** -4 + alpha * (x - x**-2) - stress
        if residual < 0:
            low = x
        else:
            high = x
        slope = -4.0 * strength * (x - 0.5) ** -5 + alpha * (1.0 + 2.0 * x**-3)
        step = x - residual / slope if slope > 0 else -1.0
        x_new = step if low < step < high else 0.5 * (low + high)
        if abs(x_new - x) <= 1e-14 * x_new or high - low <= 1e-14 * high:
            return x_new
        x = x_new
    return x


# --- the chain ---------------------------------------------------------------------------


class _Chain:
    """The open set and the equilibrium of the chain at an imposed overall stretch."""

    def __init__(self, alpha: float, strengths: np.ndarray):
        self.alpha = alpha
        self.strengths = strengths
        self.n = len(strengths)
        self.troughs = np.array([trough_stretch(alpha, c) for c in strengths])
        self.trough_stress = cell_stress(self.troughs, alpha, strengths)
        self.open: list[int] = []
        self._solved: dict[float, float] = {}
        self._guess: dict[float, float] = {}  # the last solution: a warm start

    def stretch_at(self, stress: float) -> float:
        """Lambda(s) with two or more open cells, all on their rising parts."""
        total = 0.0
        for i in self.open:  # identical links share one solve (the cache is keyed by c)
            key = float(self.strengths[i])
            if key not in self._solved:
                self._solved[key] = _rising_newton(
                    stress, self.alpha, key, self.troughs[i], self._guess.get(key)
                )
                self._guess[key] = self._solved[key]
            total += self._solved[key]
        self._solved.clear()
        return (total + self.n - len(self.open)) / self.n

    def lowest_stress(self) -> float:
        """Below this stress an open cell is past its trough: the all-rising state ends."""
        return max(self.trough_stress[i] for i in self.open)

    def stress_at(self, overall: float) -> float:
        """The common stress at overall stretch Lambda for the current open set."""
        from scipy.optimize import brentq

        if len(self.open) == 1:  # the others rigid: the open cell takes all the extension
            i = self.open[0]
            return float(
                cell_stress(self.n * overall - (self.n - 1), self.alpha, self.strengths[i])
            )
        low = self.lowest_stress()
        if self.stretch_at(low) > overall + 1e-12:
            raise SolverError(
                f"no stable state with {len(self.open)} open cells at "
                f"Lambda = {overall:.6g} (an opened cell would sit on the "
                f"falling part of its law; alpha = {self.alpha} is too large)"
            )
        target = self.n * overall - (self.n - len(self.open))
        high = self.alpha * target + CONTACT * float(self.strengths.max())
        return brentq(lambda s: self.stretch_at(s) - overall, low, high, xtol=1e-13, rtol=1e-14)


def _strengths(chain: Chain) -> np.ndarray:
    if chain.strength_scatter == 0:
        return np.ones(chain.cells)
    rng = np.random.default_rng(chain.seed)
    return 1.0 + chain.strength_scatter * rng.uniform(-1.0, 1.0, chain.cells)


def equilibrium_path(chain: Chain, loading: Loading) -> dict:
    """Quasi-static loading (and unloading) path: Lambda, s, open count, and the events."""
    model = _Chain(chain.alpha, _strengths(chain))
    n = model.n
    closed = sorted(range(n), key=lambda i: model.strengths[i])  # weakest opens first
    points: list[tuple[float, float, int]] = [(1.0, 0.0, 0)]
    opens, closes = [], []

    def record(overall, stress):
        points.append((float(overall), float(stress), len(model.open)))

    first = closed.pop(0)
    record(1.0, CONTACT * model.strengths[first])  # stage I: rigid links, a vertical rise
    model.open.append(first)
    opens.append(
        {"stretch": 1.0, "stress": CONTACT * float(model.strengths[first]), "open_after": 1}
    )
    grid = np.linspace(1.0, loading.max_stretch, loading.steps)
    for overall in grid[1:]:
        while closed:  # open every link whose contact attraction the stress reaches first
            threshold = CONTACT * float(model.strengths[closed[0]])
            if len(model.open) == 1:
                i = model.open[0]
                stretch = rising_stretch(
                    threshold, chain.alpha, model.strengths[i], model.troughs[i]
                )
                event = (stretch + n - 1) / n
            else:
                event = model.stretch_at(threshold)
            if event > overall:
                break
            record(event, threshold)
            model.open.append(closed.pop(0))
            after = model.stress_at(event)
            record(event, after)
            opens.append(
                {
                    "stretch": event,
                    "stress": threshold,
                    "stress_after": after,
                    "open_after": len(model.open),
                }
            )
        record(overall, model.stress_at(overall))
    loading_end = len(points)
    if loading.unload:
        for overall in grid[::-1][1:]:
            while len(model.open) > 1:  # the cell with the highest trough snaps shut first
                low = model.lowest_stress()
                event = model.stretch_at(low)
                if event < overall:
                    break
                record(event, low)
                shut = max(model.open, key=lambda i: model.trough_stress[i])
                model.open.remove(shut)
                closed.append(shut)
                after = model.stress_at(event)
                record(event, after)
                closes.append(
                    {
                        "stretch": event,
                        "stress": low,
                        "stress_after": after,
                        "open_after": len(model.open),
                    }
                )
                too_strong = [i for i in closed if CONTACT * model.strengths[i] < after]
                if too_strong:
                    raise SolverError(
                        f"after a link snapped shut at Lambda = {event:.6g} the "
                        f"stress {after:.6g} exceeds a closed link's attraction"
                    )
            record(overall, model.stress_at(overall))
        record(1.0, 0.0)  # stage I unloading at Lambda = 1
    stretch, stress, open_count = (np.array(c) for c in zip(*points))
    return {
        "stretch": stretch,
        "stress": stress,
        "open": open_count,
        "loading_end": loading_end,
        "opens": opens,
        "closes": closes,
        "strengths": model.strengths,
        "troughs": model.troughs,
        "trough_stress": model.trough_stress,
    }


def _trapezoid(x: np.ndarray, y: np.ndarray) -> float:
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def run(case: CASE, folder: Path) -> dict:
    chain, loading = case.chain, case.loading
    path = equilibrium_path(chain, loading)
    stretch, stress, split = path["stretch"], path["stress"], path["loading_end"]
    work_in = _trapezoid(stretch[:split], stress[:split])
    summary: dict = {"status": "done", "cells": chain.cells, "alpha": chain.alpha}
    summary["contact_stress"] = CONTACT * float(path["strengths"].min())
    summary["trough_stretch"] = float(path["troughs"].min())
    summary["trough_stress"] = float(path["trough_stress"].min())
    summary["opening_stretches"] = [e["stretch"] for e in path["opens"][1:]]
    summary["opening_stresses"] = [e["stress"] for e in path["opens"]]
    summary["post_opening_stresses"] = [e["stress_after"] for e in path["opens"][1:]]
    summary["closing_stretches"] = [e["stretch"] for e in path["closes"]]
    summary["closing_stresses"] = [e["stress"] for e in path["closes"]]
    summary["all_open"] = len(path["opens"]) == chain.cells
    summary["work_loading"] = work_in
    if loading.unload:
        # the loop area: oint s dLambda, loading minus unloading, per unit reference volume
        loop = _trapezoid(stretch, stress)
        summary["loop_area"] = loop
        summary["loop_area_kj_per_m3"] = loop * chain.stress_scale_kpa
        summary["dissipated_fraction"] = loop / work_in if work_in > 0 else 0.0
    summary["path_points"] = int(len(stretch))
    summary["figures"] = _figures(case, path)
    for figure in summary["figures"]:
        figures.draw(figure, folder)
    return summary


def _figures(case: CASE, path: dict) -> list[dict]:
    chain = case.chain
    stretch, stress, split = path["stretch"], path["stress"], path["loading_end"]
    series = [
        {
            "label": "loading",
            "x": stretch[:split].tolist(),
            "y": stress[:split].tolist(),
            "style": "b-",
        }
    ]
    if case.loading.unload:
        series.append(
            {
                "label": "unloading",
                "x": stretch[split - 1 :].tolist(),
                "y": stress[split - 1 :].tolist(),
                "style": "r-",
            }
        )
    for m in range(1, min(chain.cells, 5) + 1):  # the uniform branches of Fig. 4.6
        local = np.linspace(1.0, 1.0 + (case.loading.max_stretch - 1.0) * chain.cells / m, 400)
        overall = 1.0 + m * (local - 1.0) / chain.cells
        branch = cell_stress(local, chain.alpha)
        keep = (overall <= case.loading.max_stretch) & (branch <= 1.25 * CONTACT)
        series.append(
            {
                "label": "uniform branches, M = 1..5 open" if m == 1 else None,
                "x": overall[keep].tolist(),
                "y": branch[keep].tolist(),
                "style": "k:",
            }
        )
    chain_figure = {
        "file": "stress_stretch.png",
        "title": f"Magnet chain, N = {chain.cells}, alpha = {chain.alpha}",
        "x_label": "overall stretch Lambda",
        "y_label": "s / (3 mu0 m^2 / 2 pi A L^4)",
        "series": series,
    }
    local = np.linspace(1.0, max(3.0, min(case.loading.max_stretch, 40.0)), 600)
    cell_figure = {
        "file": "unit_cell.png",
        "title": f"One unit cell (Eq. 4.4), alpha = {chain.alpha}",
        "x_label": "cell stretch lambda",
        "y_label": "s",
        "series": [
            {
                "label": "magnetic (lambda - 1/2)^-4",
                "x": local.tolist(),
                "y": ((local - 0.5) ** -4).tolist(),
                "style": "--",
            },
            {
                "label": "matrix alpha (lambda - lambda^-2)",
                "x": local.tolist(),
                "y": (chain.alpha * (local - local**-2)).tolist(),
                "style": ":",
            },
            {
                "label": "cell s(lambda)",
                "x": local.tolist(),
                "y": cell_stress(local, chain.alpha).tolist(),
                "style": "k-",
            },
        ],
    }
    return [chain_figure, cell_figure]
