"""Measurements on recorded histories: crack tip, steady window, v, G, Gamma_0 fits.

Pure numpy, no solver imports: every function here is tested on synthetic data.
"""

from __future__ import annotations

import math

import numpy as np


def crack_tip(x: np.ndarray, phi: np.ndarray, threshold: float) -> float:
    """Farthest point of the crack line where phi < threshold, interpolated between nodes.

    x must be sorted. Returns 0 when nothing on the line is below the threshold.
    """
    below = np.nonzero(phi < threshold)[0]
    if below.size == 0:
        return 0.0
    i = below[-1]
    if i + 1 >= x.size:
        return float(x[i])
    p0, p1 = phi[i], phi[i + 1]
    frac = (threshold - p0) / (p1 - p0) if p1 != p0 else 0.0
    return float(x[i] + frac * (x[i + 1] - x[i]))


def linear_fit(x: np.ndarray, y: np.ndarray) -> dict:
    """Least-squares y = a + b x with standard errors and the rms residual."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = x.size
    if n < 2 or np.ptp(x) == 0:
        raise ValueError("a linear fit needs at least two distinct abscissae")
    A = np.vstack([np.ones(n), x]).T
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    resid = y - A @ coef
    rms = float(math.sqrt(np.mean(resid**2)))
    out = {
        "intercept": float(coef[0]),
        "slope": float(coef[1]),
        "rms_residual": rms,
        "points": n,
        "intercept_stderr": None,
        "slope_stderr": None,
    }
    if n > 2:
        sigma2 = float(resid @ resid) / (n - 2)
        cov = sigma2 * np.linalg.inv(A.T @ A)
        out["intercept_stderr"] = float(math.sqrt(cov[0, 0]))
        out["slope_stderr"] = float(math.sqrt(cov[1, 1]))
    return out


def steady_window(start: float, end: float, fractions: tuple[float, float]) -> tuple[float, float]:
    """The part of the crack path [start, end] between the two fractions."""
    lo, hi = fractions
    return start + lo * (end - start), start + hi * (end - start)


def crack_velocity(times, tips, window: tuple[float, float], min_points: int = 5) -> dict:
    """v from a linear fit of tip position against time over the tip positions in window."""
    times = np.asarray(times, float)
    tips = np.asarray(tips, float)
    inside, fit = _tip_fit(times, tips, window, min_points)
    result = {"window": list(window), "points": int(inside.sum())}
    if fit is None:
        result["status"] = "too few points in the steady window"
        return result
    result.update(
        status="ok",
        v=fit["slope"],
        v_stderr=fit["slope_stderr"],
        rms_residual=fit["rms_residual"],
        t_range=[float(times[inside].min()), float(times[inside].max())],
        t_used=times[inside].tolist(),
        tip_used=tips[inside].tolist(),
    )
    change = speed_change(times, tips, window)
    if change is not None:
        result["speed_change"] = change
    result.update(batch_means(times[inside], tips[inside]))
    return result


# The number of equal stretches of crack path the steady window's tip record is cut into
# for batch means (speed_batches), and the fewest it falls back to where the record is
# too short for them (a lattice crack's record is one point a rupture: 9-11 ruptures in
# the window fill three stretches, not four).
SPEED_BATCHES = 4
FEWEST_BATCHES = 3


def speed_batches(times, tips, batches: int = SPEED_BATCHES, min_points: int = 3) -> dict:
    """v over each of `batches` equal stretches of the path the tips cover, and what they
    say of v's error. The linear fit's v_stderr takes the tip's scatter about the line as
    independent from record to record; a crack that runs in bursts (cells or ligaments
    that snap one after another) scatters in runs of many records, and the fit's error
    is then far too small. The batch means' error, std(v_i) / sqrt(batches), does not
    assume independence (the standard remedy for correlated series). Returns {} where a
    stretch holds fewer than min_points records."""
    times, tips = np.asarray(times, float), np.asarray(tips, float)
    if tips.size < batches * min_points or np.ptp(tips) == 0:
        return {}
    edges = np.linspace(tips.min(), tips.max(), batches + 1)
    speeds = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (tips >= lo) & (tips <= hi)
        if inside.sum() < min_points or np.ptp(tips[inside]) == 0:
            return {}
        speeds.append(float(linear_fit(times[inside], tips[inside])["slope"]))
    speeds = np.asarray(speeds)
    mean = float(np.mean(speeds))
    return {
        "speed_batches": speeds.tolist(),
        "speed_spread": float(np.ptp(speeds) / mean) if mean > 0 else None,
        "v_batch_stderr": float(np.std(speeds, ddof=1) / np.sqrt(batches)),
    }


def batch_means(times, tips) -> dict:
    """speed_batches with SPEED_BATCHES stretches, or the most down to FEWEST_BATCHES that
    the record fills; {} where it fills none."""
    for count in range(SPEED_BATCHES, FEWEST_BATCHES - 1, -1):
        batches = speed_batches(times, tips, batches=count)
        if batches:
            return batches
    return {}


# A crack whose speed over the far half of the steady window differs from that over its
# near half by more than this fraction has not settled yet (the strip is too short for its
# height, or the pre-crack's start still shows): the level is fitted, with a warning.
UNSTEADY_TOLERANCE = 0.1


def unsteady_message(change: float | None) -> str | None:
    """The warning for a level whose speed_change is beyond UNSTEADY_TOLERANCE, else None."""
    if change is None or abs(change - 1.0) <= UNSTEADY_TOLERANCE:
        return None
    trend = "faster" if change > 1.0 else "slower"
    return (
        f"the crack ran {abs(change - 1.0):.0%} {trend} over the far half of the steady "
        f"window than over its near half (speed_change {change:.3f}): it has not settled, "
        "so its v is not a steady-state one; a longer strip (geometry.cells_x or "
        "geometry.length) gives it room"
    )


# A steady crack in an elastic strip releases G = W_eff H per unit advance. A level whose
# strip released more than this fraction more or less than G is not in that state: its far
# field yields (the DN gel near its damage onset), or the crack draws on the strip's store
# as it accelerates towards the far end; its G is then not the energy that drives it.
RELEASE_TOLERANCE = 0.1


def release_message(G: float | None, released: float | None) -> str | None:
    """The warning for a level whose G_released is beyond RELEASE_TOLERANCE of G, else
    None (also where either is not measured)."""
    if G is None or released is None or not G > 0:
        return None
    ratio = released / G
    if abs(ratio - 1.0) <= RELEASE_TOLERANCE:
        return None
    return (
        f"the strip released {ratio:.2f} G per unit crack advance over the steady window "
        f"(G_released {released:.4g}, G = {G:.4g}): this is not the steady state of an "
        "elastic strip (a far field that yields, or a crack drawing on the strip's store), "
        "so G is not the energy that drives this crack; a lower G, or a taller strip at "
        "the same G, keeps the far field elastic"
    )


# The strip's own far field (its strain energy per unit length ahead of the crack at the
# end of the ramp) against G = W_eff H from the structure's mirror cell or closed form.
FAR_FIELD_TOLERANCE = 0.02


def far_field_message(G: float | None, far_field: float | None) -> str | None:
    """The warning for a level whose strip stores, ahead of its crack, beyond
    FAR_FIELD_TOLERANCE more or less than G = W_eff H per unit length, else None."""
    if G is None or far_field is None or not G > 0:
        return None
    ratio = far_field / G
    if abs(ratio - 1.0) <= FAR_FIELD_TOLERANCE:
        return None
    return (
        f"ahead of the crack the strip stores {far_field:.4g} per unit length at the end of "
        f"the ramp, {ratio - 1:+.1%} off G = W_eff H = {G:.4g}: its far field is not the "
        "mirror cell's (walls that buckle, or are meshed unlike the cell's), so G is not "
        "the energy this strip holds; read Gamma_0 from the energy it releases "
        "(gamma_0_released, softfoam report)"
    )


def speed_change(times, tips, window: tuple[float, float], min_points: int = 3):
    """v over the far half of window divided by v over the near half (1 for a steady
    crack, below 1 for one that slows down, as on a rising R-curve); None where a half
    holds fewer than min_points tip positions."""
    times = np.asarray(times, float)
    tips = np.asarray(tips, float)
    middle = 0.5 * (window[0] + window[1])
    speeds = []
    for half in ((window[0], middle), (middle, window[1])):
        fit = _tip_fit(times, tips, half, min_points)[1]
        if fit is None:
            return None
        speeds.append(fit["slope"])
    return float(speeds[1] / speeds[0]) if speeds[0] > 0 else None


def _tip_fit(times: np.ndarray, tips: np.ndarray, window, min_points: int):
    """(tips inside window, the linear fit of tip against time there, or None where fewer
    than min_points tip positions, or not two different ones, lie inside)."""
    inside = (tips >= window[0]) & (tips <= window[1])
    if inside.sum() < min_points or np.ptp(tips[inside]) == 0:
        return inside, None
    return inside, linear_fit(times[inside], tips[inside])


def energy_per_length(tips, energies, window: tuple[float, float], min_points: int = 5):
    """d(energy)/d(tip) over the window: the band energy left behind per unit crack length."""
    tips = np.asarray(tips, float)
    energies = np.asarray(energies, float)
    inside = (tips >= window[0]) & (tips <= window[1])
    if inside.sum() < min_points or np.ptp(tips[inside]) == 0:
        return None
    fit = linear_fit(tips[inside], energies[inside])
    return {"value": fit["slope"], "stderr": fit["slope_stderr"], "points": fit["points"]}


def released_per_length(times, energies, velocity: dict, sides: int = 1):
    """Strain energy given up per unit crack advance over the steady window, with its
    standard error: the slope of the energy against the tip at the times v was fitted
    from (every record in the window for a continuous tip, the ruptures for a lattice,
    whose energy falls in steps). sides = 2 for a half model. Under fixed grips this is
    the energy release rate itself, so it checks G = W_eff H without assuming that the
    strip ahead of the tip is in W_eff's uniform state."""
    if velocity.get("status") != "ok":
        return None
    at = np.interp(velocity["t_used"], np.asarray(times, float), np.asarray(energies, float))
    fit = linear_fit(velocity["tip_used"], at)
    stderr = fit["slope_stderr"]
    return {
        "value": -fit["slope"] * sides,
        "stderr": None if stderr is None else stderr * sides,
        "points": fit["points"],
    }


