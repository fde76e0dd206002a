"""Tests of bdpd.truck_errors: random multipliers of the inversion-model properties."""

import math

import numpy as np
import pytest
from scipy import stats

from bdpd import truck_errors as te
from bdpd import vehicle


def test_property_names_match_vehicle():
    assert te.PROPERTY_NAMES == (
        "body_mass",
        "axle_mass",
        "suspension_stiffness",
        "suspension_damping",
        "tyre_stiffness",
    )
    assert te.PROPERTY_NAMES == vehicle.PROPERTY_NAMES


@pytest.mark.parametrize("sd", [0.1, 0.05, 0.2])
def test_mean_and_sd_within_three_standard_errors(sd):
    n = 20_000
    q = te.sample_multipliers(n, sd=sd, seed=31)
    assert q.shape == (n, 5)
    assert np.all(q > 0)
    se_mean = sd / math.sqrt(n)
    se_sd = sd / math.sqrt(2 * n)
    assert np.all(np.abs(q.mean(axis=0) - 1.0) < 3 * se_mean), q.mean(axis=0)
    assert np.all(np.abs(q.std(axis=0, ddof=1) - sd) < 3 * se_sd), q.std(axis=0)
    # columns independent (SE of a correlation 1/sqrt(n) = 0.007)
    r = np.corrcoef(q.T)
    assert np.all(np.abs(r[np.triu_indices(5, 1)]) < 0.03)
    # and normal: KS against N(1, sd^2) (truncation is negligible here)
    assert stats.kstest(q[:, 0], stats.norm(1.0, sd).cdf).pvalue > 0.01


def test_large_sd_is_truncated_normal():
    n, sd, lower = 20_000, 0.5, 0.05
    q = te.sample_multipliers(n, sd=sd, lower=lower, seed=2)
    assert q.min() >= lower
    law = stats.truncnorm((lower - 1) / sd, np.inf, loc=1.0, scale=sd)
    assert np.all(np.abs(q.mean(axis=0) - law.mean()) < 3 * law.std() / math.sqrt(n))
    assert stats.kstest(q.ravel()[:n], law.cdf).pvalue > 0.01


def test_zero_sd_gives_ones():
    assert np.array_equal(te.sample_multipliers(4, sd=0.0, seed=0), np.ones((4, 5)))


def test_deterministic():
    a = te.sample_multipliers(10, seed=1)
    assert np.array_equal(a, te.sample_multipliers(10, seed=1))
    assert not np.array_equal(a, te.sample_multipliers(10, seed=2))
    ss = np.random.SeedSequence(99)
    assert np.array_equal(
        te.sample_multipliers(3, seed=ss), te.sample_multipliers(3, seed=ss)
    )


def test_multiplier_dicts_build_inversion_cars():
    q = te.sample_multipliers(3, seed=5)
    rows = te.multiplier_dicts(q)
    assert len(rows) == 3 and list(rows[0]) == list(te.PROPERTY_NAMES)
    car = vehicle.QuarterCar()
    perturbed = car.scaled(**rows[1])
    assert perturbed.body_mass == pytest.approx(car.body_mass * q[1, 0])
    assert perturbed.tyre_stiffness == pytest.approx(car.tyre_stiffness * q[1, 4])
    assert te.multiplier_dicts(np.ones(5)) == [dict.fromkeys(te.PROPERTY_NAMES, 1.0)]
    with pytest.raises(ValueError, match="5 columns"):
        te.multiplier_dicts(np.ones((2, 4)))
    with pytest.raises(ValueError, match="> 0"):
        te.multiplier_dicts(-np.ones(5))
    with pytest.raises(ValueError, match="NaN"):
        te.multiplier_dicts(np.full(5, np.nan))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"sd": -0.1}, "sd"),
        ({"sd": float("nan")}, "sd"),
        ({"sd": "0.1"}, "sd"),
        ({"sd": None}, "sd"),
        ({"lower": 1.0}, "lower"),
        ({"lower": -0.1}, "lower"),
        ({"seed": None}, "seed"),
        ({"seed": 0.5}, "seed"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"seed": 0} | kwargs
    with pytest.raises(ValueError, match=match):
        te.sample_multipliers(10, **args)


@pytest.mark.parametrize("n", [0, -5, 2.5, "10", True])
def test_bad_n(n):
    with pytest.raises(ValueError, match="n"):
        te.sample_multipliers(n, seed=0)
