"""The homogenised continuum of a structure, fitted to its mirror cell's W_eff path.

The reduced fracture strip (docs/theory/reduced_strip.md) resolves the lattice only in a
band along the crack line; beyond it stands the continuum of materials.continuum,

    W(F) = sum_(i, j) k_ij a^i b^j,    a = I2/J - 2 (in-plane distortion),  b = J - 1,

whose coefficients are fitted here to what measure.effective measures on the structure's
mirror cell in plane-strain uniaxial tension, free to shrink sideways: at each stretch the
energy W_eff, the nominal stress and the lateral stretch.

The fit in two steps:

1. Linear least squares. At the cell's own states F = diag(lx, ly, 1), W, dW/dly and
   dW/dlx are linear in the coefficients: match W to W_eff, dW/dly to the nominal stress
   and dW/dlx to 0 (the lateral stress the cell does not carry). A law of the family
   that holds the data is recovered exactly.
2. Nonlinear least squares (scipy) on the law's own uniaxial path: for each trial the
   lateral stretch is solved from dW/dlx = 0, then W, stress and lateral stretch compared
   with the cell's. The errors reported are those of the law's own path, followed by
   continuation from stretch 1, not of step 1.

Fit errors per path (only "uniaxial" today): the largest relative error of W over the
error range (default: every fitted stretch > 1 beyond the last one where W_eff <= 0, as the
prestress can make it just above 1), the largest relative error of the
nominal stress there, and the largest absolute error of the lateral stretch. A fit whose
W error exceeds the tolerance, that is laterally unstable at the cell's states
(d2W/dlx2 <= 0), whose own path is lost (no lateral equilibrium) or whose stress falls
with the stretch is refused with a FitError that says what to change.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from softfoam_app.errors import CaseError
from softfoam_app.materials import continuum

DEFAULT_TOLERANCE = 0.005
# Weight of the zero-lateral-stress rows in the linear step, relative to the stress rows.
LATERAL_WEIGHT = 1.0


class FitError(CaseError):
    """The continuum cannot stand for the structure within the tolerance asked for."""


def terms_of_degree(degree: int) -> tuple[tuple[int, int], ...]:
    """Every (i, j) with 1 <= i + j <= degree: the full polynomial of that degree."""
    if degree < 2:
        raise ValueError(f"degree must be >= 2 (a shear and a bulk modulus), got {degree}")
    return tuple((i, n - i) for n in range(1, degree + 1) for i in range(n, -1, -1))


@dataclass(frozen=True)
class ContinuumFit:
    """A fitted continuum law, the data it was fitted to and its errors per path."""

    coefficients: dict[tuple[int, int], float]
    stretches: tuple[float, ...]
    error_range: tuple[float, float]
    errors: dict[str, dict[str, float]]
    tolerance: float
    statistics: dict = field(default_factory=dict)

    @property
    def shear_modulus(self) -> float:
        """Initial in-plane shear modulus about F = I (the a-term: W = 2 mu eps_dev^2)."""
        k = self.coefficients
        return 2 * (k.get((1, 0), 0.0))

    def path(self, stretches) -> dict[str, np.ndarray]:
        """The law's own free uniaxial path (continuation from stretch 1)."""
        return continuum.uniaxial_path(stretches, self.coefficients)

    def summary(self) -> dict:
        """What summary.json records: the law, its parameters and the fit errors per path."""
        return {
            "law": "sum k_ij a^i b^j, a = I2/J - 2, b = J - 1 (plane strain)",
            "coefficients": [[i, j, k] for (i, j), k in self.coefficients.items()],
            "stretch_range": [min(self.stretches), max(self.stretches)],
            "error_range": list(self.error_range),
            "fitted_points": len(self.stretches),
            "tolerance": self.tolerance,
            "errors": self.errors,
            "statistics": dict(self.statistics),
        }


def _curve_arrays(curve: dict):
    s = np.asarray(curve["stretch"], dtype=float)
    W = np.asarray(curve["W_eff"], dtype=float)
    sigma = np.asarray(curve["nominal_stress"], dtype=float)
    lx = np.asarray(curve["lateral_stretch"], dtype=float)
    if not (len(s) == len(W) == len(sigma) == len(lx)):
        raise ValueError(
            "curve: stretch, W_eff, nominal_stress and lateral_stretch differ in length"
        )
    if not all(np.all(np.isfinite(v)) for v in (s, W, sigma, lx)):
        raise ValueError("curve: non-finite values")
    return s, W, sigma, lx