# What a level measures as dissipated per unit advance: the viscous stress, the phase
# kinetics and, in the DN gel, its 1st network.
DISSIPATIONS = ("viscous_dissipation", "kinetic_dissipation", "first_network_dissipation")


def energy_balance(level: dict) -> dict | None:
    """A steady level's energy per unit crack advance: what the far field released
    (G_released) against what the band left behind holds (band_energy) and what was
    dissipated (viscous_dissipation, kinetic_dissipation, and first_network_dissipation where
    the model has one). rest: the released energy these do not account for (the time
    discretisation's error, mostly), relative_rest that over G_released. None where the
    band, G_released or the viscous or kinetic part is not measured."""
    names = ("G_released", "band_energy", "viscous_dissipation", "kinetic_dissipation")
    parts = [level.get(name) for name in names]
    if None in parts or not parts[0]:
        return None
    released, band = parts[:2]
    accounted = band + sum(level.get(name) or 0.0 for name in DISSIPATIONS)
    rest = released - accounted
    return {"accounted": accounted, "rest": rest, "relative_rest": rest / released}


def arrested(times, tips, arrest_time: float, arrest_distance: float) -> bool:
    """True when the tip moved less than arrest_distance over the last arrest_time."""
    times = np.asarray(times, float)
    if times.size < 2 or times[-1] - times[0] < arrest_time:
        return False
    earlier = np.nonzero(times <= times[-1] - arrest_time)[0]
    return bool(tips[-1] - tips[earlier[-1]] < arrest_distance)


