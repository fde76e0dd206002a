"""Bridge Displacement Profile Difference (BDPD) and its scalar indicators (paper §5).

``BDPD(x) = AP_monitoring(x) - AP_baseline(x)`` on a common grid of positions x in
[0, L] from the bridge start. Passes sampled at other positions (other speeds,
other sampling rates) are interpolated onto the grid by a cubic spline
(:func:`on_grid`), not linearly: linear interpolation of two healthy passes at 24 and
26 m/s leaves a road-only BDPD of tens of um (issue 13; README "Analysing measured
passes" gives the numbers).
"""

import numpy as np
from scipy.interpolate import CubicSpline

from bdpd import _checks

INDICATORS = ("bdpd_peak", "bdpd_at_damage", "bdpd_rms")
"""Scalar indicators of a BDPD curve."""


def common_grid(span: float, *, spacing: float = 0.025) -> np.ndarray:
    """Uniform grid over [0, span] with about ``spacing`` [m] between points.

    The default spacing equals the distance travelled in one 1 ms step at 25 m/s, so
    the paper's passes are compared at their own samples.
    """
    span = _checks.positive("span", span)
    spacing = _checks.positive("spacing", spacing)
    n = max(2, int(round(span / spacing)) + 1)
    return np.linspace(0.0, span, n)


SPLINE_MARGIN = 20
"""Samples kept on each side of the grid for the spline (the not-a-knot end
condition's influence decays by ~0.27 per sample: 0.27**20 ~ 4e-12)."""


def on_grid(x: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Values of a pass sampled at positions ``x`` [m], interpolated onto ``grid``.

    Cubic spline (not-a-knot) through the samples from :data:`SPLINE_MARGIN` samples
    before the grid's start to as many after its end: accurate to fourth order in
    the sample spacing for the road's bandwidth (ISO 8608 up to 4 cycle/m), where
    linear interpolation is second order. A pass sampled exactly on the grid is
    returned at its own samples.

    Raises if ``x`` is not strictly increasing, or the pass does not cover the grid
    (beyond a round-off tolerance).
    """
    x = _checks.finite_array("x", x)
    values = _checks.finite_array("values", values)
    if x.shape != values.shape:
        raise ValueError("x and values must have the same length")
    _checks.increasing("x", x)
    tol = 1e-6 * max(1.0, float(np.max(np.abs(grid))))
    if x.min() > grid[0] + tol or x.max() < grid[-1] - tol:
        raise ValueError(
            f"the pass covers x = [{x.min():g}, {x.max():g}] m, "
            f"not the bridge [{grid[0]:g}, {grid[-1]:g}] m"
        )
    lo = max(0, int(np.searchsorted(x, grid[0])) - SPLINE_MARGIN)
    hi = min(x.size, int(np.searchsorted(x, grid[-1], side="right")) + SPLINE_MARGIN)
    if hi - lo < 4:  # too few samples for a cubic: the line through them
        return np.interp(grid, x[lo:hi], values[lo:hi])
    xs = x[lo:hi]
    # the round-off tolerance above: evaluate the ends inside the samples
    return CubicSpline(xs, values[lo:hi])(np.clip(grid, xs[0], xs[-1]))


def bdpd(
    baseline_x: np.ndarray,
    baseline_ap: np.ndarray,
    monitoring_x: np.ndarray,
    monitoring_ap: np.ndarray,
    *,
    grid: np.ndarray,
) -> np.ndarray:
    """BDPD = AP_monitoring - AP_baseline on ``grid`` [m].

    Parameters
    ----------
    baseline_x, baseline_ap : ndarray
        Wheel positions [m] and apparent profile [m] of the baseline (healthy) pass.
    monitoring_x, monitoring_ap : ndarray
        The same for the monitoring pass.
    grid : ndarray
        Positions [m] on the bridge where the difference is evaluated.
    """
    return on_grid(monitoring_x, monitoring_ap, grid) - on_grid(
        baseline_x, baseline_ap, grid
    )


def contact_bdpd(
    baseline_x: np.ndarray,
    baseline_ap: np.ndarray,
    monitoring_x: np.ndarray,
    monitoring_ap: np.ndarray,
    offsets: np.ndarray,
    *,
    grid: np.ndarray,
) -> np.ndarray:
    """BDPD (C, G) [m] of each of the C apparent profiles of a multi-axle pair, all
    on the same bridge positions ``grid``.

    ``*_x`` (N,) are the first axle's positions [m]; ``*_ap`` (N, C) the profiles,
    profile c lying ``offsets[c]`` metres behind the first axle, so each is shifted by
    its own offset before the difference (:func:`bdpd`, paper Eq. 10 per contact).
    """
    return np.array(
        [
            bdpd(
                baseline_x - off,
                baseline_ap[:, c],
                monitoring_x - off,
                monitoring_ap[:, c],
                grid=grid,
            )
            for c, off in enumerate(offsets)
        ]
    )


def indicators(
    grid: np.ndarray, difference: np.ndarray, *, damage_at: float | None
) -> dict[str, float]:
    """Scalar indicators of a BDPD curve.

    Returns
    -------
    dict
        ``bdpd_peak`` = max |BDPD| [m]; ``bdpd_at_damage`` = BDPD at the damage
        position ``damage_at`` [m] (linear interpolation; NaN when no position is
        given); ``bdpd_rms`` = rms of BDPD over the span [m] (trapezoidal mean of the
        square over the grid).
    """
    grid = _checks.finite_array("grid", grid)
    difference = _checks.finite_array("BDPD", difference)
    span = grid[-1] - grid[0]
    rms = float(np.sqrt(np.trapezoid(difference**2, grid) / span))
    at = (
        float("nan")
        if damage_at is None
        else float(np.interp(damage_at, grid, difference))
    )
    return {
        "bdpd_peak": float(np.max(np.abs(difference))),
        "bdpd_at_damage": at,
        "bdpd_rms": rms,
    }
