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


def broken_column(
    stretch: float,
    height: float,
    mu: float,
    K: float,
    Wc: float,
    kappa: float,
    tol: float = 1e-8,
    start=None,
) -> dict:
    """The far wake of a crack along the mid-line of a strip held at `stretch`.

    Far behind a steady crack nothing depends on x, so the wake is a column: on the half
    height 0 <= y <= Y = H/2, F = diag(a, b(y)), the x-stretch a uniform, u_y = 0 on the
    line and (stretch - 1) Y on the top, no net x-force (the strip's free end). With the
    pressure eliminated the density is
        e = g Ws0(a, b) + g^2 K/2 (ab - 1)^2 + (1 - g) Wc + kappa/2 phi'^2,
    equilibrium makes P_yy = g mu b + g^2 K a (ab - 1) one constant t (the traction the
    line still carries), linear in b, and phi solves kappa phi'' = de/dphi with
    phi' = 0 on the line and on the top. Solved as a boundary-value problem with t and
    a as its parameters (scipy's collocation, relative residual tol); the broken branch
    is the solution with phi on the line below 1/2.

    Returns the column's energy per unit length of both halves ('energy', its
    'crack_energy' and 'strain_energy' parts), phi on the line, t and a. As the opening
    grows, phi on the line falls towards 0 and the crack part towards the 1D profile's
    bulk_fracture_energy.
    """
    from scipy.integrate import solve_bvp

    Y = height / 2
    top = (stretch - 1) * Y

    def rhs(y, s, p):
        phi, q = s[0], s[1]
        t, a = p
        g = foam.degradation(phi)
        b = (t + g * g * K * a) / (g * mu + g * g * K * a * a)
        J = a * b
        ws0 = mu / 2 * (a * a + b * b - 2)
        dq = foam.degradation_slope(phi) / kappa * (ws0 + g * K * (J - 1) ** 2 - Wc)
        pxx = g * mu * a + g * g * K * (J - 1) * b
        strain = g * ws0 + g * g * K / 2 * (J - 1) ** 2
        crack = (1 - g) * Wc + kappa / 2 * q * q
        return np.vstack([q, dq, b - 1, pxx, 2 * crack, 2 * strain])

    def bc(s0, s1, p):
        return np.array([s0[1], s1[1], s0[2], s1[2] - top, s0[3], s1[3], s0[4], s0[5]])

    def attempt(y, s, p):
        with np.errstate(all="ignore"):
            sol = solve_bvp(rhs, bc, y, s, p=p, tol=tol, max_nodes=200000)
        return sol if sol.status == 0 and sol.y[0, 0] < 0.5 else None

    sol = None
    if start is not None:  # a neighbouring column: its profile, extended to Y, the top moved
        y0, s0, p0 = start.x, start.y.copy(), start.p
        if Y > y0[-1]:
            extra = np.linspace(y0[-1], Y, 100)[1:]
            s0 = np.hstack([s0, np.repeat(s0[:, -1:], extra.size, axis=1)])
            y0 = np.concatenate([y0, extra])
        else:
            y0 = y0 * Y / y0[-1]
        s0[2] *= top / s0[2, -1]
        sol = attempt(y0, s0, p0)
    y = np.concatenate([[0.0], np.geomspace(1e-6, 1, 300), np.linspace(1.01, max(Y, 1.02), 300)])
    y = y[y <= Y] if Y > 1.02 else np.linspace(0, Y, 601)
    y[-1] = Y
    # phi on the line: first the estimate phi_0 = kappa / (8 mu delta^2) (the saving of the
    # line's crack energy against the opening's strain energy through g ~ 4 phi^3)
    estimate = min(0.1, max(0.002, kappa / (8 * mu * max(top, 1e-3) ** 2)))
    for line_phi in (estimate, 0.03, 0.01, 0.06, 0.003, 0.1) if sol is None else ():
        guess = _column_guess(y, line_phi, top, mu, K, Wc, kappa, rhs)
        if guess is not None:
            sol = attempt(y, *guess)
        if sol is not None:
            break
    if sol is None:
        raise RuntimeError(
            f"broken_column: no broken column found at stretch {stretch}, height {height}"
        )
    crack, strain = float(sol.y[4, -1]), float(sol.y[5, -1])
    return {
        "stretch": stretch,
        "height": height,
        "energy": crack + strain,
        "crack_energy": crack,
        "strain_energy": strain,
        "line_phi": float(sol.y[0, 0]),
        "traction": float(sol.p[0]),
        "lateral_stretch": float(sol.p[1]),
        "top_displacement": top,
        "nodes": int(sol.x.size),
        "solution": sol,
    }


