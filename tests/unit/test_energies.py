"""materials/foam.py energies at homogeneous states against closed forms written in numpy.

Each UFL expression is assembled over the unit square (area 1) with fem.Constant inputs, so
the assembled value is the density itself; the closed forms below are written independently
of foam.py (from docs/theory/foam.md).
"""

import numpy as np
import pytest
import ufl
from dolfinx import fem
from dolfinx import mesh as dmesh
from mpi4py import MPI

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.materials import foam

MU, K, WC, KAPPA = 0.2, 200.0, 1.0, 1.3

# A few non-trivial in-plane deformation gradients (shear, stretch, rotation, compression).
F_CASES = [
    np.array([[1.0, 0.0], [0.0, 1.0]]),
    np.array([[1.3, 0.25], [-0.1, 0.8]]),
    np.array([[0.7, -0.4], [0.35, 2.1]]),
    np.array([[np.cos(0.6), -np.sin(0.6)], [np.sin(0.6), np.cos(0.6)]]) @ np.diag([2.5, 0.45]),
]
P_CASES = [-0.7, 0.0, 0.31, 3.2]
PHI_CASES = [0.0, 0.2, 0.55, 0.93, 1.0]


@pytest.fixture(scope="module")
def msh():
    return dmesh.create_unit_square(MPI.COMM_WORLD, 2, 2)


def value(msh, expr) -> float:
    """int expr dx over the unit square (= the density for homogeneous inputs)."""
    form = fem.form(expr * ufl.dx(domain=msh))
    return msh.comm.allreduce(fem.assemble_scalar(form), op=MPI.SUM)


def const(msh, v):
    return fem.Constant(msh, np.asarray(v, dtype=np.float64))


# ------------------------------------------------------------------ closed forms (numpy)
def g_np(phi):
    return 4 * phi**3 - 3 * phi**4


def ws0_np(F):
    F3 = np.eye(3)
    F3[:2, :2] = F
    return MU / 2 * (np.sum(F3 * F3) - 3)


def pressure_np(F, p, phi):
    return -p * g_np(phi) * (np.linalg.det(F) - 1) - p**2 / (2 * K)


# ------------------------------------------------------------------ tests
@pytest.mark.parametrize("phi", PHI_CASES + [-0.3, 1.4])
def test_degradation_value(msh, phi):
    assert value(msh, foam.degradation(const(msh, phi))) == pytest.approx(g_np(phi), abs=1e-13)


def test_degradation_end_points(msh):
    for phi0, g_expected in ((0.0, 0.0), (1.0, 1.0)):
        c = const(msh, phi0)
        var = ufl.variable(c)
        g = foam.degradation(var)
        assert value(msh, g) == pytest.approx(g_expected, abs=1e-14)
        dg = ufl.diff(g, var)
        assert abs(value(msh, dg)) < 1e-14
    # ... and g' is really nonzero in between, g'(phi) = 12 phi^2 (1 - phi).
    for phi in (0.3, 0.8):
        var = ufl.variable(const(msh, phi))
        dg = value(msh, ufl.diff(foam.degradation(var), var))
        assert dg == pytest.approx(12 * phi**2 * (1 - phi), rel=1e-13)


@pytest.mark.parametrize("F", F_CASES)
def test_neo_hookean(msh, F):
    got = value(msh, foam.neo_hookean(const(msh, F), const(msh, MU)))
    assert got == pytest.approx(ws0_np(F), rel=1e-13, abs=1e-14)


def test_neo_hookean_reference_is_zero(msh):
    assert abs(value(msh, foam.neo_hookean(const(msh, np.eye(2)), MU))) < 1e-15


@pytest.mark.parametrize("F", F_CASES)
@pytest.mark.parametrize("p", P_CASES)
@pytest.mark.parametrize("phi", [0.0, 0.55, 1.0])
def test_pressure_term(msh, F, p, phi):
    got = value(
        msh, foam.pressure_term(const(msh, F), const(msh, p), const(msh, phi), const(msh, K))
    )
    assert got == pytest.approx(pressure_np(F, p, phi), rel=1e-12, abs=1e-14)


