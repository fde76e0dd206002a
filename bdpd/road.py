"""Road profiles: smooth, sampled, ISO 8608 random profiles and 2-D carpets.

One module of over 600 lines on purpose: the 1-D profiles and the 2-D carpets share
the ISO 8608 spectrum, its random-phase synthesis and the seeding; the carpet is the
profile generator applied to correlated tracks.

A *road profile* is any object with a method ``elevation(x) -> r(x)`` returning the
wheel-path elevation r [m], **positive up**, at longitudinal positions x [m] measured
from the bridge start (negative on the approach). :class:`SmoothProfile` is the flat
road, :class:`SampledProfile` interpolates samples linearly, :func:`iso8608_profile`
draws a random ISO 8608 profile and :func:`iso8608_carpet` a 2-D road surface (a
"carpet" of parallel tracks across the lane, paper §7.4) whose tracks are correlated
according to a transverse coherence model.

ISO 8608 displacement PSD (one-sided, spatial frequency n in **cycles/m**, not rad/m):

    G_d(n) = G_d(n0) (n / n0)^(-w),    n0 = 0.1 cycle/m,  w = 2

with G_d(n0) [m^3] the geometric mean of the class (:data:`ISO_CLASSES`; class A:
16e-6 m^3). The profile variance is ``integral_{n_min}^{n_max} G_d(n) dn``.

References
----------
ISO 8608:1995/2016, Mechanical vibration - Road surface profiles - Reporting of
measured data.
D. Cebon (1999), Handbook of Vehicle-Road Interaction, Swets & Zeitlinger, §3
(isotropic road surfaces, coherence of parallel tracks).
Elhattab, Uddin & OBrien (2016), J. Civil Struct. Health Monit. 6:839-850, §7.4.
"""

import json
import math
from collections.abc import Callable, Mapping
from typing import Protocol, runtime_checkable

import numpy as np
from scipy import special

from bdpd import _checks
from bdpd._random import Seed, describe_seed, rng

N0 = 0.1
"""Reference spatial frequency n0 of ISO 8608 [cycle/m]."""

ISO_CLASSES: dict[str, float] = {
    "A": 16e-6,
    "B": 64e-6,
    "C": 256e-6,
    "D": 1024e-6,
    "E": 4096e-6,
    "F": 16384e-6,
    "G": 65536e-6,
    "H": 262144e-6,
}
"""ISO 8608 road classes: letter -> G_d(n0) [m^3], geometric mean of the class
(n0 = 0.1 cycle/m). Each class spans a factor 4; class A's upper limit is 32e-6 m^3."""

ROAD_CLASS = "A"
"""Default ISO 8608 class (the paper's roads)."""
SPACING = 0.05
"""Longitudinal sample spacing of a road [m]."""
LANE_WIDTH = 3.6
"""Width of a carpet [m] (one lane, paper §6)."""

DEFAULT_TRACK_SPACING = 0.05
"""Largest carpet track spacing [m] used when ``n_tracks`` is not given."""


# --------------------------------------------------------------------------------------
# Profiles
# --------------------------------------------------------------------------------------


def _in_range(x, samples: np.ndarray) -> np.ndarray:
    """``x`` [m] as a finite float array within the sampled range of ``samples``
    (to 1e-9 of its length), else a ValueError naming the range."""
    x = np.asarray(x, dtype=float)
    _checks.finite_array("x", x, ndim=x.ndim)
    lo, hi = samples[0], samples[-1]
    tol = 1e-9 * (hi - lo)
    if x.size and (x.min() < lo - tol or x.max() > hi + tol):
        raise ValueError(
            f"x must lie in the profile range [{lo:g}, {hi:g}] m, got values in "
            f"[{x.min():g}, {x.max():g}] m"
        )
    return x


@runtime_checkable
class RoadProfile(Protocol):
    """A road profile: any object with ``elevation(x) -> r(x)``.

    r [m] is positive up; x [m] is measured from the bridge start (negative on the
    approach).
    """

    def elevation(self, x: np.ndarray) -> np.ndarray:
        """Elevation r [m] at positions ``x`` [m] (same shape as ``x``)."""
        ...


class SmoothProfile:
    """The perfectly smooth road, r(x) = 0 everywhere."""

    def elevation(self, x: np.ndarray) -> np.ndarray:
        """Return zeros [m] of the shape of ``x`` (``x`` must be finite)."""
        x = np.asarray(x, dtype=float)
        _checks.finite_array("x", x, ndim=x.ndim)
        return np.zeros_like(x)

    def describe(self) -> dict:
        """JSON-serialisable description, ``{"kind": "smooth"}``."""
        return {"kind": "smooth"}

    def __repr__(self) -> str:
        return "SmoothProfile()"