def slow_crack_limit(
    height: float, mu: float, K: float, Wc: float, kappa: float, tol: float = 1e-8
) -> dict:
    """Gamma_0 of a strip of height H: the G a steady crack needs as v -> 0.

    Energy balance of a steady crack: W_eff H = (the wake column's energy) + (dissipation
    per unit advance), and the dissipation vanishes with v. So G(0) is broken_column's
    energy at the stretch where W_eff(stretch) H equals it (found by Newton: the column's
    energy changes with the stretch by its traction times H). Both energies count from the
    undeformed state (W(I) = 0), as G = W_eff H does, so the relaxed wake, whose material
    has the energy -mu^2/(2K) of the prestressed form, enters with its height.
    """
    gamma = bulk_fracture_energy(Wc, kappa)
    stretch = stretch_for_energy(gamma / height, mu, K)
    column = None
    if height > 40 * math.sqrt(kappa / Wc):
        # Tall: from the column of half the height at the same top displacement, then the
        # top raised in steps of at most 15 %.
        column = slow_crack_limit(height / 2, mu, K, Wc, kappa, tol)
        top, target = column["top_displacement"], (stretch - 1) * height / 2
        while True:
            column = broken_column(
                1 + 2 * top / height,
                height,
                mu,
                K,
                Wc,
                kappa,
                tol=tol,
                start=column["solution"],
            )
            if top == target:
                break
            top = min(top * 1.15, target) if target > top else max(top / 1.15, target)
    # Newton on f = W_eff H - E: f' = (nominal stress - t) H (virtual work on the column).
    for _ in range(30):
        start = column["solution"] if column else None
        column = broken_column(stretch, height, mu, K, Wc, kappa, tol=tol, start=start)
        far = uniaxial_state(stretch, mu, K)
        f = far["energy_density"] * height - column["energy"]
        if abs(f) < 1e-12 * column["energy"]:
            break
        stretch -= f / ((far["nominal_stress"] - column["traction"]) * height)
    else:
        raise RuntimeError(f"slow_crack_limit: the stretch did not settle at height {height}")
    return {**column, "gamma_0": column["energy"], "gamma_bulk": gamma}


def _column_guess(y, line_phi, top, mu, K, Wc, kappa, rhs):
    """A start for broken_column: the broken 1D profile lifted to line_phi on the line,
    and the t and a that make its mechanics exact (the opening and the x-force)."""
    from scipy.integrate import cumulative_trapezoid
    from scipy.optimize import fsolve

    levels = np.linspace(0.0, 1.0, 4001)[:-1]
    depth = cumulative_trapezoid(
        np.sqrt(kappa / (2 * Wc * (1 - foam.degradation(levels)))), levels, initial=0
    )
    profile = np.interp(y, depth, levels, right=1.0)
    phi = np.sqrt(line_phi**2 + profile**2) / math.sqrt(line_phi**2 + 1)
    state = np.vstack([phi, np.gradient(phi, y), np.zeros((4, y.size))])

    def mismatch(p):
        f = rhs(y, state, p)
        return [np.trapezoid(f[2], y) - top, np.trapezoid(f[3], y) / y[-1]]

    with np.errstate(all="ignore"):
        p, _, ok, _ = fsolve(mismatch, [1e-3, 0.995], full_output=True)
        if ok != 1:
            return None
        f = rhs(y, state, p)
    for row in (2, 3, 4, 5):
        state[row] = cumulative_trapezoid(f[row], y, initial=0)
    return state, p
