"""Double-network gel (chapter 5, MODEL.md section 2): the material law and its section.

Convention of this material: phi = 0 intact, phi = 1 broken.

    W1st = mu1/2 (I1 - 3)                                          (5.6)
    W2nd = mu2/2 [(I1 - 3) + C2 (I1 - 3)^2 + C3 (I1 - 3)^3]        (5.7, Yeoh)
    We   = d W1st + W2nd,   d = dmg(xi),  xi = max over the history of I1 - 3   (5.8)
    W    = d W1st + g(phi) W2nd + (1 - g(phi)) Wc + kappa/2 |Grad phi|^2
           + pressure term (5.10),   g(phi) = 1 - 3 phi^2 + 2 phi^3            (5.9)

The damage d is dissipative: it multiplies the 1st network's stress and is never
differentiated through the energy. Every energy here therefore takes d as a given number
(or a frozen history field); put dmg(max(xi_n, I1 - 3)) in its place only in a stress or a
residual, never inside an energy that is then differentiated (that would make loading and
unloading follow one potential and the hysteresis exactly zero). The consistent tangent of
such a residual may include d dmg/d xi on loading (damage_slope).

The functions take invariants (I1, J) or F as numbers, numpy arrays or UFL expressions
alike: the material point (scenes/dn_uniaxial.py) and the 2D fracture model share them.
ufl is imported only when a UFL expression is passed, so that config stays light.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from ..schema import NonNegative, Positive, Section
from .scatter import Scatter

StepShape = Literal["linear", "cubic", "quintic"]


def _is_ufl(x) -> bool:
    return type(x).__module__.split(".")[0] == "ufl"


def _max(a, b):
    if _is_ufl(a) or _is_ufl(b):
        import ufl

        return ufl.max_value(a, b)
    return np.maximum(a, b)


def _clamp01(t):
    if _is_ufl(t):
        import ufl

        return ufl.max_value(0.0, ufl.min_value(t, 1.0))
    return np.clip(t, 0.0, 1.0)


# ------------------------------------------------------------------------ the damage step
def smooth_step(t, shape: StepShape = "cubic"):
    """A step from 0 at t <= 0 to 1 at t >= 1: linear (C0), cubic (C1) or quintic (C2)."""
    t = _clamp01(t)
    if shape == "linear":
        return t
    if shape == "cubic":
        return t * t * (3 - 2 * t)
    if shape == "quintic":
        return t**3 * (10 - 15 * t + 6 * t * t)
    raise ValueError(f"unknown step shape {shape!r}")


def smooth_step_slope(t, shape: StepShape = "cubic"):
    """d smooth_step / dt (zero outside 0 < t < 1)."""
    if shape == "linear":
        inside = 1.0
    elif shape == "cubic":
        inside = 6 * t * (1 - t)
    elif shape == "quintic":
        inside = 30 * t * t * (1 - t) ** 2
    else:
        raise ValueError(f"unknown step shape {shape!r}")
    if _is_ufl(t):
        import ufl

        return ufl.conditional(ufl.And(ufl.gt(t, 0.0), ufl.lt(t, 1.0)), inside, 0.0)
    t = np.asarray(t, dtype=float)
    return np.where((t > 0) & (t < 1), inside, 0.0)


def damage(xi, onset: float, final: float, shape: StepShape = "cubic"):
    """dmg(xi): 1 for xi <= onset, a smooth monotone fall, 0 for xi >= final (Fig. 5.5)."""
    return 1 - smooth_step((xi - onset) / (final - onset), shape)


def damage_slope(xi, onset: float, final: float, shape: StepShape = "cubic"):
    """d dmg / d xi (<= 0): only for a tangent on loading and the dissipation rate."""
    return -smooth_step_slope((xi - onset) / (final - onset), shape) / (final - onset)


# ------------------------------------------------------------------------------ energies
def degradation(phi):
    """g(phi) = 1 - 3 phi^2 + 2 phi^3: g(0) = 1 intact, g(1) = 0 broken, g'(0) = g'(1) = 0."""
    return 1 - 3 * phi**2 + 2 * phi**3


def first_network_energy(I1, mu1):
    """W1st = mu1/2 (I1 - 3), undamaged (5.6)."""
    return mu1 / 2 * (I1 - 3)


def second_network_energy(I1, mu2, C2, C3):
    """W2nd = mu2/2 [x + C2 x^2 + C3 x^3], x = I1 - 3 (5.7)."""
    x = I1 - 3
    return mu2 / 2 * (x + C2 * x**2 + C3 * x**3)


def second_network_slope(I1, mu2, C2, C3):
    """dW2nd/dI1 = mu2/2 (1 + 2 C2 x + 3 C3 x^2)."""
    x = I1 - 3
    return mu2 / 2 * (1 + 2 * C2 * x + 3 * C3 * x**2)


def elastic_energy(I1, d, mu1, mu2, C2, C3, phi=0.0):
    """d W1st + g(phi) W2nd, with d a given (frozen) damage value (5.8, 5.9)."""
    return d * first_network_energy(I1, mu1) + degradation(phi) * second_network_energy(
        I1, mu2, C2, C3)


def nominal_stress(F, d, mu1, mu2, C2, C3, phi=0.0):
    """The incompressible part of s = dW/dF at fixed d: 2 (d mu1/2 + g dW2nd/dI1) F.

    F is 3x3 (a numpy array or a UFL tensor); the caller adds the pressure's share.
    """
    if _is_ufl(F):
        import ufl

        I1 = ufl.tr(F.T * F)
    else:
        F = np.asarray(F, dtype=float)
        I1 = float(np.sum(F * F))
    slope = d * mu1 / 2 + degradation(phi) * second_network_slope(I1, mu2, C2, C3)
    return 2 * slope * F


def crack_energy(phi, grad_phi_squared, Wc, kappa):
    """(1 - g(phi)) Wc + kappa/2 |Grad phi|^2: what broken 2nd network and its gradient cost."""
    return (1 - degradation(phi)) * Wc + kappa / 2 * grad_phi_squared


def pressure_term(J, p, phi, floor: float = 1.0e-6):
    """(5.10) as MODEL.md reads it: -p g(phi) (J - 1) - phi^2 p^2 / (2 ((1 - phi)^4 + floor)).

    Stationarity in p: p = -g ((1 - phi)^4 + floor) / phi^2 (J - 1): an infinite bulk
    modulus at phi = 0 (p a true Lagrange multiplier, exact incompressibility) and p -> 0
    at phi = 1, where the floor keeps the coefficient finite (1/floor).
    """
    return -p * degradation(phi) * (J - 1) - phi**2 * p**2 / (2 * ((1 - phi) ** 4 + floor))


def pressure_term_finite(J, p, phi, bulk_modulus: float):
    """The finite-K variant, as in chapter 2: -p g(phi) (J - 1) - p^2 / (2 K); p = -g K (J - 1)."""
    return -p * degradation(phi) * (J - 1) - p**2 / (2 * bulk_modulus)


# ------------------------------------------------------------- homogeneous uniaxial tension
def uniaxial_invariant(stretch):
    """I1 of incompressible uniaxial tension, F = diag(l, l^-1/2, l^-1/2): l^2 + 2/l."""
    return stretch**2 + 2 / stretch


def uniaxial_stress(stretch, d, mu1, mu2, C2, C3):
    """Nominal stress of incompressible uniaxial tension at damage d: 2 (l - l^-2) dW/dI1."""
    I1 = uniaxial_invariant(stretch)
    return 2 * (stretch - stretch**-2) * (d * mu1 / 2 + second_network_slope(I1, mu2, C2, C3))


def uniaxial_stretch(invariant_excess):
    """The stretch l >= 1 at which l^2 + 2/l - 3 equals invariant_excess (numpy)."""
    from scipy.optimize import brentq

    xi = float(invariant_excess)
    if xi <= 0:
        return 1.0
    return brentq(lambda s: s * s + 2 / s - 3 - xi, 1.0, 2.0 + np.sqrt(xi), xtol=1e-14)


def uniaxial_peak(mu1, mu2, C2, C3, onset, final, shape: StepShape = "cubic"):
    """The yield point of the monotone loading curve: its first local maximum.

    It lies in onset <= xi <= final (outside that range dmg is constant and the curve
    rises). Returns (nominal stress, stretch), or None where the curve has no maximum
    (the 2nd network out-stiffens the loss of the 1st).
    """
    from scipy.optimize import minimize_scalar

    lo, hi = uniaxial_stretch(onset), uniaxial_stretch(final)
    stretch = np.linspace(lo, hi, 801)
    d = damage(uniaxial_invariant(stretch) - 3, onset, final, shape)
    stress = uniaxial_stress(stretch, d, mu1, mu2, C2, C3)
    falls = np.nonzero(np.diff(stress) < 0)[0]
    if falls.size == 0:
        return None
    i = max(int(falls[0]), 1)

    def minus(s):
        return -uniaxial_stress(s, damage(uniaxial_invariant(s) - 3, onset, final, shape),
                                mu1, mu2, C2, C3)

    best = minimize_scalar(minus, bounds=(stretch[i - 1], stretch[i + 1]), method="bounded",
                           options={"xatol": 1e-12})
    return float(-best.fun), float(best.x)


@lru_cache(maxsize=256)
def calibrated_onset(mu1, mu2, C2, C3, yield_stress, final_ratio, shape: StepShape = "cubic"):
    """The dmg onset xi_on (with final = final_ratio * xi_on) whose loading curve yields,
    i.e. peaks, at the nominal stress yield_stress: the calibration rule of
    docs/dn_gel/uniaxial.md. The peak rises monotonically with the onset."""
    from scipy.optimize import brentq

    def excess(onset):
        peak = uniaxial_peak(mu1, mu2, C2, C3, onset, final_ratio * onset, shape)
        return (peak[0] if peak else np.inf) - yield_stress

    # The intact branch reaches the yield stress at xi_i: the onset lies just below it
    # (at it, for the kinked linear step).
    xi_intact = uniaxial_invariant(_intact_stretch(mu1, mu2, C2, C3, yield_stress)) - 3
    lo, hi = 1e-3 * xi_intact, 2 * xi_intact
    onset = None
    if excess(lo) <= 0 <= excess(hi):
        onset = float(brentq(excess, lo, hi, xtol=1e-14, rtol=1e-13))
        if abs(excess(onset)) > 1e-9 * yield_stress:  # a jump (the peak appears), not a root
            onset = None
    if onset is None:
        raise ValueError(f"no dmg onset makes the uniaxial loading curve peak at "
                         f"yield_stress = {yield_stress:g} with second_network_modulus = "
                         f"{mu2:g} (first_network_modulus = {mu1:g}, yeoh_c2 = {C2:g}, "
                         f"yeoh_c3 = {C3:g}, damage_final_ratio = {final_ratio:g})")
    return onset


def _intact_stretch(mu1, mu2, C2, C3, stress):
    from scipy.optimize import brentq

    return brentq(lambda s: uniaxial_stress(s, 1.0, mu1, mu2, C2, C3) - stress, 1.0, 1e3,
                  xtol=1e-14)


# ------------------------------------------------------------------------------ section
class DNGel(Section):
    """Neo-Hookean 1st network damaged by the history of I1 - 3, Yeoh 2nd network."""

    kind: Literal["dn_gel"] = "dn_gel"
    """dn_gel (chapter 5); in a fracture case material.kind selects it."""
    first_network_modulus: Positive = 1.0
    """mu1 of W1st = mu1/2 (I1 - 3); the unit of stresses in chapter 5."""
    second_network_modulus: Positive = 0.05
    """mu2 of the Yeoh 2nd network; Fig. 5.8 runs 0.5 to 0.0005 (with mu1 = 1)."""
    yeoh_c2: float = 2.0
    """C2 of W2nd = mu2/2 [x + C2 x^2 + C3 x^3], x = I1 - 3. Not given in the source: chosen,
    with yeoh_c3, so that at yield 0.75 mu1 the transformation strain spans 14 % (mu2 = 0.5)
    to 443 % (mu2 = 0.0005), the source's 15 % to 400 % (docs/dn_gel/uniaxial.md)."""
    yeoh_c3: NonNegative = 0.05
    """C3 of the Yeoh 2nd network (the stiffening at large stretch); a documented choice."""
    damage_onset: Positive | None = None
    """xi = max(I1 - 3) at which dmg starts to fall. None: calibrated from yield_stress (the
    onset whose uniaxial loading curve peaks at yield_stress; see damage_onset_value)."""
    damage_final_ratio: Annotated[float, Field(gt=1)] = 2.0
    """xi_final / xi_onset: dmg reaches 0 at this multiple of the onset (a documented choice:
    short enough that the 1st network is gone before the plateau ends at every mu2)."""
    damage_shape: StepShape = "cubic"
    """The smooth step of dmg between onset and final: linear, cubic (C1) or quintic (C2)."""
    yield_stress: Positive = 0.75
    """Nominal uniaxial yield stress (the loading curve's peak) that the onset is calibrated
    to when damage_onset is None; 0.75 mu1 in Fig. 5.8."""
    fracture_energy_density: Positive = 1.0
    """Wc, the energy density that breaking the 2nd network costs; Wc/mu1 = 1 is a
    documented choice (the source leaves it undefined)."""
    intrinsic_length: Positive = 1.0
    """r = sqrt(kappa / Wc)."""
    mobility: Positive = 1.0
    """m of the phase kinetics (chapter 2's value)."""
    viscosity: NonNegative = 1.0e-4
    """eta of the viscous stress (chapter 2's eta m = 1e-4)."""
    pressure_law: Literal["degrading", "finite_bulk"] = "degrading"
    """degrading: (5.10), -p g (J - 1) - phi^2 p^2 / (2 ((1 - phi)^4 + floor)), incompressible
    where intact; finite_bulk: -p g (J - 1) - p^2 / (2 K) with bulk_modulus, for comparison."""
    compliance_floor: Positive = 1.0e-6
    """floor added to (1 - phi)^4 in the degrading pressure law, where it is singular (phi = 1)."""
    bulk_modulus: Positive = 1000.0
    """K of the finite_bulk pressure law (used only there), in units of mu1."""
    scatter: Scatter = Scatter()
    """Scatter of both moduli (one field) and of sqrt(kappa Wc) (another), as the foam's;
    used by the scenes on a mesh (fracture, neck), not by the material-point scene."""

    @model_validator(mode="after")
    def _onset_can_be_calibrated(self):
        if self.damage_onset is None:
            try:
                self.damage_onset_value
            except ValueError as exc:
                raise ValueError(f"{exc}; give damage_onset instead") from None
        return self

    @property
    def kappa(self) -> float:
        return self.fracture_energy_density * self.intrinsic_length**2

    @property
    def yeoh(self) -> tuple[float, float, float]:
        """(mu2, C2, C3)."""
        return self.second_network_modulus, self.yeoh_c2, self.yeoh_c3

    @property
    def damage_onset_value(self) -> float:
        """The onset in use: damage_onset, or the one calibrated from yield_stress."""
        if self.damage_onset is not None:
            return self.damage_onset
        return calibrated_onset(self.first_network_modulus, *self.yeoh, self.yield_stress,
                                self.damage_final_ratio, self.damage_shape)

    @property
    def damage_final_value(self) -> float:
        return self.damage_final_ratio * self.damage_onset_value

    def damage(self, xi):
        """dmg(xi) with this section's onset, final value and shape."""
        return damage(xi, self.damage_onset_value, self.damage_final_value, self.damage_shape)

    def history_damage(self, I1, xi_previous):
        """dmg(max(xi_n, I1 - 3)): the damage of the current step given the last accepted
        history xi_n. For stresses and residuals only, never inside a differentiated energy."""
        return self.damage(_max(xi_previous, I1 - 3))

    def damage_slope(self, xi):
        return damage_slope(xi, self.damage_onset_value, self.damage_final_value,
                            self.damage_shape)

    def pressure(self, J, p, phi):
        """The pressure term of the chosen pressure_law."""
        if self.pressure_law == "finite_bulk":
            return pressure_term_finite(J, p, phi, self.bulk_modulus)
        return pressure_term(J, p, phi, self.compliance_floor)
