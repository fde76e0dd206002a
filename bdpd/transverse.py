"""Transverse wheel position of a passing vehicle: truncated Laplace (Blab & Litzka).

Blab & Litzka (1995) model the transverse position y [m] of a wheel in a traffic lane
by a Laplace distribution

    f(y) = exp(-|y - mu| / b) / (2 b),    sigma = sqrt(2) b,

with mu the nominal track and b the scale. The paper (§7.4) draws positions only from
the central region that holds ``coverage`` = 98.7 % of the probability,

    |y - mu| <= h = b ln(1 / (1 - coverage))   (= 4.34 b for 98.7 %),

which is inverse-CDF sampling of the Laplace distribution truncated to [mu - h, mu + h].

Default sigma = 0.25 m (b = 0.177 m) is **UNVERIFIED**: mu and b for a 3.6 m lane at
90 km/h come from Blab & Litzka's charts, which are not available to us; plausible
range sigma = 0.14-0.43 m (parameters.md, "Transverse position").

References
----------
R. Blab and J. Litzka (1995), Measurements of the lateral distribution of heavy
vehicles and its effects on the design of road pavements, Proc. Int. Symp. Heavy
Vehicle Weights and Dimensions, Ann Arbor, 389-395.
Elhattab, Uddin & OBrien (2016), J. Civil Struct. Health Monit. 6:839-850, §7.4.
"""

import math

import numpy as np

from bdpd import _checks
from bdpd._random import Seed, rng

DEFAULT_SIGMA = 0.25
"""Standard deviation [m] of the untruncated Laplace law. UNVERIFIED (the authors'
charts are not available); plausible range 0.14-0.43 m."""

DEFAULT_COVERAGE = 0.987
"""Probability of the central region drawn from (paper §7.4: 98.7 %)."""


def _params(sigma: float, coverage: float) -> tuple[float, float]:
    b = laplace_scale(sigma)
    c = _checks.finite("coverage", coverage)
    if not 0.0 < c < 1.0:
        raise ValueError(
            f"coverage must be in the open interval (0, 1), got {coverage!r}"
        )
    return b, c


def laplace_scale(sigma: float) -> float:
    """Laplace scale b = sigma / sqrt(2) [m] from the standard deviation sigma [m].

    Raises
    ------
    ValueError
        If ``sigma`` is not a finite number > 0.
    """
    return _checks.positive("sigma", sigma) / math.sqrt(2.0)


def truncation_interval(
    *, mu: float, sigma: float = DEFAULT_SIGMA, coverage: float = DEFAULT_COVERAGE
) -> tuple[float, float]:
    """Central interval [mu - h, mu + h] [m] holding ``coverage`` of the Laplace law.

    h = b ln(1 / (1 - coverage)), b = sigma / sqrt(2); for coverage = 0.987,
    h = 4.343 b = 3.071 sigma (0.768 m for sigma = 0.25 m).

    Parameters
    ----------
    mu : float
        Nominal (mean) transverse position [m].
    sigma : float, optional
        Standard deviation [m] of the untruncated Laplace law (default 0.25 m,
        UNVERIFIED).
    coverage : float, optional
        Probability of the interval, 0 < coverage < 1 (default 0.987).
    """
    m = _checks.finite("mu", mu)
    b, c = _params(sigma, coverage)
    h = -b * math.log1p(-c)
    return m - h, m + h


def truncated_laplace_pdf(
    y,
    *,
    mu: float,
    sigma: float = DEFAULT_SIGMA,
    coverage: float = DEFAULT_COVERAGE,
) -> np.ndarray:
    """Density [1/m] of the Laplace law truncated to its central ``coverage`` region.

    f_T(y) = exp(-|y - mu| / b) / (2 b coverage) for |y - mu| <= h, else 0.

    Parameters
    ----------
    y : array_like
        Transverse positions [m], finite.
    mu, sigma, coverage
        As for :func:`truncation_interval`.

    Returns
    -------
    numpy.ndarray
        Density, same shape as ``y``; integrates to 1 over [mu - h, mu + h].
    """
    lo, hi = truncation_interval(mu=mu, sigma=sigma, coverage=coverage)
    b, c = _params(sigma, coverage)
    m = float(mu)
    y = np.asarray(y, dtype=float)
    _checks.finite_array("y", y, ndim=y.ndim)
    f = np.exp(-np.abs(y - m) / b) / (2.0 * b * c)
    return np.where((y >= lo) & (y <= hi), f, 0.0)


