"""The homogenised continuum of a structure, fitted to its mirror cell.

The reduced fracture strip (docs/theory/reduced_strip.md) resolves the lattice only in a
band along the crack line; beyond it stands the continuum of materials.continuum,

    W(C) = w(s) + sum_{j=2..m} a_j(s) r^j + g/2 q,    r = ln(t / l(s)),

fitted to what measure.effective measures on the structure's mirror cell in plane-strain
tension along y, at stretches s from 1 on a uniform grid:

- on the free uniaxial path (zero lateral force): W_eff and the nominal stress (w and its
  slope) and the lateral stretch (l);
- off it: W_eff with the lateral stretch held at l(s) exp(r) for a set of offsets r
  (LATERAL_OFFSETS, as far as the cell converges), to which the a_j are fitted by linear
  least squares at each stretch.

The knots in s are a subset of the measured stretches, chosen greedily: starting from every
eighth, the measured stretch where the law misses the cell most (relative to the
tolerance) becomes a knot, until the law is within the tolerance at every measured stretch
that is not a knot. Those left-out stretches are where the fit errors are measured:

- uniaxial: W_eff and the nominal stress, relative errors floored at 1 % of the curve's
  largest value (near stretch 1 both are of order mu^2/K, and a relative error means
  nothing there), and the lateral stretch, relative;
- lateral: W_eff off the path, relative to the cell's value, floored the same way, and the
  law's lateral stiffness on the path (d2W/dr2 at r = 0) over the cell's
  (lateral_stiffness_ratio). These are recorded, not held: the a_j are a least-squares fit
  over the offsets measured, or over |r| <= offset_limit where one is given, and with the
  default quadratic over the full range the stiffness on the path is several times the
  cell's (docs/theory/reduced_strip.md, "What the continuum's lateral stiffness, shear
  and viscosity change").

The shear modulus g(s): measured at every stretch of the curve by a small shear of the
balanced mirror cell (measure.effective.shear_response, g = W_,C12C12 C11 C22), interpolated
like l(s) and held within the tolerance at the stretches left out (relative). Where the curve
has no shear data (a closed form), the small-strain one of an in-plane isotropic solid with
the law's Young's modulus E and Poisson's ratio nu, g = E/(2 (1 + nu)) (within 8 % of the
measured g at stretch 1 for the 9 % zigzag honeycomb), or a constant given outright.

A fit is refused (FitError, a CaseError that says what to change) when the cell's curve is
too coarse for the tolerance (more than half its points would be knots), when the cell's
lateral stiffness is not positive, when the law's stress falls with the stretch anywhere in
the range, or when g is not positive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from softfoam_app.errors import CaseError
from softfoam_app.materials.continuum import CellLaw

DEFAULT_TOLERANCE = 0.005
# Where the greedy knot selection starts: every START_SPACING-th measured stretch.
START_SPACING = 8
# The relative floor of the W_eff and stress errors (a fraction of the largest value).
ERROR_FLOOR = 0.01
# ln(t / l(s)) offsets of the lateral stretch at which the cell is measured off its path,
# and the degree m of the polynomial P(r) fitted to them.
LATERAL_OFFSETS = (
    -0.8,
    -0.6,
    -0.45,
    -0.3,
    -0.2,
    -0.1,
    -0.05,
    0.05,
    0.1,
    0.2,
    0.3,
    0.45,
    0.6,
    0.8,
    1.0,
    1.25,
    1.5,
)
DEFAULT_OFFSET_DEGREE = 2
QUANTITIES = ("W_eff", "nominal_stress", "lateral_stretch", "lateral_states")
# What the tolerance holds (the path that defines W_eff); the lateral states are reported.
HELD = ("W_eff", "nominal_stress", "lateral_stretch")


class FitError(CaseError):
    """The continuum cannot stand for the structure within the tolerance asked for."""


@dataclass(frozen=True)
class ContinuumFit:
    """A fitted continuum law, the data it was fitted to and its errors per path."""

    law: CellLaw
    stretches: tuple[float, ...]
    errors: dict[str, dict[str, float]]
    tolerance: float
    shear: dict | None = None  # where g came from; the measured g at every stretch

    def summary(self) -> dict:
        """What summary.json records: the law, its parameters and the fit errors per path."""
        return {
            **self.law.summary(),
            "stretch_range": [min(self.stretches), max(self.stretches)],
            "measured_points": len(self.stretches),
            "knot_count": len(self.law.knots),
            "tolerance": self.tolerance,
            "errors": self.errors,
            "shear": self.shear,
        }


def curve_arrays(curve: dict) -> dict:
    """The curve's stretch, W_eff, nominal stress, lateral stretch, lateral states
    (a list of [r, W_eff] arrays) and, where measured, shear modulus, checked."""
    keys = ("stretch", "W_eff", "nominal_stress", "lateral_stretch", "lateral_states")
    missing = [key for key in keys if key not in curve]
    if missing:
        raise ValueError(f"curve: missing {', '.join(missing)}")
    data = {key: np.asarray(curve[key], dtype=float) for key in keys[:4]}
    data["lateral_states"] = [np.asarray(rows, dtype=float) for rows in curve["lateral_states"]]
    if "shear_modulus" in curve:  # measured (measure.effective.shear_response)
        data["shear_modulus"] = np.asarray(curve["shear_modulus"], dtype=float)
        if not np.all(data["shear_modulus"] > 0):
            stretch = np.asarray(curve["stretch"], dtype=float)
            bad = stretch[~(data["shear_modulus"] > 0)]
            raise FitError(
                "the structure's cell has no positive shear modulus at stretch "
                f"{bad.min():.4g}{f'-{bad.max():.4g}' if bad.size > 1 else ''} ({bad.size} of "
                f"{stretch.size} measured; it buckles in shear there): no continuum of this "
                "kind can stand for it there; where that is past the strip's stretches, end "
                f"the fit below it (geometry.continuum.max_stretch < {bad.min():.4g}), else "
                "resolve the whole strip"
            )
    if "viscous_fraction" in curve:  # measured (measure.effective.viscous_fraction)
        data["viscous_fraction"] = np.asarray(curve["viscous_fraction"], dtype=float)
        if not np.all(data["viscous_fraction"] > 0):
            raise ValueError("curve: viscous_fraction must be positive")
    if len({len(v) for v in data.values()}) != 1:
        raise ValueError(f"curve: {', '.join(keys)} differ in length")
    if not all(np.all(np.isfinite(data[k])) for k in keys[:4]):
        raise ValueError("curve: non-finite values")
    if np.any(np.diff(data["stretch"]) <= 0):
        raise ValueError("curve: stretches must increase")
    return data


def offset_range(data, limit: float | None = None) -> tuple[float, float]:
    """The offsets r measured at every stretch (the law's P is polynomial inside), within
    |r| <= limit where a limit is given."""
    lo = max(rows[:, 0].min() for rows in data["lateral_states"])
    hi = min(rows[:, 0].max() for rows in data["lateral_states"])
    if not lo < 0 < hi:
        raise FitError(
            "the structure's cell could not be held off its free lateral stretch on both "
            "sides at every stretch; resolve the whole strip"
        )
    if limit is not None:
        nearest = (
            min(min(abs(r) for r in rows[:, 0] if r < 0) for rows in data["lateral_states"]),
            min(min(r for r in rows[:, 0] if r > 0) for rows in data["lateral_states"]),
        )
        if limit < max(nearest):
            raise FitError(
                f"offset_limit ({limit:g}) keeps no measured state on one side of the free "
                f"lateral path (the nearest are at r = -{nearest[0]:g} and +{nearest[1]:g}); "
                f"raise it to {max(nearest):g} or more, or leave it out"
            )
        lo, hi = max(lo, -limit), min(hi, limit)
    return float(lo), float(hi)


def lateral_stiffness_ratio(law: CellLaw, data) -> np.ndarray:
    """At every measured stretch, the law's lateral stiffness on the free path over the
    cell's: d2W/dr2 at r = 0, the cell's from its states nearest the path on both sides
    (the mean of 2 (W(r) - W(0)) / r^2 over them)."""
    ratios = []
    for stretch, l_cell, rows in zip(
        data["stretch"], data["lateral_stretch"], data["lateral_states"]
    ):
        r, W = rows[:, 0], rows[:, 1]
        base = W[np.argmin(np.abs(r))]
        nearest = [np.argmin(np.where(r < 0, -r, np.inf)), np.argmin(np.where(r > 0, r, np.inf))]
        cell = np.mean([2 * (W[k] - base) / r[k] ** 2 for k in nearest])
        probe = l_cell * np.exp(np.array([r[k] for k in nearest]))
        model = law.energy_at(probe, np.full(2, stretch)) - law.energy_at(
            np.array([l_cell]), np.array([stretch])
        )
        ratios.append(np.mean(2 * model / r[nearest] ** 2) / cell)
    return np.asarray(ratios)


def offset_coefficients(data, bounds, degree: int) -> np.ndarray:
    """a_2..a_m at every measured stretch: least squares of P(r) = W(r) - W(0)."""
    lo, hi = bounds
    out = []
    for rows in data["lateral_states"]:
        keep = (rows[:, 0] >= lo - 1e-12) & (rows[:, 0] <= hi + 1e-12)
        r, W = rows[keep, 0], rows[keep, 1]
        base = W[np.argmin(np.abs(r))]
        A = np.column_stack([r**j for j in range(2, degree + 1)])
        out.append(np.linalg.lstsq(A, W - base, rcond=None)[0])
    return np.asarray(out)


def _slopes(x, y):
    from scipy.interpolate import PchipInterpolator

    return PchipInterpolator(x, y, axis=0).derivative()(x)


def _law(data, coefficients, knots, bounds, shear_modulus, viscosity_factor=1.0) -> CellLaw:
    """The law on the knots; shear_modulus: a number (g constant) or the measured g at
    every stretch of data; viscosity_factor multiplies the measured viscous fraction."""
    s = data["stretch"][knots]
    lateral = data["lateral_stretch"][knots]
    a = coefficients[knots]
    shear = np.broadcast_to(np.asarray(shear_modulus, dtype=float), data["stretch"].shape)
    shear = shear[knots]
    viscosity = data["viscous_fraction"][knots] if "viscous_fraction" in data else np.zeros(0)
    viscosity = viscosity_factor * viscosity
    return CellLaw(
        knots=tuple(float(v) for v in s),
        energy=tuple(float(v) for v in data["W_eff"][knots]),
        stress=tuple(float(v) for v in data["nominal_stress"][knots]),
        lateral=tuple(float(v) for v in lateral),
        lateral_slope=tuple(float(v) for v in _slopes(s, lateral)),
        offsets=tuple(tuple(float(v) for v in row) for row in a),
        offset_slopes=tuple(tuple(float(v) for v in row) for row in _slopes(s, a)),
        offset_range=bounds,
        shear=tuple(float(v) for v in shear),
        shear_slope=tuple(float(v) for v in _slopes(s, shear)),
        viscosity=tuple(float(v) for v in viscosity),
        viscosity_slope=tuple(float(v) for v in _slopes(s, viscosity)) if viscosity.size else (),
    )


def pointwise_errors(law: CellLaw, data: dict) -> dict[str, np.ndarray]:
    """The law's errors at every measured stretch (the module docstring's measures)."""
    s = data["stretch"]
    floor = ERROR_FLOOR * np.max(np.abs(data["W_eff"]))
    model = {
        "W_eff": law.functions(s)["w"],
        "nominal_stress": law.functions(s, 1)["w"],
        "lateral_stretch": law.functions(s)["l"],
    }
    if "shear_modulus" in data:
        model["shear_modulus"] = law.shear_modulus(s)
    if "viscous_fraction" in data:
        model["viscous_fraction"] = law.functions(s)["v"]
    errors = {}
    for key, value in model.items():
        measured = data[key]
        scale = np.abs(measured)
        if key in ("W_eff", "nominal_stress"):
            scale = np.maximum(scale, ERROR_FLOOR * np.max(scale))
        errors[key] = np.abs(value - measured) / scale
    lo, hi = law.offset_range
    lateral = []
    for stretch, l_cell, rows in zip(s, data["lateral_stretch"], data["lateral_states"]):
        keep = (rows[:, 0] >= lo - 1e-12) & (rows[:, 0] <= hi + 1e-12)
        t = l_cell * np.exp(rows[keep, 0])
        W = law.energy_at(t, np.full(t.shape, stretch))
        lateral.append(np.max(np.abs(W - rows[keep, 1]) / np.maximum(np.abs(rows[keep, 1]), floor)))
    errors["lateral_states"] = np.asarray(lateral)
    return errors


def fit_continuum(
    curve: dict,
    tolerance: float = DEFAULT_TOLERANCE,
    shear_modulus: float | None = None,
    shear_factor: float = 1.0,
    offset_degree: int = DEFAULT_OFFSET_DEGREE,
    offset_limit: float | None = None,
    viscosity_factor: float = 1.0,
) -> ContinuumFit:
    """Fit the cell law to a mirror cell's curve (effective_energy_curve's with
    lateral_offsets, or a closed form's): stretch from 1 upwards, W_eff, nominal_stress,
    lateral_stretch and lateral_states at each, and shear_modulus (g(s), measured) where
    the curve has it. shear_modulus (the argument): a constant g instead; with neither,
    the isotropic small-strain estimate of the module docstring. shear_factor multiplies
    the g used, viscosity_factor the viscous fraction (sensitivity studies, 1 by
    default); offset_limit: fit the lateral term to the states within |r| <= offset_limit
    only (None: every offset measured at every stretch)."""
    if not tolerance > 0:
        raise ValueError(f"tolerance must be positive, got {tolerance}")
    data = curve_arrays(curve)
    s = data["stretch"]
    if len(s) < 2 * START_SPACING + 1:
        raise ValueError(f"curve: at least {2 * START_SPACING + 1} stretches, got {len(s)}")
    if not np.isclose(s[0], 1.0):
        raise ValueError(f"curve: must start at stretch 1 (the undeformed state), not {s[0]}")
    bounds = offset_range(data, offset_limit)
    coefficients = offset_coefficients(data, bounds, offset_degree)
    unstable = coefficients[:, 0] <= 0
    if np.any(unstable):
        raise FitError(
            f"the structure's cell is laterally unstable (d2W_eff/dlx2 <= 0) at stretch "
            f"{s[unstable].min():.4g}: no continuum of this kind can stand for it there; "
            f"resolve the whole strip"
        )
    measured_shear = shear_modulus is None and "shear_modulus" in data
    held = HELD + (("shear_modulus",) if measured_shear else ())
    held += ("viscous_fraction",) if "viscous_fraction" in data else ()
    knots = sorted(set(range(0, len(s), START_SPACING)) | {len(s) - 1})
    while True:
        law = _law(data, coefficients, knots, bounds, data.get("shear_modulus", 1.0))
        errors = pointwise_errors(law, data)
        worst = np.max([errors[key] for key in held], axis=0) / tolerance
        worst[knots] = 0.0
        if worst.max() <= 1.0:
            break
        if 2 * (len(knots) + 1) > len(s):
            key = max(held, key=lambda q: np.max(np.delete(errors[q], knots)))
            raise FitError(
                f"the continuum misses the cell's {key} by "
                f"{100 * np.max(np.delete(errors[key], knots)):.3g} % with {len(knots)} of the "
                f"{len(s)} measured stretches as knots (tolerance {100 * tolerance:.3g} %): "
                f"measure the cell on a finer stretch grid or loosen the tolerance"
            )
        knots = sorted(set(knots) | {int(np.argmax(worst))})
    if measured_shear:
        shear_modulus = shear_factor * data["shear_modulus"]
        source = "measured"
    elif shear_modulus is None:
        moduli = law.small_strain_moduli()
        young = moduli["C22"] - moduli["C12"] ** 2 / moduli["C11"]
        poisson = moduli["C12"] / moduli["C11"]
        shear_modulus = shear_factor * young / (2 * (1 + poisson))
        source = "isotropic estimate"
    else:
        shear_modulus = shear_factor * shear_modulus
        source = "given"
    if not np.all(np.asarray(shear_modulus) > 0):
        raise FitError(
            f"the continuum's shear modulus is {shear_modulus:.4g} (from the cell's small-strain "
            f"Young's modulus and Poisson's ratio): the cell's curve near stretch 1 is not that "
            f"of a stable isotropic solid; measure it on a finer stretch grid or give the "
            f"shear modulus"
        )
    law = _law(data, coefficients, knots, bounds, shear_modulus)
    fine = np.linspace(s[0], s[-1], 20 * len(s))
    falling = law.functions(fine, 2)["w"] <= 0
    if np.any(falling):
        raise FitError(
            f"the continuum's nominal stress falls with the stretch at "
            f"{fine[falling].min():.4g} (unstable): measure the cell on a finer grid "
            f"or end the range lower"
        )
    left_out = np.setdiff1d(np.arange(len(s)), knots)
    errors = pointwise_errors(law, data)
    summary = {key: float(np.max(errors[key][left_out])) for key in QUANTITIES}
    fit_errors = {
        "uniaxial": {k: summary[k] for k in ("W_eff", "nominal_stress", "lateral_stretch")},
        "lateral": {"W_eff": summary["lateral_states"]},
    }
    stiffness = lateral_stiffness_ratio(law, data)
    fit_errors["lateral"]["stiffness_ratio"] = [float(stiffness.min()), float(stiffness.max())]
    shear = {"source": source, "factor": float(shear_factor)}
    if measured_shear:
        shear["measured"] = [float(v) for v in data["shear_modulus"]]
        fit_errors["shear"] = {"shear_modulus": float(np.max(errors["shear_modulus"][left_out]))}
    if "viscous_fraction" in data:  # the measured f's error; the factor applied after it
        fit_errors["viscosity"] = {
            "viscous_fraction": float(np.max(errors["viscous_fraction"][left_out])),
            "factor": float(viscosity_factor),
        }
    if viscosity_factor != 1.0:
        law = _law(data, coefficients, knots, bounds, shear_modulus, viscosity_factor)
    return ContinuumFit(
        law=law,
        stretches=tuple(float(v) for v in s),
        errors=fit_errors,
        tolerance=float(tolerance),
        shear=shear,
    )


def fit_for_case(case, stretches, comm) -> ContinuumFit:
    """The continuum of a reduced strip's case (geometry.continuum), fitted before the strip
    is meshed: the mirror cell's curve from stretch 1 in steps of continuum.stretch_step
    to continuum.max_stretch (default 1.2 x the largest of the hold stretches given)."""
    from softfoam_app.measure.effective import mirror_cell_curve

    settings = case.geometry.continuum
    top = settings.max_stretch or 1.2 * max(stretches)
    if settings.max_stretch is not None and settings.max_stretch < max(stretches):
        raise FitError(
            f"geometry.continuum.max_stretch ({settings.max_stretch:g}) is below the largest "
            f"hold stretch ({max(stretches):.4g}): the continuum would be fitted short of the "
            f"strip's own far field; raise it or leave it out"
        )
    count = max(2 * START_SPACING, int(np.ceil((top - 1.0) / settings.stretch_step)))
    grid = 1.0 + (top - 1.0) * np.arange(count + 1) / count
    curve = mirror_cell_curve(
        case, grid, comm, lateral_offsets=LATERAL_OFFSETS, with_shear=True, with_viscosity=True
    )
    try:
        return fit_continuum(
            curve,
            settings.tolerance,
            settings.shear_modulus,
            settings.shear_factor,
            settings.offset_degree,
            settings.offset_limit,
            settings.viscosity_factor,
        )
    except FitError as exc:
        raise FitError(f"geometry.continuum: {exc}") from None
