"""Tests of bdpd.transverse: truncated Laplace transverse wheel positions."""

import math

import numpy as np
import pytest
from scipy import integrate, stats

from bdpd import transverse as tv

MU = 1.41  # 0.35 B for the 4.04 m wide 10 m bridge


def test_scale_and_interval():
    assert tv.laplace_scale(0.25) == pytest.approx(0.25 / math.sqrt(2))
    lo, hi = tv.truncation_interval(mu=MU)
    b = 0.25 / math.sqrt(2)
    assert hi - MU == pytest.approx(MU - lo)
    assert (hi - MU) / b == pytest.approx(4.3428, abs=1e-4)  # ln(1/0.013)
    lo, hi = tv.truncation_interval(mu=0.0, sigma=0.4, coverage=0.5)
    assert hi == pytest.approx(0.4 / math.sqrt(2) * math.log(2))


def test_samples_pass_kolmogorov_smirnov():
    y = tv.sample_transverse_positions(10_000, mu=MU, seed=2024)

    def cdf(v):
        return tv.truncated_laplace_cdf(v, mu=MU)

    res = stats.kstest(y, cdf)
    assert res.pvalue > 0.01, res
    # Power check: the same test rejects a sampler that used b = sigma (not
    # sigma/sqrt 2), i.e. draws 41 % too spread out.
    wrong = tv.sample_transverse_positions(
        10_000, mu=MU, sigma=0.25 * math.sqrt(2), seed=1
    )
    assert stats.kstest(wrong, cdf).pvalue < 1e-6


def test_samples_stay_in_interval_and_fill_it():
    lo, hi = tv.truncation_interval(mu=MU, sigma=0.3, coverage=0.95)
    y = tv.sample_transverse_positions(50_000, mu=MU, sigma=0.3, coverage=0.95, seed=3)
    assert y.shape == (50_000,)
    assert y.min() >= lo and y.max() <= hi
    # density at the ends is ~0.05 / (2 b) per metre: 50 000 draws come within 1 mm
    assert y.min() - lo < 1e-3 and hi - y.max() < 1e-3


def test_pdf_integrates_to_one_and_is_zero_outside():
    lo, hi = tv.truncation_interval(mu=MU)
    area = integrate.quad(
        lambda v: float(tv.truncated_laplace_pdf(v, mu=MU)), lo, hi, points=[MU]
    )[0]
    assert area == pytest.approx(1.0, rel=1e-9)
    assert np.all(
        tv.truncated_laplace_pdf(np.array([lo - 1e-6, hi + 1e-6, -5.0]), mu=MU) == 0
    )
    # pdf = Laplace / coverage inside
    assert tv.truncated_laplace_pdf(MU, mu=MU) == pytest.approx(
        1 / (2 * tv.laplace_scale(0.25) * 0.987)
    )


def test_cdf_consistent_with_pdf():
    lo, hi = tv.truncation_interval(mu=MU)
    assert tv.truncated_laplace_cdf(lo, mu=MU) == pytest.approx(0.0, abs=1e-12)
    assert tv.truncated_laplace_cdf(hi, mu=MU) == pytest.approx(1.0, abs=1e-12)
    assert tv.truncated_laplace_cdf(MU, mu=MU) == pytest.approx(0.5)
    assert tv.truncated_laplace_cdf(np.array([lo - 1, hi + 1]), mu=MU).tolist() == [
        0,
        1,
    ]
    y = np.linspace(lo + 1e-3, hi - 1e-3, 2001)
    h = 1e-6
    deriv = (
        tv.truncated_laplace_cdf(y + h, mu=MU) - tv.truncated_laplace_cdf(y - h, mu=MU)
    ) / (2 * h)
    keep = np.abs(y - MU) > 1e-4  # kink at mu
    assert np.allclose(deriv[keep], tv.truncated_laplace_pdf(y[keep], mu=MU), rtol=1e-5)