def truncated_laplace_cdf(
    y,
    *,
    mu: float,
    sigma: float = DEFAULT_SIGMA,
    coverage: float = DEFAULT_COVERAGE,
) -> np.ndarray:
    """Cumulative distribution of the truncated Laplace law (0 below, 1 above).

    F_T(y) = (F(y) - (1 - coverage)/2) / coverage, clipped to [0, 1], with the
    Laplace CDF F(y) = exp((y - mu)/b)/2 for y < mu, 1 - exp(-(y - mu)/b)/2 above.

    Parameters
    ----------
    y : array_like
        Transverse positions [m], finite.
    mu, sigma, coverage
        As for :func:`truncation_interval`.
    """
    m = _checks.finite("mu", mu)
    b, c = _params(sigma, coverage)
    y = np.asarray(y, dtype=float)
    _checks.finite_array("y", y, ndim=y.ndim)
    u = (y - m) / b
    full = np.where(
        u < 0, 0.5 * np.exp(np.minimum(u, 0.0)), 1 - 0.5 * np.exp(-np.abs(u))
    )
    return np.clip((full - 0.5 * (1.0 - c)) / c, 0.0, 1.0)


def truncated_laplace_std(
    *, sigma: float = DEFAULT_SIGMA, coverage: float = DEFAULT_COVERAGE
) -> float:
    """Standard deviation [m] of the truncated Laplace law (slightly below sigma).

    With t = h/b = ln(1/(1 - coverage)),

        Var = b^2 [2 - (1 - coverage)(t^2 + 2 t + 2)] / coverage.

    For coverage = 0.987: 0.9048 sigma (0.226 m for sigma = 0.25 m).
    """
    b, c = _params(sigma, coverage)
    t = -math.log1p(-c)
    return b * math.sqrt((2.0 - (1.0 - c) * (t * t + 2.0 * t + 2.0)) / c)


def sample_transverse_positions(
    n: int,
    *,
    mu: float,
    sigma: float = DEFAULT_SIGMA,
    coverage: float = DEFAULT_COVERAGE,
    seed: Seed,
) -> np.ndarray:
    """Draw ``n`` transverse wheel positions [m] from the truncated Laplace law.

    Inverse-CDF sampling: u ~ U(0, 1), p = (1 - coverage)/2 + coverage u, and
    y = mu + b ln(2p) for p < 1/2, y = mu - b ln(2(1 - p)) otherwise; every draw lies
    in :func:`truncation_interval` (paper §7.4: "random values ... chosen from the
    shaded area ... 98.7 % probability").

    Parameters
    ----------
    n : int
        Number of positions (>= 1), e.g. one per pass (baseline and monitoring
        passes each draw their own).
    mu : float
        Nominal track [m] (in the carpet's transverse coordinate).
    sigma : float, optional
        Standard deviation [m] of the untruncated law; default 0.25 m, UNVERIFIED
        (plausible 0.14-0.43 m).
    coverage : float, optional
        Probability of the central region, 0 < coverage < 1 (default 0.987).
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Random seed (bit-for-bit reproducible for the same int/SeedSequence).

    Returns
    -------
    numpy.ndarray, shape (n,)
    """
    n = _checks.positive_int("n", n)
    lo, hi = truncation_interval(mu=mu, sigma=sigma, coverage=coverage)
    b, c = _params(sigma, coverage)
    m = float(mu)
    u = rng(seed).random(n)
    p = 0.5 * (1.0 - c) + c * u
    y = np.where(
        p < 0.5,
        m + b * np.log(2.0 * np.minimum(p, 0.5)),
        m - b * np.log(2.0 * (1.0 - np.maximum(p, 0.5))),
    )
    return np.clip(y, lo, hi)  # guards against rounding at the interval ends