def fracture_energy_fit(levels: list[dict]) -> dict:
    """Gamma_0 and slope c of G = Gamma_0 + c v over the levels that ran steadily."""
    used = [lv for lv in levels if lv.get("status") == "steady"]
    out = {"levels_used": [lv["stretch"] for lv in used]}
    if len(used) < 2:
        out["status"] = f"needs at least two steady levels, got {len(used)}"
        return out
    v = np.array([lv["v"] for lv in used])
    G = np.array([lv["G"] for lv in used])
    try:
        fit = linear_fit(v, G)
    except ValueError as exc:
        out["status"] = str(exc)
        return out
    out.update(
        status="ok",
        gamma_0=fit["intercept"],
        gamma_0_stderr=fit["intercept_stderr"],
        slope=fit["slope"],
        slope_stderr=fit["slope_stderr"],
        rms_residual=fit["rms_residual"],
    )
    # What the levels' speed errors (batch means) make of Gamma_0: each v moved by its
    # error, the changes of the intercept added in quadrature.
    errors = [lv.get("velocity_fit", {}).get("v_batch_stderr") for lv in used]
    if all(e is not None for e in errors):
        shifts = []
        for i, e in enumerate(errors):
            moved = v.copy()
            moved[i] += e
            shifts.append(linear_fit(moved, G)["intercept"] - fit["intercept"])
        out["gamma_0_speed_error"] = float(np.sqrt(np.sum(np.square(shifts))))
    # The band energy left behind grows with v too: its v -> 0 intercept is what the
    # discretisation leaves of the exact fracture energy.
    if all("band_energy" in lv for lv in used):
        band = linear_fit(v, [lv["band_energy"] for lv in used])
        out["band_energy_0"] = band["intercept"]
        out["band_energy_0_stderr"] = band["intercept_stderr"]
    # G = W_eff H holds where the strip's far field stores what the mirror cell does; the
    # strain energy the strip itself releases per unit advance (G_released) need not, and
    # its line meets v = 0 where the strip's own energy release puts Gamma_0.
    if all(lv.get("G_released") is not None for lv in used):
        released = linear_fit(v, [lv["G_released"] for lv in used])
        out["gamma_0_released"] = released["intercept"]
        out["gamma_0_released_stderr"] = released["intercept_stderr"]
    return out


