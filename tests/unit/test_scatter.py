"""materials/scatter.py: a seeded random field that is a function of position only."""

import numpy as np
import pytest

from softfoam_app.materials.scatter import RandomField, scatter_factor


def points(n, size, seed=0):
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0.0, size, size=(2, n))
    return np.vstack([xy, np.zeros(n)])  # (3, n) as dolfinx passes them


def test_same_seed_same_values_any_order_or_subset():
    x = points(500, 30.0)
    a = RandomField(7, 1.0, 256, stream=0)(x)
    rng = np.random.default_rng(99)
    sub = rng.permutation(x.shape[1])[:137]
    # Equal to rounding: the BLAS product k @ x may sum in another order for another
    # number of columns (seen: 2e-15 for a single point), so not bitwise.
    same = dict(rtol=1e-12, atol=1e-12)
    b = RandomField(7, 1.0, 256, stream=0)(x[:, sub])  # a fresh object, fewer points, permuted
    np.testing.assert_allclose(b, a[sub], **same)
    # 2-row input gives the same values as 3-row input.
    np.testing.assert_allclose(RandomField(7, 1.0, 256)(x[:2, sub]), a[sub], **same)
    # One point at a time (as a rank owning a single vertex would see it).
    for i in sub[:5]:
        np.testing.assert_allclose(RandomField(7, 1.0, 256)(x[:, i : i + 1]), a[i : i + 1], **same)


def test_streams_and_seeds_differ():
    x = points(2000, 40.0)
    f0 = RandomField(7, 1.0, 256, stream=0)(x)
    f1 = RandomField(7, 1.0, 256, stream=1)(x)
    f2 = RandomField(8, 1.0, 256, stream=0)(x)
    assert np.abs(f0 - f1).max() > 0.5
    assert np.abs(f0 - f2).max() > 0.5
    # Independent, not merely different: small sample correlation.
    assert abs(np.corrcoef(f0, f1)[0, 1]) < 0.15
    assert abs(np.corrcoef(f0, f2)[0, 1]) < 0.15


def test_scatter_factor():
    x = points(300, 20.0)
    f = RandomField(3, 1.5, 128, stream=1)(x)
    fac = scatter_factor(3, 1.5, 128, 0.01, 1)(x)
    np.testing.assert_allclose(fac, 1.0 + 0.01 * f, rtol=0, atol=1e-15)


@pytest.mark.parametrize("seed", [1, 2])
def test_unit_variance_zero_mean(seed):
    ell = 1.0
    x = points(20000, 200.0 * ell, seed=seed)
    f = RandomField(seed, ell, 256)(x)
    assert abs(f.mean()) < 0.1
    assert abs(f.std() - 1.0) < 0.1


def test_correlation_at_one_length():
    """Covariance exp(-|d|^2 / (2 l^2)): exp(-1/2) = 0.607 at lag l, ~0 at lag 4 l."""
    ell = 2.0
    rng = np.random.default_rng(5)
    x = points(4000, 150.0)
    corr = {}
    for lag in (0.5 * ell, ell, 4 * ell):
        values = []
        for seed in range(1, 5):  # average a few realisations and directions
            field = RandomField(seed, ell, 256)
            angle = rng.uniform(0, 2 * np.pi)
            d = lag * np.array([np.cos(angle), np.sin(angle), 0.0])[:, None]
            a, b = field(x), field(x + d)
            values.append(np.mean((a - a.mean()) * (b - b.mean())) / (a.std() * b.std()))
        corr[lag] = float(np.mean(values))
    assert corr[ell] == pytest.approx(np.exp(-0.5), abs=0.08)
    assert corr[0.5 * ell] == pytest.approx(np.exp(-0.125), abs=0.08)
    assert abs(corr[4 * ell]) < 0.08


def test_bitwise_same_values_for_one_point():
    x = points(200, 30.0)
    field = RandomField(7, 1.0, 256)
    a = field(x)
    single = np.array([field(x[:, i : i + 1])[0] for i in range(x.shape[1])])
    np.testing.assert_array_equal(single, a)