def test_truncated_std_analytic_numeric_and_sampled():
    for sigma, coverage in ((0.25, 0.987), (0.14, 0.9), (0.43, 0.5)):
        sd = tv.truncated_laplace_std(sigma=sigma, coverage=coverage)
        lo, hi = tv.truncation_interval(mu=0.0, sigma=sigma, coverage=coverage)
        var = integrate.quad(
            lambda v, s=sigma, c=coverage: (
                v * v * float(tv.truncated_laplace_pdf(v, mu=0.0, sigma=s, coverage=c))
            ),
            lo,
            hi,
            points=[0.0],
        )[0]
        assert sd == pytest.approx(math.sqrt(var), rel=1e-8)
        assert sd < sigma
    # 98.7 %: sd = 0.9048 sigma; with coverage -> 1 the sd -> sigma = sqrt(2) b
    assert tv.truncated_laplace_std() == pytest.approx(0.9048 * 0.25, rel=1e-4)
    assert tv.truncated_laplace_std(coverage=1 - 1e-12) == pytest.approx(0.25, rel=1e-6)
    # sample sd of 200 000 draws within 3 standard errors (SE of an sd estimate:
    # sd * sqrt((kurtosis - 1) / (4 N)), kurtosis < 6 for the Laplace law)
    n = 200_000
    y = tv.sample_transverse_positions(n, mu=MU, seed=77)
    sd = tv.truncated_laplace_std()
    se = sd * math.sqrt((6 - 1) / (4 * n))
    assert abs(y.std() - sd) < 3 * se
    assert abs(y.mean() - MU) < 3 * sd / math.sqrt(n)
    # and is clearly below the untruncated sigma (0.25 m is > 30 SE away)
    assert y.std() < 0.25 - 30 * se


def test_deterministic():
    a = tv.sample_transverse_positions(100, mu=MU, seed=5)
    b = tv.sample_transverse_positions(100, mu=MU, seed=5)
    c = tv.sample_transverse_positions(100, mu=MU, seed=6)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    ss = np.random.SeedSequence(123)
    assert np.array_equal(
        tv.sample_transverse_positions(10, mu=MU, seed=ss),
        tv.sample_transverse_positions(10, mu=MU, seed=ss),
    )


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"sigma": 0.0}, "sigma"),
        ({"sigma": -0.25}, "sigma"),
        ({"sigma": float("nan")}, "sigma"),
        ({"sigma": "0.25"}, "sigma"),
        ({"coverage": 0.0}, "coverage"),
        ({"coverage": 1.0}, "coverage"),
        ({"coverage": 1.2}, "coverage"),
        ({"coverage": float("nan")}, "coverage"),
        ({"mu": float("inf")}, "mu"),
        ({"mu": None}, "mu"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"mu": MU} | kwargs
    with pytest.raises(ValueError, match=match):
        tv.sample_transverse_positions(10, seed=0, **args)
    with pytest.raises(ValueError, match=match):
        tv.truncated_laplace_pdf(0.0, **args)
    with pytest.raises(ValueError, match=match):
        tv.truncated_laplace_cdf(0.0, **args)
    with pytest.raises(ValueError, match=match):
        tv.truncation_interval(**args)


def test_bad_n_y_and_seed():
    for n in (0, -1, 2.5, "10", True):
        with pytest.raises(ValueError, match="n"):
            tv.sample_transverse_positions(n, mu=MU, seed=0)
    with pytest.raises(ValueError, match="y"):
        tv.truncated_laplace_pdf(np.array([0.0, np.nan]), mu=MU)
    with pytest.raises(ValueError, match="y"):
        tv.truncated_laplace_cdf(np.array([np.inf]), mu=MU)
    with pytest.raises(ValueError, match="seed"):
        tv.sample_transverse_positions(10, mu=MU, seed=None)
    with pytest.raises(ValueError, match="sigma"):
        tv.laplace_scale(0)