def _design(lx, ly, terms):
    """Columns of W, dW/dly, dW/dlx at the given states, one per term (linear in k)."""
    cols = [continuum.partials(lx, ly, {term: 1.0}) for term in terms]
    return tuple(np.column_stack([q[key] for q in cols]) for key in ("W", "W_ly", "W_lx", "W_lxlx"))


def path_errors(coefficients, curve: dict, error_range=None) -> dict[str, float]:
    """Errors of a law's own uniaxial path against a curve, over error_range (the module
    docstring); NaN where the law's path is lost."""
    s, W, sigma, lx = _curve_arrays(curve)
    model = continuum.uniaxial_path(s, coefficients)
    lo, hi = error_range or (np.nextafter(1.0, 2.0), np.inf)
    inside = (s >= lo) & (s <= hi)
    with np.errstate(invalid="ignore", divide="ignore"):
        errors = {
            "W_eff": float(np.max(np.abs(model["W"][inside] - W[inside]) / np.abs(W[inside]))),
            "nominal_stress": float(
                np.max(
                    np.abs(model["nominal_stress"][inside] - sigma[inside]) / np.abs(sigma[inside])
                )
            ),
            "lateral_stretch": float(np.max(np.abs(model["lateral_stretch"][inside] - lx[inside]))),
        }
    if "lateral_stiffness" in curve:
        k = np.asarray(curve["lateral_stiffness"], dtype=float)[inside]
        own = continuum.partials(model["lateral_stretch"][inside], s[inside], coefficients)
        with np.errstate(invalid="ignore", divide="ignore"):
            errors["lateral_stiffness"] = float(np.max(np.abs(own["W_lxlx"] - k) / np.abs(k)))
    return errors


