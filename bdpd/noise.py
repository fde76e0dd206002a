"""Measurement noise: Gaussian white noise at a given signal-to-noise ratio.

The paper (§7.1) contaminates the acceleration histories at SNR = 60 dB. We use

    SNR = 10 log10(P_signal / P_noise),   sigma_n = rms(signal) 10^(-SNR/20),

with P = mean square (rms^2, the mean included) of the whole record, and zero-mean
Gaussian white noise of standard deviation sigma_n added independently to each
channel and each pass (parameters.md, "Uncertainty sources"; the definition is
inferred, the paper does not state it).

References
----------
Elhattab, Uddin & OBrien (2016), J. Civil Struct. Health Monit. 6:839-850, §7.1.
"""

import math
from collections.abc import Mapping

import numpy as np

from bdpd import _checks
from bdpd._random import Seed, rng, spawn


def _snr(snr_db) -> float | None:
    """Checked SNR [dB]: None for no noise (None or +inf), else a finite float."""
    if snr_db is None:
        return None
    if isinstance(snr_db, bool | str) or not isinstance(
        snr_db, int | float | np.integer | np.floating
    ):
        raise ValueError(f"snr_db must be a number of dB or None, got {snr_db!r}")
    v = float(snr_db)
    if math.isnan(v) or v == -math.inf:
        raise ValueError(f"snr_db must be a number of dB, +inf or None, got {snr_db!r}")
    return None if v == math.inf else v


def noise_std(signal, *, snr_db: float | None) -> float:
    """Noise standard deviation sigma_n = rms(signal) 10^(-snr_db/20).

    Parameters
    ----------
    signal : array_like, shape (N,)
        One channel (any unit); finite.
    snr_db : float
        SNR [dB]; None or +inf give 0.

    Returns
    -------
    float
        sigma_n, in the unit of ``signal``.
    """
    snr = _snr(snr_db)
    x = _checks.finite_array("signal", signal)
    if snr is None or x.size == 0:
        return 0.0
    return float(np.sqrt(np.mean(x * x)) * 10.0 ** (-snr / 20.0))


def add_noise(signal, *, snr_db: float | None, seed: Seed) -> np.ndarray:
    """Return ``signal`` plus Gaussian white noise at ``snr_db`` dB.

    Parameters
    ----------
    signal : array_like, shape (N,)
        One channel (e.g. an acceleration history [m/s^2]); finite. For several
        channels use :func:`add_channel_noise`.
    snr_db : float or None
        Signal-to-noise ratio [dB], SNR = 10 log10(P_signal/P_noise), any finite
        value (negative: more noise than signal). ``None`` or ``math.inf``: no noise,
        a copy of the signal is returned.
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Random seed (bit-for-bit reproducible for the same int/SeedSequence).

    Returns
    -------
    numpy.ndarray, shape (N,)
        A new float array. A signal of zero rms is returned unchanged.

    Raises
    ------
    ValueError
        If ``snr_db`` is text, a bool, NaN or -inf; if ``signal`` is not a finite
        1-D array; if ``seed`` is not an int, SeedSequence or Generator.
    """
    snr = _snr(snr_db)
    gen = rng(seed)
    if np.ndim(signal) != 1:
        raise ValueError(
            f"signal must be a 1-D array (one channel), got shape {np.shape(signal)}; "
            "use add_channel_noise for several channels"
        )
    x = _checks.finite_array("signal", signal)
    if snr is None:
        return x.copy()
    sd = noise_std(x, snr_db=snr)
    return x + sd * gen.standard_normal(x.shape)


def add_channel_noise(
    signals: Mapping[str, np.ndarray] | np.ndarray,
    *,
    snr_db: float | None,
    seed: Seed,
) -> dict[str, np.ndarray] | np.ndarray:
    """Add independent white noise at ``snr_db`` to each channel.

    Each channel gets its own sigma_n from its own rms, and its own random stream:
    child generators are spawned from ``seed`` (one per channel, in order), so the
    noise of one channel does not depend on the other channels' lengths.

    Parameters
    ----------
    signals : mapping of str to array_like, or array_like of shape (C, N)
        Channels: a dict ``{name: 1-D array}`` (lengths may differ; child seeds follow
        the insertion order) or a 2-D array, one row per channel.
    snr_db : float or None
        SNR [dB] for every channel; ``None`` or ``math.inf``: no noise (copies).
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Random seed.

    Returns
    -------
    dict or numpy.ndarray
        Same container kind, keys and shapes as ``signals``.

    Raises
    ------
    ValueError
        As :func:`add_noise`; also for an array argument that is not 2-D.
    """
    snr = _snr(snr_db)
    if isinstance(signals, Mapping):
        names = list(signals)
        gens = spawn(seed, len(names))
        return {
            k: add_noise(
                _checks.finite_array(f"signals[{k!r}]", signals[k]), snr_db=snr, seed=g
            )
            for k, g in zip(names, gens, strict=True)
        }
    x = _checks.finite_array("signals", signals, ndim=2)
    return channel_noise_of_finite(x, snr_db=snr, seed=seed)


def channel_noise_of_finite(x: np.ndarray, *, snr_db: float | None, seed: Seed):
    """:func:`add_channel_noise` of a 2-D float array the caller knows is finite
    (e.g. a pass the compiled kernel just flagged finite), without checking it again.

    The same generators, draws and order as :func:`add_noise` of each row (its own
    child of ``seed``), the same numbers bit for bit: ``x + sd * n`` is formed in
    the output array (``n`` drawn into it, scaled and shifted in place).
    """
    snr = _snr(snr_db)
    x = np.asarray(x, dtype=float)
    gens = spawn(seed, x.shape[0])
    if snr is None:
        return x.copy()
    out = np.empty(x.shape)
    scale = 10.0 ** (-snr / 20.0)
    for i, g in enumerate(gens):  # add_noise of each row, without re-checking it
        xi, oi = x[i], out[i]
        sd = float(np.sqrt(np.mean(xi * xi)) * scale) if xi.size else 0.0
        g.standard_normal(out=oi)
        oi *= sd
        oi += xi
    return out
