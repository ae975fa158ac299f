"""The compiled power against NumPy's: within a unit in the last place, and its edge cases."""

import numba
import numpy as np
import pytest

from sim.power import power


@numba.njit(error_model="numpy")
def powers(d, p):
    out = np.empty(d.shape[0])
    for i in range(d.shape[0]):
        out[i] = power(d[i], p[i])
    return out


def ulps(value, exact):
    return np.abs(value - exact) / np.spacing(np.abs(exact))


def test_the_power_is_within_one_ulp_of_numpy_over_the_float_range():
    rng = np.random.default_rng(0)
    d = 10.0 ** rng.uniform(-300, 300, 200_000)
    p = rng.uniform(0.5, 10.0, d.size)
    with np.errstate(over="ignore", under="ignore"):
        exact = np.power(d, p)
    normal = (exact > 1e-300) & np.isfinite(exact)   # underflow and overflow: below
    assert normal.sum() > 50_000
    assert ulps(powers(d, p)[normal], exact[normal]).max() <= 1.0


def test_the_power_is_within_one_ulp_where_contacts_live():
    # overlaps of a pulse and its trail, exponents n - 1 of the chains studied
    rng = np.random.default_rng(1)
    d = rng.uniform(0.0, 3.0, 200_000)
    p = rng.uniform(1.0, 4.0, d.size)
    assert ulps(powers(d, p), np.power(d, p))[d > 1e-300].max() <= 1.0


@pytest.mark.parametrize("d, p, expected", [
    (1.0, 2.7, 1.0), (0.0, 1.5, 0.0), (-1e-3, 1.5, 0.0), (1e-310, 1.5, 0.0),
    (1e-200, 5.0, 0.0), (1e300, 10.0, np.inf), (4.0, 0.5, 2.0), (2.0, 10.0, 1024.0)])
def test_edge_cases(d, p, expected):
    assert powers(np.array([d]), np.array([p]))[0] == expected


def test_nan_stays_nan():
    assert np.isnan(powers(np.array([np.nan]), np.array([1.5]))[0])
