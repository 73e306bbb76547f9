"""The chapter-2 energy (docs/theory/foam.md, Eqs. 2.2-2.4), written once.

    W = g(phi) Ws0(F) + (1 - g(phi)) Wc + kappa/2 |Grad phi|^2
        - p g(phi) (det F - 1) - p^2 / (2 K)

F is the plane-strain deformation gradient given as its in-plane 2x2 block (F33 = 1).
With Ws0 = mu/2 (F:F - 3) the reference state carries a small prestress (stress-free at
det F = 1 - mu/K); that is the source's form and the default.
"""

from __future__ import annotations

import ufl


def degradation(phi):
    """g(phi) = 4 phi^3 - 3 phi^4: g(0) = 0, g(1) = 1, g'(0) = g'(1) = 0."""
    return 4 * phi**3 - 3 * phi**4


def neo_hookean(F2, mu):
    """Ws0 = mu/2 (F:F - 3) of the 3x3 plane-strain F = diag(F2, 1)."""
    return mu / 2 * (ufl.inner(F2, F2) + 1 - 3)


def pressure_term(F2, p, phi, K):
    """-p g(phi) (det F - 1) - p^2/(2K): stationarity in p gives p = -g K (J - 1)."""
    return -p * degradation(phi) * (ufl.det(F2) - 1) - p**2 / (2 * K)


def crack_energy(phi, Wc, kappa):
    """(1 - g) Wc + kappa/2 |Grad phi|^2: what broken material and its gradient cost."""
    return (1 - degradation(phi)) * Wc + kappa / 2 * ufl.inner(ufl.grad(phi), ufl.grad(phi))


def strain_energy(F2, p, phi, mu, K):
    """The stored elastic part g Ws0 plus the pressure term."""
    return degradation(phi) * neo_hookean(F2, mu) + pressure_term(F2, p, phi, K)


def free_energy(F2, p, phi, mu, K, Wc, kappa):
    """The whole density W of Eq. 2.2-2.4."""
    return strain_energy(F2, p, phi, mu, K) + crack_energy(phi, Wc, kappa)


def eliminated_pressure(F2, phi, K):
    """p = -g K (det F - 1): the stationary point of pressure_term in p."""
    return -degradation(phi) * K * (ufl.det(F2) - 1)


def compressible_pressure_term(F2, phi, K):
    """pressure_term at its stationary p: g^2 K/2 (det F - 1)^2 (displacement-only form)."""
    return degradation(phi) ** 2 * K / 2 * (ufl.det(F2) - 1) ** 2


def compressible_strain_energy(F2, phi, mu, K):
    """strain_energy with p eliminated: the same continuum model without a pressure field."""
    return degradation(phi) * neo_hookean(F2, mu) + compressible_pressure_term(F2, phi, K)


def pressure_stabilisation(p, alpha, h, mu):
    """Brezzi-Pitkaranta: -alpha h^2/(2 mu) |Grad p|^2, concave in p like -p^2/(2K)."""
    return -alpha * h**2 / (2 * mu) * ufl.inner(ufl.grad(p), ufl.grad(p))


def degradation_slope(phi):
    """g'(phi) = 12 phi^2 (1 - phi)."""
    return 12 * phi**2 * (1 - phi)