@pytest.mark.parametrize("F", F_CASES[1:])
@pytest.mark.parametrize("phi", [0.2, 0.55, 1.0])
def test_pressure_stationarity(msh, F, phi):
    """d/dp of the pressure term vanishes exactly at p = -g K (J - 1), and it is a maximum."""
    J = np.linalg.det(F)
    p_star = -g_np(phi) * K * (J - 1)
    Fc, phic, Kc = const(msh, F), const(msh, phi), const(msh, K)
    for p in (p_star, p_star + 0.37):
        pc = const(msh, p)
        pv = ufl.variable(pc)
        term = foam.pressure_term(Fc, pv, phic, Kc)
        d1 = value(msh, ufl.diff(term, pv))
        assert d1 == pytest.approx(-g_np(phi) * (J - 1) - p / K, rel=1e-12, abs=1e-13)
        d2 = value(msh, ufl.diff(ufl.diff(term, pv), pv))
        assert d2 == pytest.approx(-1 / K, rel=1e-13)
    pv = ufl.variable(const(msh, p_star))
    assert abs(value(msh, ufl.diff(foam.pressure_term(Fc, pv, phic, Kc), pv))) < 1e-12
    # Eliminating p leaves +g^2 K/2 (J-1)^2 in the energy.
    assert pressure_np(F, p_star, phi) == pytest.approx(
        g_np(phi) ** 2 * K / 2 * (J - 1) ** 2, rel=1e-12
    )


@pytest.mark.parametrize("phi", PHI_CASES)
def test_crack_energy_homogeneous(msh, phi):
    got = value(msh, foam.crack_energy(const(msh, phi), const(msh, WC), const(msh, KAPPA)))
    assert got == pytest.approx((1 - g_np(phi)) * WC, rel=1e-13, abs=1e-14)


def test_crack_energy_gradient_term(msh):
    """Linear phi = a + b.x (P1 is exact): (1 - g) Wc integrated by tensor Gauss + kappa/2 |b|^2."""
    a, b = 0.35, np.array([0.4, -0.2])
    V = fem.functionspace(msh, ("Lagrange", 1))
    phi = fem.Function(V)
    phi.interpolate(lambda x: a + b[0] * x[0] + b[1] * x[1])
    got = value(msh, foam.crack_energy(phi, WC, KAPPA))
    xg, wg = np.polynomial.legendre.leggauss(6)
    xg, wg = (xg + 1) / 2, wg / 2
    X, Y = np.meshgrid(xg, xg, indexing="ij")
    Wt = np.outer(wg, wg)
    bulk = np.sum(Wt * (1 - g_np(a + b[0] * X + b[1] * Y))) * WC
    assert got == pytest.approx(bulk + KAPPA / 2 * b @ b, rel=1e-12)


@pytest.mark.parametrize("F", F_CASES)
@pytest.mark.parametrize("p", [-0.7, 0.31])
@pytest.mark.parametrize("phi", [0.0, 0.55, 0.93, 1.0])
def test_free_energy(msh, F, p, phi):
    got = value(
        msh,
        foam.free_energy(
            const(msh, F),
            const(msh, p),
            const(msh, phi),
            const(msh, MU),
            const(msh, K),
            const(msh, WC),
            const(msh, KAPPA),
        ),
    )
    expected = g_np(phi) * ws0_np(F) + (1 - g_np(phi)) * WC + pressure_np(F, p, phi)
    assert got == pytest.approx(expected, rel=1e-12, abs=1e-14)


def test_strain_energy_eliminated_pressure(msh):
    """strain_energy at the stationary p is g Ws0 + g^2 K/2 (J-1)^2."""
    F, phi = F_CASES[2], 0.7
    J = np.linalg.det(F)
    p_star = -g_np(phi) * K * (J - 1)
    got = value(msh, foam.strain_energy(const(msh, F), const(msh, p_star), const(msh, phi), MU, K))
    expected = g_np(phi) * ws0_np(F) + g_np(phi) ** 2 * K / 2 * (J - 1) ** 2
    assert got == pytest.approx(expected, rel=1e-12)
