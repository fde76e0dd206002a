"""Drift removal: the unknown initial state and accelerometer bias of a measured pass.

A measured pass is inverted from rest (``initial_conditions="zero"``, paper §7.2),
because the vehicle's state when the recording starts is unknown. The error this
makes in the apparent profile (Eq. 9) is the response of the *free* vehicle model to
the initial-state error plus the response to a constant accelerometer bias:

- an initial displacement error -> a constant offset;
- an initial velocity error -> a slope in time (the rigid centre of gravity moves
  on; the suspension part of the error decays with the suspension's damping);
- a constant bias ``b`` of the mass-weighted acceleration -> ``b t^2 / 2``.

Hence a polynomial in time of degree 2 (by default) describes the drift once the
suspension transient has decayed. It is fitted, by least squares, to the difference
between the pass's AP and the reference pass's AP *where both saw the same road and
no bridge* -- the approach, after the first ``skip_s`` seconds -- and removed over
the whole pass. It is never fitted on the span, where the difference holds the
damage signal the BDPD is after.

Both functions are pure (arrays in, arrays out) so that measured campaigns
(:mod:`bdpd.campaign`) and the simulation studies (``inversion.drift_removal``) use
the same code.
"""

import numpy as np

from bdpd import _checks

METHODS = ("approach", "none")
"""``processing.drift_removal``: fit on the approach road, or no drift removal."""


def approach_mask(
    t: np.ndarray,
    x: np.ndarray,
    *,
    skip_s: float = 0.5,
    bridge_start: float = 0.0,
) -> np.ndarray:
    """Samples on the approach road, after the suspension transient.

    Parameters
    ----------
    t : ndarray (N,)
        Time of each sample [s] (any origin: the mask skips ``skip_s`` from ``t[0]``).
    x : ndarray (N,) or (N, axles)
        Position of the contact point [m] (of each axle for a multi-axle vehicle).
    skip_s : float
        Seconds at the start of the record that are not fitted (the suspension's
        response to the unknown initial state decays there) [s].
    bridge_start : float
        Position where the bridge starts [m] (0 with ``bdpd simulate``'s convention).

    Returns
    -------
    ndarray of bool, the shape of ``x``
        True where ``t >= t[0] + skip_s`` and the contact point is before the bridge.
    """
    t = _checks.finite_array("t", t)
    x = np.asarray(x, dtype=float)
    if x.shape[0] != t.size or x.ndim not in (1, 2):
        raise ValueError(
            f"x must have shape (N,) or (N, axles) with N = {t.size} samples, "
            f"got {x.shape}"
        )
    skip_s = _checks.non_negative("skip_s", skip_s)
    late = t >= t[0] + skip_s
    if x.ndim == 2:
        late = late[:, None]
    return late & (x < bridge_start)


def remove_drift(
    t: np.ndarray,
    ap: np.ndarray,
    reference: np.ndarray,
    *,
    fit: np.ndarray,
    degree: int = 2,
) -> tuple[np.ndarray, np.ndarray]:
    """Remove a polynomial drift in time fitted to ``ap - reference`` on ``fit``.

    Parameters
    ----------
    t : ndarray (N,)
        Time of each sample of the pass [s].
    ap : ndarray (N,) or (N, axles)
        The pass's apparent profile [m] (Eq. 9, inverted from zero initial
        conditions), one column per axle for a multi-axle vehicle.
    reference : ndarray, the shape of ``ap``
        The reference pass's apparent profile at the same road positions as ``ap``
        (i.e. already interpolated onto this pass's positions) [m]. Only its values
        where ``fit`` is True are used.
    fit : ndarray of bool, shape (N,) or the shape of ``ap``
        Samples to fit on: the approach after the transient (:func:`approach_mask`);
        never the span. A 1-D mask applies to every axle.
    degree : int
        Degree of the polynomial in time (2: offset, slope, constant bias).

    Returns
    -------
    corrected : ndarray, the shape of ``ap``
        ``ap - drift`` [m].
    drift : ndarray, the shape of ``ap``
        The fitted polynomial evaluated at every sample [m].

    Raises
    ------
    ValueError
        If the shapes disagree, a value is NaN/inf, or fewer than ``degree + 1``
        distinct times are marked in ``fit`` (for any axle).
    """
    t = _checks.finite_array("t", t)
    ap = np.asarray(ap, dtype=float)
    reference = np.asarray(reference, dtype=float)
    if ap.shape[0] != t.size or ap.ndim not in (1, 2):
        raise ValueError(
            f"ap must have shape (N,) or (N, axles) with N = {t.size}, got {ap.shape}"
        )
    if reference.shape != ap.shape:
        raise ValueError(
            f"reference must have the shape of ap {ap.shape}, got {reference.shape}"
        )
    fit = np.asarray(fit)
    if fit.dtype != bool:
        raise ValueError("fit must be a boolean mask")
    if fit.shape not in ((t.size,), ap.shape):
        raise ValueError(
            f"fit must have shape ({t.size},) or {ap.shape}, got {fit.shape}"
        )
    if (
        isinstance(degree, bool)
        or not isinstance(degree, int | np.integer)
        or degree < 0
    ):
        raise ValueError(f"degree must be a whole number >= 0, got {degree!r}")
    if not np.all(np.isfinite(ap)):
        raise ValueError("ap contains NaN or inf")
    cols = ap.reshape(t.size, -1)
    ref = reference.reshape(t.size, -1)
    mask = np.broadcast_to(fit.reshape(t.size, -1), cols.shape)
    # centred and scaled time: a well-conditioned Vandermonde matrix
    t0, scale = 0.5 * (t[0] + t[-1]), max(0.5 * (t[-1] - t[0]), 1e-300)
    tau = (t - t0) / scale
    basis = np.vander(tau, degree + 1, increasing=True)
    drift = np.empty_like(cols)
    for j in range(cols.shape[1]):
        m = mask[:, j]
        if np.unique(t[m]).size < degree + 1:
            raise ValueError(
                f"drift removal of degree {degree} needs at least {degree + 1} samples "
                f"on the approach, got {int(m.sum())} (record a longer approach or "
                "reduce skip_s)"
            )
        r = cols[m, j] - ref[m, j]
        if not np.all(np.isfinite(r)):
            raise ValueError("reference contains NaN or inf on the fitted samples")
        coef, *_ = np.linalg.lstsq(basis[m], r, rcond=None)
        drift[:, j] = basis @ coef
    drift = drift.reshape(ap.shape)
    return ap - drift, drift
