"""Double-network gel (chapter 5, docs/theory/dn_gel.md): the material law and its section.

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
alike: the material point (scenes/uniaxial.py) and the 2D fracture model share them.
ufl is imported only when a UFL expression is passed, so that config stays light.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Literal

import numpy as np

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
        I1, mu2, C2, C3
    )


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
    """(5.10) of docs/theory/dn_gel.md: -p g(phi) (J - 1) - phi^2 p^2 / (2 ((1 - phi)^4 + floor)).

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
        return -uniaxial_stress(
            s, damage(uniaxial_invariant(s) - 3, onset, final, shape), mu1, mu2, C2, C3
        )

    best = minimize_scalar(
        minus, bounds=(stretch[i - 1], stretch[i + 1]), method="bounded", options={"xatol": 1e-12}
    )
    return float(-best.fun), float(best.x)


@lru_cache(maxsize=256)
def calibrated_onset(mu1, mu2, C2, C3, yield_stress, final_ratio, shape: StepShape = "cubic"):
    """The dmg onset xi_on (with final = final_ratio * xi_on) whose loading curve yields,
    i.e. peaks, at the nominal stress yield_stress: the calibration rule of
    docs/scenes/uniaxial.md. The peak rises monotonically with the onset."""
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
        raise ValueError(
            f"no dmg onset makes the uniaxial loading curve peak at "
            f"yield_stress = {yield_stress:g} with second_network_modulus = "
            f"{mu2:g} (first_network_modulus = {mu1:g}, yeoh_c2 = {C2:g}, "
            f"yeoh_c3 = {C3:g}, damage_final_ratio = {final_ratio:g})"
        )
    return onset


def _intact_stretch(mu1, mu2, C2, C3, stress):
    from scipy.optimize import brentq

    return brentq(
        lambda s: uniaxial_stress(s, 1.0, mu1, mu2, C2, C3) - stress, 1.0, 1e3, xtol=1e-14
    )


# ------------------------------------------------------------ the uncracked strip (numpy)
def strip_loading(material, stretches, points: int = 4001) -> dict:
    """Plane-strain uniaxial tension of the uncracked strip along its loading path.

    F = diag(lx, l, 1), s_xx = 0; the history xi = max of I1 - 3 follows the path (it grows
    monotonically on it), dmg(xi) degrades the 1st network. W_eff is the loading work
    int_1^l s dl (path dependent: stored energy plus what the damage dissipated), so
    G = W_eff H. Incompressible (lx = 1/l) for the degrading pressure law, lx from
    s_xx = 0 with p = -K (J - 1) for finite_bulk.
    """
    from scipy.optimize import brentq

    mu1 = material.first_network_modulus
    mu2, c2, c3 = material.yeoh
    stretches = sorted(float(s) for s in stretches)
    grid = np.unique(np.concatenate([np.linspace(1.0, max(stretches), points), stretches]))
    lateral, stress, stored, history = [], [], [], []
    xi_max = 0.0
    for lam in grid:

        def slope(lx):
            I1 = lx * lx + lam * lam + 1
            d = material.damage(max(xi_max, I1 - 3))
            return d * mu1 / 2 + second_network_slope(I1, mu2, c2, c3), d

        if material.pressure_law == "finite_bulk":
            K = material.bulk_modulus
            lx = brentq(
                lambda x: 2 * slope(x)[0] * x + K * (x * lam - 1) * lam,
                1e-9,
                1 / lam + 1e-9 + 2 * slope(1 / lam)[0] / (K * lam * lam),
                xtol=1e-15,
            )
            p = -K * (lx * lam - 1)
        else:
            lx = 1 / lam
            p = 2 * slope(lx)[0] * lx / lam  # the multiplier that makes s_xx = 0
        I1 = lx * lx + lam * lam + 1
        xi_max = max(xi_max, I1 - 3)
        a, d = slope(lx)
        lateral.append(lx)
        stress.append(2 * a * lam - p * lx)
        energy = float(elastic_energy(I1, d, mu1, mu2, c2, c3))
        if material.pressure_law == "finite_bulk":
            energy += material.bulk_modulus / 2 * (lx * lam - 1) ** 2
        stored.append(energy)
        history.append(xi_max)
    stress = np.asarray(stress)
    work = np.concatenate([[0.0], np.cumsum(np.diff(grid) * (stress[1:] + stress[:-1]) / 2)])
    at = [int(np.searchsorted(grid, s)) for s in stretches]
    xi_at = [history[i] for i in at]
    return {
        "method": "loading path of the material law (plane-strain uniaxial tension)",
        "stretch": stretches,
        "W_eff": [float(work[i]) for i in at],
        "nominal_stress": [float(stress[i]) for i in at],
        "lateral_stretch": [float(lateral[i]) for i in at],
        "stored_energy": [stored[i] for i in at],
        "far_field_xi": xi_at,
        "far_field_damage": [float(material.damage(x)) for x in xi_at],
    }


def budiansky_hutchinson_height(material, gamma: float, nu: float = 0.5) -> dict:
    """H = sqrt(3)(1+nu)^2/(12 pi) (K/sigma_c)^2 for a crack of toughness gamma.

    K^2 = E' gamma with the plane-strain modulus E' = 4 (mu1 + mu2) of the intact,
    incompressible gel; sigma_c = the uniaxial yield stress (the loading curve's peak)
    stands for the critical stress of the transformation (a documented choice).
    """
    mu1 = material.first_network_modulus
    peak = uniaxial_peak(
        mu1,
        *material.yeoh,
        material.damage_onset_value,
        material.damage_final_value,
        material.damage_shape,
    )
    if peak is None or gamma is None:
        return {"height": None, "sigma_c": None}
    modulus = 4 * (mu1 + material.second_network_modulus)
    sigma_c = peak[0]
    K2 = modulus * gamma
    height = np.sqrt(3) * (1 + nu) ** 2 / (12 * np.pi) * K2 / sigma_c**2
    return {
        "height": float(height / material.intrinsic_length),
        "sigma_c": sigma_c,
        "plane_strain_modulus": modulus,
        "nu": nu,
    }


# ------------------------------------------------- Gamma against W_hys over a sweep (numpy)
def hysteresis_energy(material) -> float:
    """W_hys of a load to full 1st-network damage and back: int W1st(xi) (-d dmg), the
    uniaxial scene's W_hys_damage_integral (docs/scenes/uniaxial.md)."""
    from scipy.integrate import quad

    onset, final = material.damage_onset_value, material.damage_final_value
    value, _ = quad(
        lambda x: (
            first_network_energy(x + 3, material.first_network_modulus)
            * -float(material.damage_slope(x))
        ),
        onset,
        final,
        epsabs=1e-14,
        epsrel=1e-12,
        limit=200,
    )
    return float(value)