def _info(info: Mapping | None) -> dict:
    """Copy of ``info`` after checking that it is a JSON-serialisable mapping."""
    if info is None:
        return {}
    if not isinstance(info, Mapping):
        raise ValueError(f"info must be a mapping (dict), got {type(info).__name__}")
    try:
        return json.loads(json.dumps(dict(info)))
    except (TypeError, ValueError) as exc:
        raise ValueError(f"info must be JSON-serialisable: {exc}") from None


class SampledProfile:
    """Road profile given by samples, linearly interpolated.

    Parameters
    ----------
    x : array_like, shape (N,)
        Positions [m] from the bridge start, finite and strictly increasing, N >= 2.
    z : array_like, shape (N,)
        Elevations [m] (positive up) at ``x``, finite.
    info : mapping, optional
        JSON-serialisable provenance (e.g. the ISO parameters and seed), returned by
        :meth:`describe`.

    Attributes
    ----------
    x, z : numpy.ndarray
        Read-only copies of the samples.

    Notes
    -----
    :meth:`elevation` refuses positions outside ``[x[0], x[-1]]`` (a tolerance of
    1e-9 of the length absorbs rounding at the ends): a profile that is too short for
    the simulated run is an error, not a silent constant extrapolation.
    """

    def __init__(self, x, z, *, info: Mapping | None = None) -> None:
        x = _checks.increasing("profile x", _checks.finite_array("profile x", x))
        z = _checks.finite_array("profile z", z)
        if z.shape != x.shape:
            raise ValueError(
                f"profile z must have the same length as profile x ({x.size}), "
                f"got {z.size}"
            )
        self._x = x.copy()
        self._z = z.copy()
        self._x.flags.writeable = False
        self._z.flags.writeable = False
        self._info = _info(info)

    @property
    def x(self) -> np.ndarray:
        """Sample positions [m] (read-only)."""
        return self._x

    @property
    def z(self) -> np.ndarray:
        """Sample elevations [m] (read-only)."""
        return self._z

    def elevation(self, x: np.ndarray) -> np.ndarray:
        """Linearly interpolated elevation r(x) [m], same shape as ``x``.

        Raises
        ------
        ValueError
            If ``x`` contains NaN/inf or positions outside the sampled range.
        """
        x = _in_range(x, self._x)
        return np.interp(x, self._x, self._z)

    def describe(self) -> dict:
        """JSON-serialisable description: range, number of samples and ``info``."""
        return {
            "kind": "sampled",
            "x_start": float(self._x[0]),
            "x_end": float(self._x[-1]),
            "samples": int(self._x.size),
            **self._info,
        }

    def __repr__(self) -> str:
        return (
            f"SampledProfile({self._x.size} samples on "
            f"[{self._x[0]:g}, {self._x[-1]:g}] m)"
        )


# --------------------------------------------------------------------------------------
# ISO 8608
# --------------------------------------------------------------------------------------


def _gd_n0(road_class: str, gd_n0: float | None) -> float:
    if not isinstance(road_class, str) or road_class.strip().upper() not in ISO_CLASSES:
        raise ValueError(
            f"road_class must be one of the ISO 8608 classes "
            f"{', '.join(ISO_CLASSES)} (A-H), got {road_class!r}"
        )
    if gd_n0 is not None:
        return _checks.positive("gd_n0", gd_n0)
    return ISO_CLASSES[road_class.strip().upper()]


def iso8608_psd(
    n,
    *,
    road_class: str = ROAD_CLASS,
    gd_n0: float | None = None,
    waviness: float = 2.0,
) -> np.ndarray:
    """ISO 8608 one-sided displacement PSD G_d(n) [m^3].

    G_d(n) = G_d(n0) (n / n0)^(-w), n0 = 0.1 cycle/m.

    Parameters
    ----------
    n : array_like
        Spatial frequencies [cycle/m] (not rad/m), finite and > 0.
    road_class : str, optional
        ISO class letter A-H (:data:`ISO_CLASSES`); ignored if ``gd_n0`` is given.
    gd_n0 : float, optional
        G_d(n0) [m^3], overrides the class value.
    waviness : float, optional
        Exponent w (> 0); ISO 8608 uses 2.

    Returns
    -------
    numpy.ndarray
        G_d(n) [m^3 = m^2/(cycle/m)], same shape as ``n``.
    """
    g0 = _gd_n0(road_class, gd_n0)
    w = _checks.positive("waviness", waviness)
    n = np.asarray(n, dtype=float)
    _checks.finite_array("n", n, ndim=n.ndim)
    if np.any(n <= 0):
        raise ValueError("n (spatial frequency, cycle/m) must be > 0")
    return g0 * (n / N0) ** (-w)