def richardson(sizes, values) -> dict:
    """Extrapolate values(h) = v0 + C h^q to h -> 0 from three sizes with a constant ratio."""
    h = np.asarray(sizes, float)
    f = np.asarray(values, float)
    order = np.argsort(h)[::-1]
    h, f = h[order], f[order]
    if h.size != 3:
        raise ValueError("Richardson extrapolation here uses exactly three resolutions")
    ratio = h[0] / h[1]
    if not math.isclose(ratio, h[1] / h[2], rel_tol=1e-6):
        raise ValueError("the three sizes must have a constant refinement ratio")
    d1, d2 = f[0] - f[1], f[1] - f[2]
    if d1 * d2 <= 0 or d2 == 0:
        return {
            "status": "not in the asymptotic range (differences change sign)",
            "value": float(f[2]),
            "order": None,
            "error_estimate": abs(float(d2)),
        }
    q = math.log(d1 / d2) / math.log(ratio)
    extrap = f[2] - d2 / (ratio**q - 1)
    return {
        "status": "ok",
        "value": float(extrap),
        "order": float(q),
        "error_estimate": abs(float(f[2] - extrap)),
    }


def equal_speed_extrapolation(sizes, curves, points: int = 5) -> dict:
    """Gamma_0 at h -> 0 from G(v) measured at three sizes, compared at equal crack speed.

    curves[i]: the (v, G) pairs of size i's steady levels. A finer mesh lowers the
    toughness, so at the same G its cracks run faster, and G(v) is convex: a straight line
    through each size's own levels lands lower the faster its cracks run, which mixes where
    the levels sit on the curve into the resolution error. Here each size's G(v) is
    interpolated (least squares, quadratic where three or more levels ran, else linear) at
    `points` speeds spread over the range every size covers; G at each speed is
    extrapolated to h -> 0 (richardson), and the limit curve is fitted by
    G = Gamma_0 + c v as a single run is. error_estimate: the distance of the finest size's
    own fit over the same speeds from that limit.
    """
    curves = [sorted((float(v), float(g)) for v, g in c) for c in curves]
    if len(curves) != 3 or any(len(c) < 2 for c in curves):
        return {"status": "needs two steady levels at each of three sizes", "value": None}
    lo, hi = max(c[0][0] for c in curves), min(c[-1][0] for c in curves)
    if not hi > lo:
        return {
            "status": f"no crack speed common to every size (the slowest of the "
            f"fastest is {hi:.3g}, the fastest of the slowest {lo:.3g}); add "
            f"hold levels",
            "value": None,
        }
    speeds = np.linspace(lo, hi, points)
    at = []
    for c in curves:
        v, g = np.array(c).T
        at.append(np.polyval(np.polyfit(v, g, min(2, v.size - 1)), speeds))
    finest = int(np.argmin(sizes))
    limit, orders, statuses = [], [], set()
    for k in range(points):
        ext = richardson(sizes, [a[k] for a in at])
        limit.append(ext["value"])
        orders.append(ext["order"])
        statuses.add(ext["status"])
    fit, own = linear_fit(speeds, np.array(limit)), linear_fit(speeds, at[finest])
    ok = statuses == {"ok"}
    return {
        "status": "ok" if ok else "; ".join(sorted(statuses - {"ok"})),
        "value": fit["intercept"],
        "slope": fit["slope"],
        "order": float(np.mean(orders)) if ok else None,
        "orders": orders if ok else None,
        "error_estimate": abs(own["intercept"] - fit["intercept"]),
        "speeds": speeds.tolist(),
        "G_limit": limit,
        "v_range": [lo, hi],
    }


def front_events(events: list[dict]) -> list[dict]:
    """The ruptures that advanced the crack: each farther than every earlier one."""
    front, farthest = [], -np.inf
    for event in sorted(events, key=lambda e: e["t"]):
        if event["x"] > farthest:
            front.append(event)
            farthest = event["x"]
    return front
