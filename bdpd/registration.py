"""Registration of passes along the road: positioning errors from the road profile.

The BDPD (paper §5) differences two apparent profiles (APs, §4 Eqs. 8-9) at the same
position on the bridge. Each pass's position comes from a declared bridge start (an
odometer, a phone's GNSS): metres off in the field. A pass shifted by ``d`` differs
from the reference by ``d`` times the road's slope -- on a class A road about
0.1-0.15 mm per centimetre, against ~0.3 mm for a 20 % crack on the 10 m bridge -- so
positions must agree to about a millimetre. The road itself tells how far a pass is
off: away from the bridge the AP *is* the road profile, the same on every pass.

:func:`register` estimates the affine map between a pass's declared positions ``x``
and the reference pass's declared positions ``u``::

    x = shift + scale * u

(``shift`` [m]: where the pass puts the reference's bridge start; ``scale`` [-]: an
odometer or speed scale error, 1 unless estimated) by matching the two APs over the
road *off the span only*: the approach and, where recorded, the road after the
bridge, each pass's declared span widened by ``guard`` (default ``max_shift``) on
both sides being cut out before anything else is computed, so the span's AP (where
the damage lives) can never move the estimate. Two steps:

1. a coarse scan: the normalised cross-correlation of the two APs' *slopes* over
   :data:`SLOPE_BASELINE` (the derivative of an ISO 8608 profile, whose PSD falls as
   ``n**-2``, is nearly white, so its correlation peak is sharp) at every lag within
   ``max_shift`` (and, with ``scale=True``, over a grid of scales within
   ``max_scale``), with masks so that only road samples of both passes enter, and a
   parabola through the peak for the sub-sample lag;
2. a least-squares refinement of ``shift`` (and ``scale``) and a polynomial in ``u``
   of degree ``degree`` (an offset and the drift of an inversion from unknown initial
   conditions, cf. :mod:`bdpd.drift`) of the height difference
   ``AP_pass(shift + scale u) - AP_ref(u)`` (cubic spline of the pass's road samples,
   :func:`scipy.optimize.least_squares` with the analytic Jacobian).

Quality: the scan's peak correlation (``correlation``), the peak's sharpness
(``1 - second peak / peak``, the second peak taken farther than ``exclusion`` from
the first), its significance (robust z-score against the other lags), the overlap
of road used and the rms residual. A registration is *flagged* (with the reason)
when there is nothing to register on (a smooth road: the reference's road AP varies
by less than ``min_roughness``), the peak does not stand out of the scan's spread
(:data:`MIN_SIGNIFICANCE`), the correlation is weak or flat, the peak is not
unique, the estimate sits at the ``max_shift``/``max_scale`` bound, or too little
road overlaps; :meth:`Registration.to_reference` refuses a flagged registration, so a caller can
never use its shift silently.

Registration is relative: the reference pass keeps its declared position, and an
error in it moves every registered pass, hence the whole BDPD, along the span by the
same amount. Only an absolute marker (e.g. a bridge joint in the signals) fixes that.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import least_squares
from scipy.signal import correlate

from bdpd import _checks

METHODS = ("none", "approach")
"""Registration methods: ``none`` (declared positions as they are) or ``approach``
(match the APs over the road off the span)."""

MAX_SHIFT = 10.0
"""Default largest |shift| searched [m] (a phone's GNSS: several metres)."""

MAX_SCALE = 0.05
"""Default largest |scale - 1| searched with ``scale=True`` (5 %: a speed or an
odometer calibration error)."""

MIN_CORRELATION = 0.2
"""Default least peak correlation of the slopes: below it, flagged. Low on purpose
(wheel paths 0.5 m apart on class A: ~0.3); :data:`MIN_SIGNIFICANCE` is the test
that separates a match from chance."""

MIN_SHARPNESS = 0.2
"""Default least sharpness ``1 - second peak / peak`` of the scan: below it, flagged
(a periodic road, or two equally good positions)."""

MIN_SIGNIFICANCE = 6.0
"""Default least significance of the scan's peak (robust z-score against the other
lags): below it, flagged. Measured on simulated class A passes (60 m approach, 60 dB):
two unrelated roads reach 1.7-3.7, the same road 13 on the same wheel path, 6.8 with
0.3 m between the wheel paths, 5.2 with 0.5 m, 2.8 with 0.8 m (the isotropic carpet's
short wavelengths decorrelate across the lane)."""

MIN_OVERLAP = 20.0
"""Default least length of road [m] on which both passes are compared."""

MIN_ROUGHNESS = 1e-5
"""Default least rms [m] of the reference's road AP after removing the nuisance
polynomial: below it the road is too smooth to register on (an ISO 8608 class A road
gives mm)."""

SLOPE_BASELINE = 0.2
"""Baseline [m] of the slopes the scan correlates (the height difference over it):
short enough for a peak a few decimetres wide, long enough that passes on wheel
paths half a metre apart still correlate (the short wavelengths of an isotropic
carpet decorrelate across the lane first)."""

COARSE_FACTOR = 8
"""The coarse scale scan (``scale=True``) correlates slopes over this many times
:data:`SLOPE_BASELINE`, with as many times larger scale steps; the fine scan then
searches around its best scale."""

EXCLUSION = 0.5
"""Default half-width [m] around the scan's peak outside which the second peak is
sought (the slope's correlation length is a few centimetres on a class A road)."""


@dataclass(frozen=True)
class Registration:
    """Estimated position of a pass relative to the reference pass.

    Attributes
    ----------
    shift : float
        [m] The pass's declared position of the reference's ``u = 0`` (the declared
        bridge start): ``x = shift + scale * u``. Positive: the pass declares every
        road feature ``shift`` metres further along than the reference does.
    scale : float
        [-] Stretch of the pass's positions relative to the reference's (1 unless
        estimated): 1.02 for an odometer reading 2 % long.
    correlation : float
        [-] Peak of the normalised cross-correlation of the two APs' slopes (over
        :data:`SLOPE_BASELINE`) on the road used (1: identical up to an offset).
    sharpness : float
        [-] ``1 - second peak / peak`` of the slope cross-correlation scan (0: an
        equally good second position, 1: none).
    significance : float
        [-] How far the peak stands out of the scan's correlations at the other
        lags: ``(peak - median) / sigma``, sigma from their median absolute
        deviation (two unrelated records: ~2-4.5).
    overlap : float
        [m] Length of road (reference positions) on which the passes were compared.
    residual_rms : float
        [m] Rms of the height difference left by the least-squares fit.
    flagged : bool
        Whether the registration is ambiguous; ``reason`` says why.
    reason : str
        Why it was flagged ("" when it is not).
    """

    shift: float
    scale: float
    correlation: float
    sharpness: float
    significance: float
    overlap: float
    residual_rms: float
    flagged: bool = False
    reason: str = ""

    @classmethod
    def identity(cls) -> Registration:
        """The reference pass's own registration (shift 0, scale 1, perfect quality)."""
        return cls(0.0, 1.0, 1.0, 1.0, math.inf, math.inf, 0.0)

    def to_reference(self, x: np.ndarray, *, name: str = "the pass") -> np.ndarray:
        """Positions ``x`` [m] of the pass mapped onto the reference's positions.

        ``u = (x - shift) / scale``. Raises ``ValueError`` (naming ``name`` and the
        reason) for a flagged registration.
        """
        if self.flagged:
            raise ValueError(f"registration of {name} is ambiguous: {self.reason}")
        return (np.asarray(x, dtype=float) - self.shift) / self.scale

    def describe(self) -> dict:
        """The fields as a plain dict (provenance, JSON summaries)."""
        return {
            "shift": self.shift,
            "scale": self.scale,
            "correlation": self.correlation,
            "sharpness": self.sharpness,
            "significance": self.significance,
            "overlap": self.overlap,
            "residual_rms": self.residual_rms,
            "flagged": self.flagged,
            "reason": self.reason,
        }


def road_mask(
    x: np.ndarray, *, span: float, guard: float, skip: float = 0.0
) -> np.ndarray:
    """Samples of a pass on the road off the span, by their declared positions.

    Parameters
    ----------
    x : ndarray (N,)
        Declared positions of the pass [m], the bridge from 0 to ``span``.
    span : float
        Bridge length L [m].
    guard : float
        [m] Cut out on each side of the declared span as well (a pass declared up to
        ``guard`` off still has its bridge inside the cut).
    skip : float
        [m] Also cut the first ``skip`` metres of the record (the suspension's
        transient of an inversion from unknown initial conditions).

    Returns
    -------
    ndarray of bool (N,)
        True on the road: ``x <= -guard`` or ``x >= span + guard``, and
        ``x >= x[0] + skip``.
    """
    x = np.asarray(x, dtype=float)
    return ((x <= -guard) | (x >= span + guard)) & (x >= x[0] + skip)


def register(
    reference_x: np.ndarray,
    reference_ap: np.ndarray,
    x: np.ndarray,
    ap: np.ndarray,
    *,
    span: float,
    max_shift: float = MAX_SHIFT,
    scale: bool = False,
    max_scale: float = MAX_SCALE,
    guard: float | None = None,
    skip: float = 0.0,
    degree: int = 2,
    min_correlation: float = MIN_CORRELATION,
    min_sharpness: float = MIN_SHARPNESS,
    min_significance: float = MIN_SIGNIFICANCE,
    min_overlap: float = MIN_OVERLAP,
    min_roughness: float = MIN_ROUGHNESS,
    exclusion: float = EXCLUSION,
) -> Registration:
    """Shift (and scale) of a pass relative to the reference pass, from the road.

    Matches the apparent profiles (paper Eqs. 8-9) of the two passes over the road off
    the span (see the module docstring): a masked cross-correlation scan of their
    slopes, then least squares of their heights.

    Parameters
    ----------
    reference_x, reference_ap : ndarray (N,)
        Declared positions [m] (bridge start at 0) and AP [m] of the reference pass.
    x, ap : ndarray (M,)
        The same for the pass to register (any sampling; strictly increasing ``x``).
    span : float
        Bridge length L [m]; the span [0, L] widened by ``guard`` is never used.
    max_shift : float
        Largest |shift| searched [m]; an estimate at the bound is flagged.
    scale : bool
        Estimate the scale too (speed or odometer scale error), within
        ``1 ± max_scale``; otherwise it is 1.
    max_scale : float
        Largest |scale - 1| searched with ``scale=True``.
    guard : float, optional
        [m] Cut out on both sides of each pass's declared span (default
        ``max_shift``: each pass's bridge lies within it of where it is declared).
    skip : float
        [m] Cut the first ``skip`` metres of each record (suspension transient).
    degree : int
        Degree of the nuisance polynomial in ``u`` (offset, drift) fitted with the
        shift; -1 for none.
    min_correlation, min_sharpness, min_significance, min_overlap, min_roughness : float
        Flag below these (see :data:`MIN_CORRELATION` ...).
    exclusion : float
        [m] Half-width around the scan's peak outside which its second peak is taken.

    Returns
    -------
    Registration
        The estimate, its quality and whether it is flagged (never raises for an
        ambiguous registration: :meth:`Registration.to_reference` does).

    Raises
    ------
    ValueError
        Bad arguments (naming them): NaN/inf, mismatched lengths, non-increasing
        positions, ``max_shift`` <= 0, ``max_scale`` not in (0, 1), ...
    """
    ux, uy = _pass_arrays("reference", reference_x, reference_ap)
    px, py = _pass_arrays("pass", x, ap)
    span = _checks.positive("span", span)
    max_shift = _checks.positive("max_shift", max_shift)
    max_scale = _checks.in_range("max_scale", max_scale, 0.0, 1.0, closed_high=False)
    if scale and max_scale == 0:
        raise ValueError("max_scale must be > 0 with scale=True")
    guard = max_shift if guard is None else _checks.non_negative("guard", guard)
    skip = _checks.non_negative("skip", skip)
    if isinstance(degree, bool) or not isinstance(degree, int | np.integer):
        raise ValueError(f"degree must be an integer >= -1, got {degree!r}")
    if degree < -1:
        raise ValueError(f"degree must be an integer >= -1, got {degree!r}")
    exclusion = _checks.positive("exclusion", exclusion)
    min_overlap = _checks.non_negative("min_overlap", min_overlap)

    um = road_mask(ux, span=span, guard=guard, skip=skip)
    pm = road_mask(px, span=span, guard=guard, skip=skip)
    # from here on only the road samples exist: the span cannot enter
    ux, uy, px, py = ux[um], uy[um], px[pm], py[pm]
    h = float(np.median(np.diff(ux))) if ux.size > 1 else 0.0
    if ux.size < 8 or px.size < 8 or h <= 0:
        return _flagged(
            "no road recorded off the span (widened by guard = "
            f"{guard:g} m): lengthen the approach or the record after the bridge"
        )
    u_scale = float(np.max(np.abs(ux)))
    rough = _rms_after_polynomial(ux / u_scale, uy, degree)
    if not rough >= min_roughness:
        return _flagged(
            f"the road is too smooth to register on: rms {rough:.3g} m of the "
            f"reference's road AP < min_roughness = {min_roughness:g} m"
        )

    scan = dict(
        h=h,
        max_shift=max_shift,
        min_count=max(8, int(min_overlap / h)),
        exclusion=exclusion,
    )
    w = max(1, int(round(SLOPE_BASELINE / h)))
    scales = np.ones(1)
    if scale:  # coarse to fine: slopes over wc samples allow wc / w times larger steps
        wc = COARSE_FACTOR * w
        coarse = _scan(
            ux,
            uy,
            px,
            py,
            scales=_scales(1.0, max_scale, h, u_scale, w=wc),
            w=wc,
            **scan,
        )
        if coarse is not None:
            step = 0.5 * wc * h / u_scale
            scales = _scales(coarse[1], step, h, u_scale, w=w)
    coarse = _scan(ux, uy, px, py, scales=scales, w=w, **scan)
    if coarse is None:
        return _flagged(
            f"less than min_overlap = {min_overlap:g} m of road overlaps at every shift"
        )
    shift0, scale0, corr, sharp, z, at_bound = coarse
    fit = _refine(ux, uy, px, py, shift0, scale0, fit_scale=scale, degree=degree)
    if fit is None:
        return _flagged(
            "the least-squares refinement found no road in common "
            f"(scan: shift {shift0:.3f} m, scale {scale0:.5f})",
            shift=shift0,
            scale=scale0,
            sharpness=sharp,
            significance=z,
        )
    shift, k, overlap, resid = fit
    reasons = []
    if at_bound or abs(shift) > max_shift - h:
        reasons.append(
            f"the shift {shift:.3f} m is at the bound max_shift = {max_shift:g} m"
        )
    if scale and abs(k - 1) > max_scale - h / u_scale:
        reasons.append(f"the scale {k:.5f} is at the bound 1 ± max_scale")
    if not corr >= min_correlation:
        reasons.append(
            f"the slopes correlate weakly ({corr:.3f} < min_correlation = "
            f"{min_correlation:g})"
        )
    if not z >= min_significance:
        reasons.append(
            f"the correlation peak does not stand out of the scan's spread "
            f"(significance {z:.2f} < min_significance = {min_significance:g})"
        )
    if not sharp >= min_sharpness:
        reasons.append(
            f"the correlation peak is not unique (sharpness {sharp:.3f} < "
            f"min_sharpness = {min_sharpness:g})"
        )
    if overlap < min_overlap:
        reasons.append(
            f"only {overlap:.1f} m of road overlaps (< min_overlap = {min_overlap:g} m)"
        )
    return Registration(
        shift=shift,
        scale=k,
        correlation=corr,
        sharpness=sharp,
        significance=z,
        overlap=overlap,
        residual_rms=resid,
        flagged=bool(reasons),
        reason="; ".join(reasons),
    )


def register_passes(
    reference_x: np.ndarray,
    reference_ap: np.ndarray,
    passes: list[tuple[np.ndarray, np.ndarray]],
    **options,
) -> list[Registration]:
    """:func:`register` of every pass of ``passes`` ((x, ap) pairs) onto one reference.

    ``options`` are those of :func:`register` (keyword-only there too).
    """
    return [register(reference_x, reference_ap, x, ap, **options) for x, ap in passes]


# ----------------------------------------------------------------------- internals


def _pass_arrays(name: str, x, ap) -> tuple[np.ndarray, np.ndarray]:
    x = _checks.finite_array(f"{name} positions", x)
    ap = _checks.finite_array(f"{name} AP", ap)
    if x.shape != ap.shape:
        raise ValueError(
            f"{name} positions and AP must have the same length, got {x.size} and "
            f"{ap.size}"
        )
    _checks.increasing(f"{name} positions", x)
    return x, ap


def _flagged(reason: str, **known) -> Registration:
    fields = dict(
        shift=math.nan,
        scale=math.nan,
        correlation=math.nan,
        sharpness=math.nan,
        significance=math.nan,
        overlap=0.0,
        residual_rms=math.nan,
    )
    fields.update(known)
    return Registration(**fields, flagged=True, reason=reason)


def _basis(t: np.ndarray, degree: int) -> np.ndarray:
    """Legendre polynomials P_0..P_degree of ``t`` in [-1, 1] as columns (N, d + 1)."""
    if degree < 0:
        return np.zeros((t.size, 0))
    return np.polynomial.legendre.legvander(t, degree)


def _rms_after_polynomial(t: np.ndarray, y: np.ndarray, degree: int) -> float:
    b = _basis(t, degree)
    r = y - b @ np.linalg.lstsq(b, y, rcond=None)[0] if b.shape[1] else y
    return float(np.sqrt(np.mean(r**2)))


def _scales(
    centre: float, half: float, h: float, u_scale: float, *, w: int = 1
) -> np.ndarray:
    """Trial scales ``centre ± half`` in steps small enough that the positions at the
    farthest road sample move by at most half a slope baseline (``w`` samples)
    between two of them."""
    step = 0.5 * w * h / u_scale
    n = int(math.ceil(half / step))
    return centre + np.linspace(-half, half, 2 * n + 1)


def _on_uniform(xs: np.ndarray, ys: np.ndarray, grid: np.ndarray, gap: float):
    """(values, valid) of samples ``xs, ys`` on ``grid``: linear, and valid only
    between two neighbouring samples closer than ``gap`` (never across the cut-out
    span or beyond the record)."""
    j = np.searchsorted(xs, grid)
    inside = (j > 0) & (j < xs.size)
    jj = np.clip(j, 1, xs.size - 1)
    valid = inside & (xs[jj] - xs[jj - 1] <= gap)
    valid |= np.isin(grid, xs)  # exactly on a sample
    return np.interp(grid, xs, ys), valid


def _slopes(values: np.ndarray, ok: np.ndarray, h: float, w: int):
    """Slopes over ``w`` samples (a boxcar-smoothed slope) and where they are valid
    (every sample of the ``w + 1`` valid)."""
    bad = np.concatenate([[0], np.cumsum(~ok)])
    valid = (bad[w + 1 :] - bad[: -w - 1]) == 0
    g = (values[w:] - values[:-w]) / (w * h)
    return np.where(valid, g, 0.0), valid.astype(float)


def _scan(ux, uy, px, py, *, h, max_shift, scales, min_count, exclusion, w=1):
    """Coarse (shift, scale), peak correlation, sharpness and whether at the bound:
    the masked correlation of the slopes over ``w`` samples at every lag within
    ``max_shift`` and every trial scale of ``scales``."""
    lags = int(math.floor(max_shift / h))
    grid = np.arange(ux[0], ux[-1] + 0.5 * h, h)
    gap = 3.0 * h
    ref, ref_ok = _on_uniform(ux, uy, grid, gap)
    r, rm = _slopes(ref, ref_ok, h, w)
    ext = np.arange(-lags, grid.size + lags) * h + grid[0]
    best = None
    for k in scales:
        pv, p_ok = _on_uniform(px, py, k * ext, gap * k)
        p, pmask = _slopes(pv, p_ok, h, w)
        ncc, count = _masked_ncc(p, pmask, r, rm)
        ncc = np.where(count >= min_count, ncc, -np.inf)
        i = int(np.argmax(ncc))
        if not np.isfinite(ncc[i]):
            continue
        if best is None or ncc[i] > best[0]:
            best = (ncc[i], k, i, ncc)
    if best is None:
        return None
    peak, k, i, ncc = best
    width = int(math.ceil(exclusion / h)) + w
    far = (np.abs(np.arange(ncc.size) - i) > width) & np.isfinite(ncc)
    second = float(np.max(ncc[far])) if far.any() else -np.inf
    sharp = 1.0 - max(second, 0.0) / peak if peak > 0 else 0.0
    z = 0.0
    if far.sum() > 10:  # the peak against the scan's own spread (robust sigma)
        mid = float(np.median(ncc[far]))
        sigma = 1.4826 * float(np.median(np.abs(ncc[far] - mid)))
        z = (peak - mid) / sigma if sigma > 0 else math.inf
    frac = 0.0
    if 0 < i < ncc.size - 1 and np.all(np.isfinite(ncc[i - 1 : i + 2])):
        a, b, c = ncc[i - 1], ncc[i], ncc[i + 1]
        den = a - 2 * b + c
        frac = 0.5 * (a - c) / den if den < 0 else 0.0
    lag = (i - lags + frac) * h
    at_bound = i in (0, ncc.size - 1)
    return k * lag, float(k), float(peak), float(sharp), float(z), at_bound


def _masked_ncc(p, pm, r, rm):
    """Pearson correlation of ``r`` with ``p[k : k + len(r)]`` over the samples valid
    in both masks, for every k (FFT correlations of the masked sums)."""

    def c(a, b):
        return correlate(a, b, mode="valid", method="fft")

    n = np.rint(c(pm, rm))
    sr, sp = c(pm, r), c(p, rm)
    srr, spp, srp = c(pm, r * r), c(p * p, rm), c(p, r)
    with np.errstate(invalid="ignore", divide="ignore"):
        num = n * srp - sr * sp
        den = np.sqrt(
            np.maximum(n * srr - sr * sr, 0) * np.maximum(n * spp - sp * sp, 0)
        )
        ncc = np.where(den > 0, num / den, -np.inf)
    return ncc, n


def _segments(xs: np.ndarray, gap: float) -> list[slice]:
    """Runs of samples without a gap larger than ``gap`` (approach, after the bridge)."""
    cuts = np.flatnonzero(np.diff(xs) > gap) + 1
    edges = [0, *cuts.tolist(), xs.size]
    return [
        slice(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True) if b - a >= 4
    ]


def _refine(ux, uy, px, py, shift0, scale0, *, fit_scale, degree, margin=0.5):
    """Least squares of the height difference; (shift, scale, overlap [m], rms
    residual [m]) or None without road in common."""
    hp = float(np.median(np.diff(px)))
    splines = [
        (px[sl][0] + margin, px[sl][-1] - margin, CubicSpline(px[sl], py[sl]))
        for sl in _segments(px, 3.0 * hp)
    ]
    xs0 = shift0 + scale0 * ux
    which = np.full(ux.size, -1)
    for j, (lo, hi, _) in enumerate(splines):
        which[(xs0 >= lo) & (xs0 <= hi)] = j
    use = which >= 0
    if use.sum() < 8:
        return None
    u, y, which = ux[use], uy[use], which[use]
    t = u / float(np.max(np.abs(ux)))
    basis = _basis(t, degree)

    def pass_at(shift, k, nu=0):
        xq = shift + k * u
        out = np.empty_like(u)
        for j, (_, _, cs) in enumerate(splines):
            sel = which == j
            out[sel] = cs(xq[sel], nu)
        return out

    def unpack(theta):
        return theta[0], (theta[1] if fit_scale else scale0), theta[1 + fit_scale :]

    def residual(theta):
        shift, k, c = unpack(theta)
        return pass_at(shift, k) - y - basis @ c

    def jac(theta):
        shift, k, _ = unpack(theta)
        d = pass_at(shift, k, 1)
        cols = [d[:, None]] + ([(d * u)[:, None]] if fit_scale else []) + [-basis]
        return np.hstack(cols)

    c0 = (
        np.linalg.lstsq(basis, pass_at(shift0, scale0) - y, rcond=None)[0]
        if basis.shape[1]
        else np.zeros(0)
    )
    theta0 = np.concatenate([[shift0], [scale0] if fit_scale else [], c0])
    sol = least_squares(residual, theta0, jac=jac, method="lm", xtol=1e-14, ftol=1e-14)
    shift, k, _ = unpack(sol.x)
    res = residual(sol.x)
    order = np.argsort(u)
    du = np.diff(u[order])
    overlap = float(np.sum(du[np.diff(which[order]) == 0]))
    return float(shift), float(k), overlap, float(np.sqrt(np.mean(res**2)))


__all__ = [
    "MAX_SCALE",
    "MAX_SHIFT",
    "METHODS",
    "Registration",
    "register",
    "register_passes",
    "road_mask",
]