def _psd_integral(a: np.ndarray, b: np.ndarray, g0: float, w: float) -> np.ndarray:
    """Integral of G_d(n) from a to b (a <= b, both > 0) [m^2]."""
    if math.isclose(w, 1.0):
        return g0 * N0 * np.log(b / a)
    return g0 * N0**w * (b ** (1.0 - w) - a ** (1.0 - w)) / (1.0 - w)


class _Synthesis:
    """Sampling grid, FFT length and band variances shared by profiles and carpets."""

    def __init__(self, x_start, x_end, *, n_min, n_max, spacing, g0, w) -> None:
        x0 = _checks.finite("x_start", x_start)
        x1 = _checks.finite("x_end", x_end)
        if x1 <= x0:
            raise ValueError(f"x_end ({x_end!r}) must exceed x_start ({x_start!r})")
        ds = _checks.positive("spacing", spacing)
        lo = _checks.positive("n_min", n_min)
        hi = _checks.positive("n_max", n_max)
        if hi <= lo:
            raise ValueError(f"n_max ({n_max!r}) must exceed n_min ({n_min!r})")
        length = x1 - x0
        n_samples = int(math.ceil(length / ds - 1e-9)) + 1
        n_samples = max(n_samples, 2)
        dx = length / (n_samples - 1)
        if hi > 0.5 / dx * (1 + 1e-12):
            raise ValueError(
                f"spacing ({spacing!r} m) is too coarse for n_max ({n_max!r} cycle/m): "
                f"it must be <= 1/(2 n_max) = {0.5 / hi:g} m"
            )
        # FFT period M*dx >= 2 x length (no repetition over the run), frequency step
        # dn = 1/(M dx) <= n_min/4 and <= (n_max - n_min)/4 (the band is resolved).
        m_needed = max(
            2 * n_samples,
            int(math.ceil(4.0 / (lo * dx))),
            int(math.ceil(4.0 / ((hi - lo) * dx))),
        )
        m = 1 << (m_needed - 1).bit_length()
        dn = 1.0 / (m * dx)
        freqs = np.arange(m // 2 + 1) * dn
        # Only bins with n_min <= n_k <= n_max (not DC, not Nyquist) are nonzero. Bin
        # k carries the integral of G_d over its cell, bounded by the midpoints to its
        # neighbours and by n_min, n_max at the ends: the cells partition the band,
        # so the variances add up exactly to the band integral, and each is
        # G_d(n_k) dn + O(dn^3) inside the band.
        band = np.flatnonzero((freqs >= lo) & (freqs <= hi))
        band = band[(band > 0) & (band < m // 2)]
        edges = np.concatenate(([lo], 0.5 * (freqs[band[:-1]] + freqs[band[1:]]), [hi]))
        var = _psd_integral(edges[:-1], edges[1:], g0, w)
        self.x = np.linspace(x0, x1, n_samples)
        self.x_start = x0
        self.n_samples = n_samples
        self.m = m
        self.freqs = freqs
        self.band = band
        self.amplitude = np.sqrt(2.0 * var)  # cosine amplitudes [m] of the band bins

    def to_space(self, coeffs: np.ndarray) -> np.ndarray:
        """Profiles from complex amplitudes c (..., band): Re sum c e^{2 pi i n x}."""
        shape = coeffs.shape[:-1] + (self.m // 2 + 1,)
        spec = np.zeros(shape, dtype=complex)
        n = self.freqs[self.band]
        # irfft: x_j = (2/M) Re sum_k X_k e^{2 pi i k j / M} for 0 < k < M/2, and the
        # phase factor puts the origin of the cosines at x = 0, not at x_start.
        spec[..., self.band] = (
            0.5 * self.m * coeffs * np.exp(2j * np.pi * n * self.x_start)
        )
        return np.fft.irfft(spec, n=self.m, axis=-1)[..., : self.n_samples]


def iso8608_profile(
    x_start: float,
    x_end: float,
    *,
    road_class: str = ROAD_CLASS,
    gd_n0: float | None = None,
    waviness: float = 2.0,
    n_min: float = 0.01,
    n_max: float = 4.0,
    spacing: float = SPACING,
    seed: Seed,
) -> SampledProfile:
    """Random ISO 8608 road profile by random-phase synthesis (inverse FFT).

    r(x) = sum_i sqrt(2 G_d(n_i) dn) cos(2 pi n_i x + theta_i),  theta_i ~ U(0, 2 pi)

    with n_i = i dn in [n_min, n_max] [cycle/m] and x [m] from the bridge start. The
    sum is evaluated on the whole grid at once by an inverse real FFT of length M (a
    power of two), with dn = 1/(M dx) chosen so that the profile period M dx is at
    least twice the covered length (the profile does not repeat) and
    dn <= min(n_min, n_max - n_min)/4. Only the bins n_min <= n_i <= n_max are
    nonzero. The amplitude of bin i uses the integral of G_d over its cell
    [n_i - dn/2, n_i + dn/2] (the end cells stretched or cut to n_min and n_max)
    instead of G_d(n_i) dn; the two agree to O(dn^3) inside the band, and the
    expected mean square is then exactly
    ``integral_{n_min}^{n_max} G_d(n) dn`` (class A, 0.01-4 cycle/m: 1.596e-5 m^2,
    rms 3.99 mm).

    Parameters
    ----------
    x_start, x_end : float
        Covered range [m] (e.g. -100 for a 100 m approach, to span + a margin).
    road_class : str, optional
        ISO 8608 class A-H (:data:`ISO_CLASSES`). Default "A".
    gd_n0 : float, optional
        G_d(n0) [m^3]; when given it overrides the class value.
    waviness : float, optional
        PSD exponent w (> 0). Default 2.
    n_min, n_max : float, optional
        Band of spatial frequencies [cycle/m] that are nonzero; default 0.01-4
        (wavelengths 100 m to 0.25 m).
    spacing : float, optional
        Largest sample spacing [m] (default 0.05). The grid is uniform from
        ``x_start`` to ``x_end`` inclusive, with the smallest number of samples whose
        spacing does not exceed ``spacing``. Must be <= 1/(2 n_max).
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Random seed; the same int/SeedSequence gives the same profile bit for bit.

    Returns
    -------
    SampledProfile
        Samples ``x`` [m] and ``z`` [m] (positive up).

    Raises
    ------
    ValueError
        For an unknown class (the message lists A-H), non-finite or non-positive
        numbers, ``x_end <= x_start``, ``n_max <= n_min``, a spacing too coarse for
        ``n_max``, or a bad seed.

    References
    ----------
    ISO 8608; Cebon (1999) §3; paper §2 ("rough profile", class A).
    """
    g0 = _gd_n0(road_class, gd_n0)
    w = _checks.positive("waviness", waviness)
    syn = _Synthesis(
        x_start, x_end, n_min=n_min, n_max=n_max, spacing=spacing, g0=g0, w=w
    )
    theta = rng(seed).uniform(0.0, 2.0 * np.pi, size=syn.band.size)
    z = syn.to_space(syn.amplitude * np.exp(1j * theta))
    info = {
        "kind": "iso8608",
        "road_class": road_class.strip().upper() if gd_n0 is None else None,
        "gd_n0": g0,
        "waviness": w,
        "n_min": float(n_min),
        "n_max": float(n_max),
        "seed": describe_seed(seed),
    }
    return SampledProfile(syn.x, z, info=info)


# --------------------------------------------------------------------------------------
# Transverse coherence models
# --------------------------------------------------------------------------------------

CoherenceModel = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""Callable ``gamma(n, b)``: coherency of two parallel tracks b [m] apart at spatial
frequency n [cycle/m] (broadcasting arrays); real, |gamma| <= 1, gamma(n, 0) = 1."""


def cebon_isotropic_coherence(n, b) -> np.ndarray:
    """Coherency of parallel tracks on Cebon's isotropic surface with w = 2.

    gamma(n, b) = z K_1(z),   z = 2 pi n b

    (K_1: modified Bessel function of the second kind). This is the real normalised
    cross-spectral density G_12(n)/G_d(n) of two tracks b [m] apart; the
    magnitude-squared coherence (what :func:`scipy.signal.coherence` estimates) is
    gamma^2. gamma(n, 0) = 1; gamma falls to 0.5 at z = 1.26 (e.g. b = 0.05 m at
    n = 4 cycle/m) and to 0.1 at z = 3.4.

    Parameters
    ----------
    n : array_like
        Spatial frequency [cycle/m], >= 0.
    b : array_like
        Track separation [m], >= 0.

    References
    ----------
    Cebon (1999) §3; see also Sayers (1988), and parameters.md "Road and carpet".
    """
    return isotropic_coherence(n, b, waviness=2.0)


def isotropic_coherence(n, b, *, waviness: float = 2.0) -> np.ndarray:
    """Coherency of parallel tracks on an isotropic surface with 1-D PSD ~ n^-w.

    An isotropic surface whose tracks have G_d(n) ~ n^(-w) has the 2-D PSD
    S(k) ~ |k|^-(w+1); integrating across the track gives, with nu = w/2 and
    z = 2 pi n b,

        gamma(n, b) = 2 (z/2)^nu K_nu(z) / Gamma(nu),

    which is z K_1(z) for w = 2 (:func:`cebon_isotropic_coherence`).

    Parameters
    ----------
    n : array_like
        Spatial frequency [cycle/m], >= 0.
    b : array_like
        Track separation [m], >= 0.
    waviness : float, optional
        w > 0 (default 2).
    """
    nu = 0.5 * _checks.positive("waviness", waviness)
    n = np.asarray(n, dtype=float)
    b = np.asarray(b, dtype=float)
    if not (np.all(np.isfinite(n)) and np.all(np.isfinite(b))):
        raise ValueError("n and b must be finite")
    if np.any(n < 0) or np.any(b < 0):
        raise ValueError("n (cycle/m) and b (track separation, m) must be >= 0")
    z = 2.0 * np.pi * n * b
    out = np.ones(np.broadcast(n, b).shape)
    pos = np.broadcast_to(z, out.shape) > 0
    zp = np.broadcast_to(z, out.shape)[pos]
    with np.errstate(under="ignore"):
        if nu == 1.0:
            out[pos] = zp * special.k1(zp)  # same value, ~10x faster than kv
        else:
            out[pos] = 2.0 * (0.5 * zp) ** nu * special.kv(nu, zp) / special.gamma(nu)
    return out


def fully_correlated_coherence(n, b) -> np.ndarray:
    """gamma = 1: every track is the same profile (no transverse roughness)."""
    return np.ones(np.broadcast(np.asarray(n), np.asarray(b)).shape)


def uncorrelated_coherence(n, b) -> np.ndarray:
    """gamma = 1 for b = 0, else 0: independent tracks (an upper bound)."""
    b = np.asarray(b, dtype=float)
    return np.broadcast_to(np.where(b == 0, 1.0, 0.0), np.broadcast(n, b).shape).copy()


COHERENCE_MODELS: dict[str, CoherenceModel] = {
    "cebon_isotropic": cebon_isotropic_coherence,
    "fully_correlated": fully_correlated_coherence,
    "uncorrelated": uncorrelated_coherence,
}
"""Registry of transverse coherence models: name -> ``gamma(n, b)``. Add an entry (or
pass a callable to :func:`iso8608_carpet`) to use another model, e.g. a measured,
less-than-isotropic coherence."""


# --------------------------------------------------------------------------------------
# Carpet
# --------------------------------------------------------------------------------------


class Carpet:
    """2-D road surface: parallel tracks z[y, x] across the lane.

    Parameters
    ----------
    x : array_like, shape (N,)
        Longitudinal positions [m] from the bridge start, strictly increasing.
    y : array_like, shape (T,)
        Transverse positions [m] of the tracks across the lane (measured from the
        lane edge for :func:`iso8608_carpet`), strictly increasing, T >= 2.
    z : array_like, shape (T, N)
        Elevations [m] (positive up), ``z[j]`` is the track at ``y[j]``.
    info : mapping, optional
        JSON-serialisable provenance, returned by :meth:`describe`.

    Notes
    -----
    :meth:`track` interpolates linearly in y between the two nearest tracks, as the
    paper does (§7.4, "interpolation on the carpet profile"). Between grid lines this
    reduces the variance slightly: at the mid-line it is G_d (1 + gamma(n, s))/2 per
    frequency for track spacing s. For class A, 0.01-4 cycle/m and the default
    s = 0.05 m the total variance is 0.15 % low at the mid-line, and the interpolated
    road differs from the continuous isotropic surface by about 1e-4 m rms there
    (0.18 mm for s = 0.1 m), small against the ~1e-3 m change of road between
    transverse positions 0.3 m apart.
    """

    def __init__(self, x, y, z, *, info: Mapping | None = None) -> None:
        x = _checks.increasing("carpet x", _checks.finite_array("carpet x", x))
        y = _checks.increasing("carpet y", _checks.finite_array("carpet y", y))
        z = _checks.finite_array("carpet z", z, ndim=2)
        if z.shape != (y.size, x.size):
            raise ValueError(
                f"carpet z must have shape (len(y), len(x)) = ({y.size}, {x.size}), "
                f"got {z.shape}"
            )
        self._x, self._y, self._z = x.copy(), y.copy(), z.copy()
        for a in (self._x, self._y, self._z):
            a.flags.writeable = False
        self._info = _info(info)

    @property
    def x(self) -> np.ndarray:
        """Longitudinal positions [m] (read-only)."""
        return self._x

    @property
    def y(self) -> np.ndarray:
        """Transverse track positions [m] (read-only)."""
        return self._y

    @property
    def z(self) -> np.ndarray:
        """Elevations [m], shape (len(y), len(x)) (read-only)."""
        return self._z

    def track(self, y: float) -> SampledProfile:
        """Profile under a wheel at transverse position ``y`` [m].

        Linear interpolation between the two neighbouring tracks (exactly a grid
        track when ``y`` is on one).

        Raises
        ------
        ValueError
            If ``y`` is not a finite number inside ``[y[0], y[-1]]`` (the lane).
        """
        yv = _checks.finite("y", y)
        y0, y1 = self._y[0], self._y[-1]
        if not y0 <= yv <= y1:
            raise ValueError(
                f"y must lie across the lane [{y0:g}, {y1:g}] m, got {y!r}"
            )
        j = int(
            np.clip(np.searchsorted(self._y, yv, side="right") - 1, 0, self._y.size - 2)
        )
        t = (yv - self._y[j]) / (self._y[j + 1] - self._y[j])
        z = (1.0 - t) * self._z[j] + t * self._z[j + 1]
        info = {"kind": "carpet_track", "y": yv, "carpet": self.describe()}
        return SampledProfile(self._x, z, info=info)

    def track_elevations(self, y, x) -> np.ndarray:
        """Elevations [m] of the tracks at transverse positions ``y`` [m] at the
        longitudinal positions ``x`` [m]: ``out[k] = self.track(y[k]).elevation(x)``
        bit for bit (the same blend of the two neighbouring grid tracks, formed for
        every ``y`` at once, and the same linear interpolation along ``x``), without
        building a profile object per track.

        Parameters
        ----------
        y : array_like, shape (K,)
            Transverse positions [m], each inside ``[y[0], y[-1]]``.
        x : array_like, shape (N,)
            Positions [m], finite, inside the carpet's ``[x[0], x[-1]]`` (1e-9 of
            the length of tolerance, as :meth:`SampledProfile.elevation`).

        Returns
        -------
        numpy.ndarray, shape (K, N)

        Raises
        ------
        ValueError
            As :meth:`track` and :meth:`SampledProfile.elevation`.
        """
        yv = [_checks.finite("y", v) for v in np.atleast_1d(y)]
        y0, y1 = self._y[0], self._y[-1]
        for v in yv:
            if not y0 <= v <= y1:
                raise ValueError(
                    f"y must lie across the lane [{y0:g}, {y1:g}] m, got {v!r}"
                )
        x = _in_range(x, self._x)
        ya = np.array(yv, dtype=float)
        j = np.clip(np.searchsorted(self._y, ya, side="right") - 1, 0, self._y.size - 2)
        t = ((ya - self._y[j]) / (self._y[j + 1] - self._y[j]))[:, None]
        z = (1.0 - t) * self._z[j] + t * self._z[j + 1]
        out = np.empty((ya.size,) + x.shape)
        for k in range(ya.size):
            out[k] = np.interp(x, self._x, z[k])
        return out

    def describe(self) -> dict:
        """JSON-serialisable description: grid and ``info``."""
        return {
            "kind": "carpet",
            "x_start": float(self._x[0]),
            "x_end": float(self._x[-1]),
            "samples": int(self._x.size),
            "y": [float(self._y[0]), float(self._y[-1])],
            "tracks": int(self._y.size),
            **self._info,
        }

    def __repr__(self) -> str:
        return (
            f"Carpet({self._y.size} tracks on [{self._y[0]:g}, {self._y[-1]:g}] m x "
            f"{self._x.size} samples on [{self._x[0]:g}, {self._x[-1]:g}] m)"
        )


def _coherence_model(coherence, waviness: float) -> CoherenceModel:
    if callable(coherence):
        return coherence
    if not isinstance(coherence, str) or coherence not in COHERENCE_MODELS:
        raise ValueError(
            f"coherence must be a callable gamma(n, b) or one of "
            f"{', '.join(COHERENCE_MODELS)}, got {coherence!r}"
        )
    if coherence == "cebon_isotropic" and not math.isclose(waviness, 2.0):
        return lambda n, b: isotropic_coherence(n, b, waviness=waviness)
    return COHERENCE_MODELS[coherence]


_JITTER = 1e-10
"""Diagonal jitter added to a singular coherence matrix before its Cholesky factor."""


def _coherence_factor(c: np.ndarray) -> np.ndarray:
    """Factors L with L L^T = C for a stack of coherence matrices C (k, T, T).

    1. Plain Cholesky when every matrix of the stack is positive definite: the usual
       case (the isotropic model at 0.05 m track spacing has smallest eigenvalue
       ~2e-6 at n = 0.01 cycle/m).
    2. Otherwise Cholesky of C + 1e-10 I: a singular or nearly singular model (e.g.
       fully correlated tracks, or very closely spaced tracks at low n). The jitter
       adds independent roughness of relative variance 1e-10 to every track, i.e.
       the coherence becomes gamma/(1 + 1e-10) off the diagonal; tracks meant to be
       identical then differ by ~1.4e-5 of their rms.
    3. If that fails too, the matrix is not positive semi-definite (a bad
       coherence model): the eigen-decomposition C = V diag(lambda) V^T is used
       with lambda clipped at 0 if the negative eigenvalues are at rounding level
       (> -1e-8 T), else ValueError. (Eigen-decompositions are not the default
       because they are ~100x slower here than batched Cholesky.)
    """
    try:
        return np.linalg.cholesky(c)
    except np.linalg.LinAlgError:
        pass
    eye = np.eye(c.shape[-1])
    try:
        return np.linalg.cholesky(c + _JITTER * eye)
    except np.linalg.LinAlgError:
        pass
    lam, vec = np.linalg.eigh(c)
    if np.any(lam < -1e-8 * c.shape[-1]):
        raise ValueError(
            "coherence gives a matrix C_ij = gamma(n, |y_i - y_j|) that is not "
            f"positive semi-definite (eigenvalue {lam.min():.3g})"
        ) from None
    return vec * np.sqrt(np.clip(lam, 0.0, None))[:, None, :]


def iso8608_carpet(
    x_start: float,
    x_end: float,
    *,
    lane_width: float = LANE_WIDTH,
    n_tracks: int | None = None,
    road_class: str = ROAD_CLASS,
    gd_n0: float | None = None,
    waviness: float = 2.0,
    n_min: float = 0.01,
    n_max: float = 4.0,
    spacing: float = SPACING,
    coherence: str | CoherenceModel = "cebon_isotropic",
    seed: Seed,
) -> Carpet:
    """Random 2-D road carpet: ISO 8608 tracks with transverse coherence gamma(n, b).

    Tracks at y_j = j * lane_width / (T - 1), j = 0..T-1 (y from the lane edge).
    Each track has the one-sided PSD G_d(n) of :func:`iso8608_psd`, and two tracks b
    apart have the cross-spectral density gamma(n, b) G_d(n).

    Method: for each frequency bin n_k of the same inverse-FFT grid as
    :func:`iso8608_profile`, build the T x T coherence matrix
    C_ij = gamma(n_k, |y_i - y_j|), factor it as C = L L^T, draw independent complex
    Gaussian amplitudes Z (E|Z|^2 = 1), and give track i the complex amplitude
    a_k (L Z)_i with a_k = sqrt(2 * integral of G_d over the bin); then
    E[r_i r_j] per bin = (a_k^2 / 2) C_ij. All tracks are transformed by one inverse
    FFT along x. L is the Cholesky factor of C. At low n the tracks are almost
    identical and C is nearly singular (for the default model and track spacing its
    smallest eigenvalue is still ~2e-6, so plain Cholesky works); a singular model
    (e.g. "fully_correlated") gets a diagonal jitter of 1e-10 (coherence changed by
    1e-10 relative), and a model that is not positive semi-definite beyond rounding
    is refused. (An eigen-decomposition clipped at 0 is exact for singular C too,
    but is ~100x slower with the threaded LAPACK here; it is only the last resort.)

    Unlike :func:`iso8608_profile` (random phase, fixed amplitudes), the amplitudes
    are Gaussian; each track is then a Gaussian process with the same PSD.

    Parameters
    ----------
    x_start, x_end : float
        Longitudinal range [m] from the bridge start.
    lane_width : float, optional
        Width [m] covered by the tracks (> 0); default 3.6 m (paper §7.4).
    n_tracks : int, optional
        Number of tracks T >= 2; default: the fewest tracks with spacing
        <= :data:`DEFAULT_TRACK_SPACING` (0.05 m, 73 tracks for 3.6 m). Cost grows
        as T^3 per frequency bin. See :class:`Carpet` for the interpolation error.
    road_class, gd_n0, waviness, n_min, n_max, spacing
        As for :func:`iso8608_profile`.
    coherence : str or callable, optional
        Name in :data:`COHERENCE_MODELS` or a callable ``gamma(n, b)`` (n in
        cycle/m, b in m, broadcasting, gamma(n, 0) = 1, |gamma| <= 1, giving a
        positive semi-definite C). Default "cebon_isotropic": Cebon's isotropic
        surface, gamma = z K_1(z), z = 2 pi n b, for w = 2; for another waviness the
        name selects the isotropic surface of that w (:func:`isotropic_coherence`).
        Measured roads are usually less than isotropic (tracks less coherent).
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Random seed (bit-for-bit reproducible for the same int/SeedSequence).

    Returns
    -------
    Carpet

    Raises
    ------
    ValueError
        For a lane width <= 0, n_tracks < 2, an unknown coherence name, a coherence
        that is not 1 at b = 0 or not finite, and the errors of
        :func:`iso8608_profile`.

    References
    ----------
    Cebon (1999) §3 (isotropic surface, coherence of parallel tracks); paper §7.4.
    """
    width = _checks.positive("lane_width", lane_width)
    if n_tracks is None:
        n_tracks = int(math.ceil(width / DEFAULT_TRACK_SPACING - 1e-9)) + 1
    else:
        n_tracks = _checks.positive_int("n_tracks", n_tracks)
        if n_tracks < 2:
            raise ValueError(f"n_tracks must be >= 2, got {n_tracks!r}")
    g0 = _gd_n0(road_class, gd_n0)
    w = _checks.positive("waviness", waviness)
    model = _coherence_model(coherence, w)
    syn = _Synthesis(
        x_start, x_end, n_min=n_min, n_max=n_max, spacing=spacing, g0=g0, w=w
    )
    y = np.linspace(0.0, width, n_tracks)
    # Uniform tracks: C_ij depends on |i - j| only, so gamma is evaluated on the T
    # distinct separations and the matrices are gathered from that table.
    lag = np.abs(np.arange(n_tracks)[:, None] - np.arange(n_tracks)[None, :])
    seps = np.arange(n_tracks) * (width / (n_tracks - 1))
    n_band = syn.freqs[syn.band]
    table = np.asarray(model(n_band[:, None], seps[None, :]), dtype=float)
    table = np.broadcast_to(table, (n_band.size, n_tracks))
    if not np.all(np.isfinite(table)):
        raise ValueError("coherence returned NaN or inf")
    if np.any(np.abs(table[:, 0] - 1.0) > 1e-9) or np.any(np.abs(table) > 1 + 1e-9):
        raise ValueError(
            "coherence must satisfy gamma(n, 0) = 1 and |gamma(n, b)| <= 1"
        )

    gen = rng(seed)
    shape = (syn.band.size, n_tracks)
    zeta = (gen.standard_normal(shape) + 1j * gen.standard_normal(shape)) / math.sqrt(2)

    amps = np.empty(shape, dtype=complex)
    chunk = max(1, 2**20 // n_tracks**2)  # bounds memory at ~8 MB per matrix stack
    for s in range(0, syn.band.size, chunk):
        factor = _coherence_factor(table[s : s + chunk][:, lag])
        amps[s : s + chunk] = np.einsum("kij,kj->ki", factor, zeta[s : s + chunk])

    z = syn.to_space((syn.amplitude[:, None] * amps).T)
    info = {
        "kind": "iso8608_carpet",
        "road_class": road_class.strip().upper() if gd_n0 is None else None,
        "gd_n0": g0,
        "waviness": w,
        "n_min": float(n_min),
        "n_max": float(n_max),
        "coherence": coherence if isinstance(coherence, str) else repr(coherence),
        "seed": describe_seed(seed),
    }
    return Carpet(syn.x, y, z, info=info)
