"""Closed forms of the intact foam model, for W_eff and for verification.

Plane-strain uniaxial tension: F = diag(lx, ly, 1), nominal stress s_xx = 0. Eliminating
the pressure (p = -K (J - 1)) leaves W(lx, ly) = mu/2 (lx^2 + ly^2 - 2) + K/2 (J - 1)^2
with J = lx ly, minimised over lx.
"""

from __future__ import annotations

import math

import numpy as np

from softfoam_app.materials import foam


def uniaxial_state(stretch: float, mu: float, K: float) -> dict[str, float]:
    """Lateral stretch, pressure, nominal stress and energy density at a given stretch."""
    # s_xx = mu lx + K (lx ly - 1) ly = 0 is linear in lx.
    ly = stretch
    lx = K * ly / (mu + K * ly**2)
    J = lx * ly
    p = -K * (J - 1)
    energy = mu / 2 * (lx**2 + ly**2 - 2) + K / 2 * (J - 1) ** 2
    nominal_stress = mu * ly - p * lx
    return {
        "lateral_stretch": lx,
        "pressure": p,
        "nominal_stress": nominal_stress,
        "energy_density": energy,
        "jacobian": J,
    }


def reference_jacobian(mu: float, K: float) -> float:
    """det F at which the stress-free state lies (the prestress of the source's form)."""
    # Stress free under equal in-plane stretch l: mu l + K (l^2 - 1) l = 0.
    l = math.sqrt(1 - mu / K)
    return l * l


def bulk_fracture_energy(
    Wc: float, kappa: float, degradation=foam.degradation, n: int = 20001
) -> float:
    """Gamma_bulk = 2 sqrt(2 kappa Wc) int_0^1 sqrt(1 - g) dphi (the 1D profile).

    g is the model's degradation function; the integral over the whole of [0, 1] does not
    depend on which end is intact (the foam's g has phi = 1 intact, the DN gel's phi = 0).
    """
    phi = np.linspace(0.0, 1.0, n)
    g = degradation(phi)
    integrand = np.sqrt(np.clip(1 - g, 0, None))
    return 2 * math.sqrt(2 * kappa * Wc) * float(np.trapezoid(integrand, phi))


def stretch_for_energy(target: float, mu: float, K: float) -> float:
    """The stretch at which the uniaxial energy density equals target."""
    from scipy.optimize import brentq

    return brentq(lambda s: uniaxial_state(s, mu, K)["energy_density"] - target, 1.0, 50.0)