def fit_continuum(
    curve: dict,
    degree: int = 3,
    tolerance: float = DEFAULT_TOLERANCE,
    error_range: tuple[float, float] | None = None,
    terms: tuple[tuple[int, int], ...] | None = None,
    refine: bool = False,
) -> ContinuumFit:
    """Fit the continuum law to a W_eff curve (effective_energy_curve's or a closed form's).

    curve: stretch, W_eff, nominal_stress and lateral_stretch lists (stretch 1 included,
    W_eff > 0 inside the error range); degree: the polynomial's total degree (terms, if
    given, replaces it: (i, j) exponent pairs); tolerance: the largest relative error of
    W_eff allowed on the law's own path inside error_range (default: every stretch > 1).
    """
    from scipy.optimize import least_squares

    terms = tuple(terms) if terms is not None else terms_of_degree(degree)
    if not tolerance > 0:
        raise ValueError(f"tolerance must be positive, got {tolerance}")
    s, W, sigma, lx = _curve_arrays(curve)
    if len(s) < 3:
        raise ValueError(f"curve: at least 3 stretches needed for a fit, got {len(s)}")
    if not np.any(np.isclose(s, 1.0)):
        raise ValueError("curve: stretch 1 (the undeformed state) must be among the points")
    if error_range is None:
        # Every stretch > 1 from where W_eff stays positive (just above stretch 1 the
        # source's prestress can keep it below zero, and a relative error means nothing).
        order = np.argsort(s)
        nonpositive = [k for k in order if s[k] > 1.0 and W[k] <= 0]
        above = s[(s > 1.0) & (s > (s[nonpositive[-1]] if nonpositive else 1.0))]
        if not len(above):
            raise ValueError("curve: W_eff is positive at no stretch > 1")
        error_range = (float(above.min()), float(s.max()))
    lo, hi = (float(v) for v in error_range)
    inside = (s >= lo) & (s <= hi)
    if not np.any(inside) or np.any(W[inside] <= 0):
        raise ValueError(
            f"curve: W_eff must be positive at every stretch in [{lo}, {hi}] and there must be one"
        )
    # Relative errors of W and stress, floored so that the state at stretch 1 (both of
    # order mu^2/K there) does not dominate.
    w_scale = np.maximum(np.abs(W), 1e-2 * np.max(np.abs(W)))
    s_scale = np.maximum(np.abs(sigma), 1e-2 * np.max(np.abs(sigma)))

    AW, Asy, Asx, Axx = _design(lx, s, terms)
    rows = [AW / w_scale[:, None], Asy / s_scale[:, None], LATERAL_WEIGHT * Asx / s_scale[:, None]]
    rhs = [W / w_scale, sigma / s_scale, np.zeros_like(s)]
    stiffness = curve.get("lateral_stiffness")
    if stiffness is not None:
        # The cell's measured d2W/dlx2: it fixes the sign of the lateral stiffness.
        stiffness = np.asarray(stiffness, dtype=float)
        k_scale = np.maximum(np.abs(stiffness), 1e-2 * np.max(np.abs(stiffness)))
        rows.append(Axx / k_scale[:, None])
        rhs.append(stiffness / k_scale)
    A, rhs = np.vstack(rows), np.concatenate(rhs)
    col = np.linalg.norm(A, axis=0)
    col[col == 0] = 1.0
    x0 = np.linalg.lstsq(A / col, rhs, rcond=None)[0] / col

    def law(x):
        return dict(zip(terms, (float(v) for v in x)))

    coefficients, evaluations, refined = law(x0), 0, False
    if refine:

        def residual(x):
            model = continuum.uniaxial_path(s, law(x), guess=lx)
            out = np.concatenate(
                [
                    (model["W"] - W) / w_scale,
                    (model["nominal_stress"] - sigma) / s_scale,
                    (model["lateral_stretch"] - lx),
                ]
            )
            return np.where(np.isfinite(out), out, 1e3)

        x_scale = np.maximum(np.abs(x0), 1e-6 * np.max(np.abs(x0)))
        result = least_squares(residual, x0, x_scale=x_scale, max_nfev=50 * len(terms))
        evaluations = int(result.nfev)
        # Keep the refinement only where it improves the law's own path (continuation
        # from stretch 1), not just the residual about the cell's states.
        before = path_errors(coefficients, curve, (lo, hi))["W_eff"]
        after = path_errors(law(result.x), curve, (lo, hi))["W_eff"]
        if np.isfinite(after) and (not np.isfinite(before) or after < before):
            coefficients, refined = law(result.x), True

    # The cell's states must be lateral minima of the law, not maxima or saddles: the fit
    # matches W, the stress and a zero lateral stress there, but not the sign of the
    # lateral stiffness d2W/dlx2.
    unstable = continuum.partials(lx, s, coefficients)["W_lxlx"] <= 0
    if np.any(unstable):
        raise FitError(
            f"the fitted continuum is laterally unstable (d2W/dlx2 <= 0) at "
            f"{int(unstable.sum())} of the cell's {len(s)} states (stretches "
            f"{s[unstable].min():.4g}-{s[unstable].max():.4g}): this law cannot hold this "
            f"structure's lateral contraction there; fit another degree (now {len(terms)} "
            f"terms) or a narrower stretch range"
        )
    model = continuum.uniaxial_path(s, coefficients)
    lost = ~np.isfinite(model["lateral_stretch"])
    if np.any(lost):
        raise FitError(
            f"the fitted continuum loses lateral equilibrium on the uniaxial path "
            f"at stretch {s[lost].min():.4g}; fit another degree (now "
            f"{len(terms)} terms) or a narrower stretch range"
        )
    rising = np.diff(model["nominal_stress"][np.argsort(s)])
    if np.any(rising <= 0):
        raise FitError(
            "the fitted continuum's nominal stress falls with the stretch on the "
            "uniaxial path (unstable); fit a lower degree or a narrower range"
        )
    if not coefficients.get((1, 0), 0.0) > 0:
        raise FitError(
            "the fitted continuum has no positive initial shear modulus (coefficient of a^1 b^0)"
        )
    errors = {"uniaxial": path_errors(coefficients, curve, (lo, hi))}
    if not errors["uniaxial"]["W_eff"] <= tolerance:
        raise FitError(
            f"the fitted continuum misses W_eff by "
            f"{100 * errors['uniaxial']['W_eff']:.3g} % on the uniaxial path "
            f"over stretches {lo:.4g}-{hi:.4g} (tolerance {100 * tolerance:.3g} "
            f"%); raise the degree (now {len(terms)} terms) or narrow the range"
        )
    return ContinuumFit(
        coefficients=coefficients,
        stretches=tuple(float(v) for v in s),
        error_range=(float(lo), float(hi)),
        errors=errors,
        tolerance=float(tolerance),
        statistics={"evaluations": evaluations, "refined": refined, "terms": len(terms)},
    )
