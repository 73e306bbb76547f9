"""The homogenised continuum of a structured strip: one isotropic plane-strain law, written once.

    W(F) = sum_(i, j) k_ij a^i b^j,    a = I2 / J - 2 >= 0,    b = J - 1,

with I2 = F2:F2 the in-plane first invariant of the plane-strain F = diag(F2, 1) and
J = det F2: a polynomial in the in-plane distortion a (zero exactly when the in-plane
stretches are equal) and the area change b (docs/theory/reduced_strip.md). The terms are
given as (i, j) exponent pairs with i + j >= 1, so W(I) = 0. The family holds the intact
chapter-2 solid with the pressure eliminated exactly,

    mu/2 (I2 - 2) + K/2 (J - 1)^2 = mu/2 (a + a b + 2 b) + K/2 b^2,

and, through the linear term in b, the same small prestress at F = I as the structure it
stands for. energy() takes numbers, numpy arrays or UFL expressions alike.

The uniaxial path is the mirror cell's: plane-strain tension with stretch ly along y, the
lateral stretch lx free (zero lateral nominal stress, dW/dlx = 0).
"""

from __future__ import annotations

import numpy as np

NEWTON_TOL = 1e-13
NEWTON_MAX = 50


def bulk_solid(mu: float, K: float) -> dict[tuple[int, int], float]:
    """The coefficients of the intact chapter-2 solid (pressure eliminated)."""
    return {(1, 0): mu / 2, (1, 1): mu / 2, (0, 1): mu, (0, 2): K / 2}


def energy(a, b, coefficients: dict[tuple[int, int], float]):
    """W of the distortion a = I2/J - 2 and the area change b = J - 1."""
    total = 0
    for (i, j), k in coefficients.items():
        total = total + k * a**i * b**j
    return total


def invariants(F2):
    """(a, b) of a UFL in-plane deformation gradient F2."""
    import ufl

    J = ufl.det(F2)
    return ufl.inner(F2, F2) / J - 2, J - 1


def density(F2, coefficients: dict[tuple[int, int], float]):
    """W of a UFL in-plane deformation gradient F2 (plane strain, F33 = 1)."""
    return energy(*invariants(F2), coefficients)


def _power(x, n: int, order: int):
    """The order-th derivative of x^n (0 where order > n)."""
    if order > n:
        return np.zeros_like(x)
    factor = 1.0
    for q in range(order):
        factor *= n - q
    return factor * x ** (n - order)


def partials(lx, ly, coefficients) -> dict[str, np.ndarray]:
    """W, dW/dlx, dW/dly, d2W/dlx2 at F = diag(lx, ly, 1) (numpy arrays)."""
    lx, ly = np.asarray(lx, dtype=float), np.asarray(ly, dtype=float)
    a = lx / ly + ly / lx - 2
    b = lx * ly - 1
    a_x, a_y, a_xx = 1 / ly - ly / lx**2, 1 / lx - lx / ly**2, 2 * ly / lx**3
    b_x, b_y = ly, lx
    W = Wa = Wb = Waa = Wab = Wbb = 0.0
    for (i, j), k in coefficients.items():
        W = W + k * _power(a, i, 0) * _power(b, j, 0)
        Wa = Wa + k * _power(a, i, 1) * _power(b, j, 0)
        Wb = Wb + k * _power(a, i, 0) * _power(b, j, 1)
        Waa = Waa + k * _power(a, i, 2) * _power(b, j, 0)
        Wab = Wab + k * _power(a, i, 1) * _power(b, j, 1)
        Wbb = Wbb + k * _power(a, i, 0) * _power(b, j, 2)
    return {
        "W": W + 0 * a,
        "W_lx": Wa * a_x + Wb * b_x,
        "W_ly": Wa * a_y + Wb * b_y,
        "W_lxlx": Waa * a_x**2 + 2 * Wab * a_x * b_x + Wbb * b_x**2 + Wa * a_xx,
    }


def lateral_equilibrium(stretch, coefficients, guess) -> np.ndarray:
    """The lateral stretch with dW/dlx = 0 at each stretch, by Newton from guess.

    NaN where Newton fails, leaves lx > 0 or lands on a maximum (d2W/dlx2 <= 0).
    """
    ly = np.asarray(stretch, dtype=float)
    lx = np.array(guess, dtype=float, copy=True)
    with np.errstate(all="ignore"):
        for _ in range(NEWTON_MAX):
            q = partials(lx, ly, coefficients)
            step = q["W_lx"] / q["W_lxlx"]
            lx = lx - step
            if np.all(np.abs(step) <= NEWTON_TOL * np.abs(lx)):
                break
        q = partials(lx, ly, coefficients)
        bad = (
            ~np.isfinite(lx)
            | (lx <= 0)
            | ~(q["W_lxlx"] > 0)
            | ~(np.abs(q["W_lx"]) <= 1e-10 * (np.abs(q["W_ly"]) + np.abs(q["W_lxlx"])))
        )
    lx[bad] = np.nan
    return lx


def uniaxial_path(
    stretches, coefficients, guess=None, max_step: float = 0.02
) -> dict[str, np.ndarray]:
    """Lateral stretch, W and nominal stress s_yy = dW/dly on the free uniaxial path.

    Without a guess the path is followed by continuation from stretch 1 (lx = 1 there), in
    steps of at most max_step, so the state found is the one connected to the undeformed
    state (NaN from where it is lost); with a guess (a lateral stretch per stretch) Newton
    starts from it.
    """
    ly = np.asarray(stretches, dtype=float)
    if guess is None:
        lx = np.full_like(ly, np.nan)
        current_s, current_lx = 1.0, 1.0
        for k in np.argsort(ly):
            n = max(1, int(np.ceil(abs(ly[k] - current_s) / max_step)))
            for s in np.linspace(current_s, ly[k], n + 1)[1:]:
                current_lx = float(
                    lateral_equilibrium(np.array([s]), coefficients, np.array([current_lx]))[0]
                )
                if not np.isfinite(current_lx):
                    break
            if not np.isfinite(current_lx):
                break  # the path is lost: this stretch and every larger one stay NaN
            current_s, lx[k] = ly[k], current_lx
    else:
        lx = lateral_equilibrium(ly, coefficients, guess)
    q = partials(lx, ly, coefficients)
    return {"stretch": ly, "lateral_stretch": lx, "W": q["W"], "nominal_stress": q["W_ly"]}
