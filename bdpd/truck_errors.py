"""Errors in the truck properties assumed by the inversion model (paper §7.3).

The forward simulation keeps the true quarter car; the apparent-profile inversion
uses a car whose five properties are each multiplied by an independent random factor

    q_i = 1 + sd * eps_i,   eps_i ~ N(0, 1),   i.e. q ~ N(1, sd^2), sd = 0.1,

(paper: N(true, (0.1 true)^2); parameters.md "Uncertainty sources"). A property must
stay positive, so the normal law is truncated below at ``lower`` (default 0.05) by
resampling the draws that fall below it. For sd = 0.1 the bound is 9.5 sd below the
mean and is never reached in practice (probability 1e-21); the truncation changes the
mean and sd noticeably only for sd >~ 0.3 (sd = 0.3: mean +0.0008, sd -0.4 %;
sd = 0.5: mean 1.034, sd -6.9 %).

Order of the columns, :data:`PROPERTY_NAMES` (paper symbols m_b, m_s, k_b, c_b, k_s):
body mass, axle mass, suspension stiffness, suspension damping, tyre stiffness. They
match :class:`bdpd.vehicle.QuarterCar`, so ``car.scaled(**multiplier_dicts(q)[i])``
builds the i-th inversion model.

References
----------
Elhattab, Uddin & OBrien (2016), J. Civil Struct. Health Monit. 6:839-850, §7.3.
"""

import numpy as np

from bdpd import _checks
from bdpd._random import Seed, rng

PROPERTY_NAMES: tuple[str, ...] = (
    "body_mass",
    "axle_mass",
    "suspension_stiffness",
    "suspension_damping",
    "tyre_stiffness",
)
"""Perturbed properties, in column order: m_b, m_s, k_b, c_b, k_s."""

DEFAULT_SD = 0.1
"""Relative standard deviation of each property (paper §7.3: 10 %)."""


def sample_multipliers(
    n: int, *, sd: float = DEFAULT_SD, lower: float = 0.05, seed: Seed
) -> np.ndarray:
    """Draw ``n`` sets of property multipliers from N(1, sd^2) truncated at ``lower``.

    Parameters
    ----------
    n : int
        Number of sets (>= 1), e.g. one per inversion (pass).
    sd : float, optional
        Relative standard deviation (>= 0, dimensionless); default 0.1. ``sd = 0``
        returns ones (the seed is checked but not used).
    lower : float, optional
        Truncation bound, 0 <= lower < 1 (default 0.05): draws below it are drawn
        again, so every multiplier is >= lower > 0 (a left-truncated normal law).
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Random seed (bit-for-bit reproducible for the same int/SeedSequence).

    Returns
    -------
    numpy.ndarray, shape (n, 5)
        Column j multiplies ``PROPERTY_NAMES[j]``; rows and columns independent.

    Raises
    ------
    ValueError
        For n < 1 or not whole, sd < 0 or not finite (text, NaN), lower outside
        [0, 1), or a bad seed.
    """
    n = _checks.positive_int("n", n)
    s = _checks.non_negative("sd", sd)
    lo = _checks.in_range("lower", lower, 0.0, 1.0, closed_high=False)
    gen = rng(seed)
    shape = (n, len(PROPERTY_NAMES))
    if s == 0.0:
        return np.ones(shape)
    q = 1.0 + s * gen.standard_normal(shape)
    bad = q < lo
    # Each redraw is accepted with probability P(N(1, sd^2) >= lower) > 1/2.
    while np.any(bad):
        q[bad] = 1.0 + s * gen.standard_normal(int(bad.sum()))
        bad = q < lo
    return q


def multiplier_dicts(multipliers) -> list[dict[str, float]]:
    """Rows of a (n, 5) multiplier array as ``{property name: factor}`` dicts.

    Parameters
    ----------
    multipliers : array_like, shape (n, 5) or (5,)
        Multipliers in :data:`PROPERTY_NAMES` order, finite and > 0.

    Returns
    -------
    list of dict
        One dict per row, e.g. for ``QuarterCar.scaled(**d)``.
    """
    q = np.asarray(multipliers, dtype=float)
    if q.ndim == 1:
        q = q[None, :]
    q = _checks.finite_array("multipliers", q, ndim=2)
    if q.shape[1] != len(PROPERTY_NAMES):
        raise ValueError(
            f"multipliers must have {len(PROPERTY_NAMES)} columns "
            f"({', '.join(PROPERTY_NAMES)}), got shape {q.shape}"
        )
    if np.any(q <= 0):
        raise ValueError("multipliers must be > 0")
    return [dict(zip(PROPERTY_NAMES, map(float, row), strict=True)) for row in q]
