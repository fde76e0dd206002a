"""Small argument checks shared by the physics modules.

Every check raises :class:`ValueError` with a message that names the argument and
says what is allowed, so that the CLI and the workflow can show it to the user as is.
"""

import math

import numpy as np


def positive(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise if it is not a finite number > 0."""
    v = finite(name, value)
    if v <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return v


def non_negative(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise if it is not a finite number >= 0."""
    v = finite(name, value)
    if v < 0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return v


def finite(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    if isinstance(value, bool | str) or value is None:
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


def positive_int(name: str, value: int) -> int:
    """Return ``value`` as an int, or raise if it is not a whole number >= 1."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise ValueError(f"{name} must be a whole number >= 1, got {value!r}")
    if value < 1:
        raise ValueError(f"{name} must be a whole number >= 1, got {value!r}")
    return int(value)


def in_range(
    name: str, value: float, low: float, high: float, *, closed_high: bool = True
) -> float:
    """Return ``value`` if ``low <= value <= high`` (or ``< high``), else raise."""
    v = finite(name, value)
    ok = low <= v <= high if closed_high else low <= v < high
    if not ok:
        bracket = "]" if closed_high else ")"
        raise ValueError(f"{name} must be in [{low}, {high}{bracket}, got {value!r}")
    return v


def finite_array(name: str, values, *, ndim: int = 1) -> np.ndarray:
    """Return ``values`` as a float array of ``ndim`` dimensions with no NaN/inf."""
    a = np.asarray(values, dtype=float)
    if a.ndim != ndim:
        raise ValueError(f"{name} must be a {ndim}-D array, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = np.flatnonzero(~np.isfinite(a.ravel()))
        raise ValueError(
            f"{name} contains NaN or inf (first at flat index {int(bad[0])})"
        )
    return a


def increasing(name: str, x: np.ndarray) -> np.ndarray:
    """Raise unless ``x`` is strictly increasing (and has at least two samples)."""
    if x.size < 2:
        raise ValueError(f"{name} needs at least two samples, got {x.size}")
    d = np.diff(x)
    if np.any(d <= 0):
        i = int(np.flatnonzero(d <= 0)[0])
        raise ValueError(
            f"{name} must be strictly increasing; sample {i + 1} ({x[i + 1]!r}) "
            f"does not exceed sample {i} ({x[i]!r})"
        )
    return x
