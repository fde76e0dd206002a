"""Recorded passes of an instrumented vehicle: reading, units, gravity, inversion.

A *pass file* holds one recording, as

- **CSV** with a header row: ``time_s``, ``body_acceleration``,
  ``axle_acceleration`` and optionally ``position_m`` (distance travelled along the
  road, e.g. odometer or GNSS) and ``speed_mps``; other columns are ignored. A
  multi-axle vehicle has ``body_acceleration_K`` and ``axle_acceleration_K`` for
  axles K = 1..n, front to rear (the sensors ``body_above_axle<K>`` and ``axle<K>``
  of :func:`bdpd.inversion.apparent_profiles`; a model without a body sensor above
  an axle needs no ``body_acceleration_K`` for it). Lines starting with ``#`` are
  comments. The accelerations' units (``m/s2`` or ``g``; 1 g = 9.80665 m/s2) and
  whether they include gravity are *declared* by the user, never guessed: an
  upward-pointing accelerometer reads +1 g at rest when gravity is included, and the
  static part is removed with the declared local ``gravity``. A mean reading that
  contradicts the declaration gives a :class:`RecordingWarning`.
- **netCDF** in the layout ``bdpd simulate`` writes (``time``, ``x``,
  ``body_acceleration``/``axle_acceleration`` in m s-2 without gravity, or
  ``sensor_acceleration(time, sensor)`` for a multi-axle pass). Its units are those
  of the file; truth variables (``bridge_displacement``, ``road_profile``,
  ``apparent_profile``...) are carried along in :attr:`Recording.truth` for checks
  and never used by the analysis.

Time must be strictly increasing and uniform within :data:`JITTER` of the median
step. An optional zero-phase Butterworth low-pass (``lowpass_hz``) is applied to
the accelerations before inversion.

Positions: a recording's position channel (``position_m``; else the integral of
``speed_mps``; else a declared constant speed times time) is the *first* axle's
distance along the road; ``bridge_start`` (the position where that axle reaches
the bridge) shifts it to ``x`` from the bridge start, negative on the approach, as
``bdpd simulate`` writes it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.integrate
import scipy.signal

from bdpd import _checks
from bdpd.inversion import apparent_profile, apparent_profiles
from bdpd.io import read_table
from bdpd.vehicle import QuarterCar, as_linear

STANDARD_GRAVITY = 9.80665
"""1 g [m s-2] (the unit of an accelerometer reading in g)."""

UNITS = ("m/s2", "g")
"""Declared units of the accelerations in a CSV pass file."""

JITTER = 0.01
"""Largest deviation of a time step from the median step, as a fraction of it."""

LOWPASS_ORDER = 4
"""Order of the Butterworth low-pass (applied forwards and backwards: zero phase)."""

TRUTH_VARIABLES = (
    "bridge_displacement",
    "road_profile",
    "apparent_profile",
    "apparent_profile_truth",
    "body_displacement",
    "axle_displacement",
    "body_velocity",
    "axle_velocity",
)
"""netCDF variables carried along as truth (checks only; never used)."""


class RecordingWarning(UserWarning):
    """A pass file's readings disagree with the declared units or gravity."""


@dataclass(frozen=True, eq=False)
class Recording:
    """One recorded pass, accelerations in m s-2 without gravity, positive up.

    Attributes
    ----------
    path : str
        The pass file.
    time : ndarray (N,)
        Time of each sample [s], as recorded.
    dt : float
        Sampling interval [s] (the mean step; uniform within :data:`JITTER`).
    sensors : dict of str to ndarray (N,)
        Accelerations [m s-2], gravity removed: ``body_acceleration`` and
        ``axle_acceleration`` for a quarter car; the vehicle's sensor names
        (``body_above_axle<K>``, ``axle<K>``) for a multi-axle vehicle.
    position : ndarray (N,) or None
        First axle's distance along the road [m] from the file (``position_m``, or
        ``x`` of a netCDF pass), else None.
    speed : ndarray (N,) or None
        Speed [m s-1] from the file (``speed_mps`` or ``speed``), else None.
    truth : dict
        netCDF only: :data:`TRUTH_VARIABLES` present in the file (never used).
    sha256 : str
        Content hash of the file (provenance).
    kind : str
        ``csv`` or ``netcdf``.
    """

    path: str
    time: np.ndarray
    dt: float
    sensors: dict
    position: np.ndarray | None
    speed: np.ndarray | None
    truth: dict = field(default_factory=dict)
    sha256: str = ""
    kind: str = "csv"

    @property
    def samples(self) -> int:
        return int(self.time.size)


def sha256(path: str | Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with Path(path).open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def sensor_columns(vehicle) -> dict[str, str]:
    """CSV column -> sensor name the inversion of ``vehicle`` needs.

    Quarter car: ``body_acceleration``, ``axle_acceleration`` (themselves). Other
    models: ``body_acceleration_K`` -> ``body_above_axle<K>`` and
    ``axle_acceleration_K`` -> ``axle<K>`` for every such sensor of the model.

    Raises
    ------
    ValueError
        For a vehicle whose sensors are not named like that (a ``linear`` vehicle
        with its own sensors: give its pass as netCDF).
    """
    if vehicle is None or isinstance(vehicle, QuarterCar):
        return {
            "body_acceleration": "body_acceleration",
            "axle_acceleration": "axle_acceleration",
        }
    cols = {}
    for s in as_linear(vehicle).sensors:
        if s.startswith("body_above_axle"):
            cols[f"body_acceleration_{s.removeprefix('body_above_axle')}"] = s
        elif s.startswith("axle") and s[4:].isdigit():
            cols[f"axle_acceleration_{s[4:]}"] = s
        else:
            raise ValueError(
                f"vehicle sensor {s!r} has no CSV column name; CSV pass files support "
                "sensors axle<K> and body_above_axle<K> (give such a pass as netCDF)"
            )
    return cols


def _check_time(path, t: np.ndarray, *, jitter: float) -> float:
    try:
        _checks.increasing("time_s", t)
    except ValueError as err:
        raise ValueError(f"{path}: column {err}") from None
    d = np.diff(t)
    step = float(np.median(d))
    bad = np.flatnonzero(np.abs(d - step) > jitter * step)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{path}: column time_s is not uniform: step {d[i]:.6g} s between rows "
            f"{i + 2} and {i + 3} (data rows counted from 2) differs from the median "
            f"step {step:.6g} s by more than {100 * jitter:g} %"
        )
    return float((t[-1] - t[0]) / (t.size - 1))


def _check_convention(path, name, mean, *, units, gravity_included, gravity) -> None:
    """Warn when a channel's mean reading contradicts the declared convention."""
    g_unit = STANDARD_GRAVITY if units == "g" else 1.0
    expected = {  # what the mean reading would be, in the file's units
        ("m/s2", True): gravity,
        ("m/s2", False): 0.0,
        ("g", True): gravity / STANDARD_GRAVITY,
        ("g", False): 0.0,
    }
    declared = expected[(units, gravity_included)]
    best = min(expected, key=lambda k: abs(mean - expected[k]))
    if abs(mean - expected[best]) < abs(mean - declared) - 0.1 * gravity / g_unit:
        u, inc = best
        warnings.warn(
            f"{path}: column {name} has mean {mean:.4g} {units}, which looks like "
            f"{u} with gravity {'included' if inc else 'not included'}; declared "
            f"{units}, gravity {'included' if gravity_included else 'not included'}",
            RecordingWarning,
            stacklevel=3,
        )


def lowpass(values: np.ndarray, *, dt: float, cutoff_hz: float) -> np.ndarray:
    """Zero-phase Butterworth low-pass of order :data:`LOWPASS_ORDER` along axis 0.

    Parameters
    ----------
    values : ndarray (N, ...)
        Samples every ``dt`` [s].
    cutoff_hz : float
        -3 dB frequency of each direction [Hz] (forward-backward: -6 dB overall);
        must be below the Nyquist frequency ``1 / (2 dt)``.
    """
    cutoff_hz = _checks.positive("lowpass_hz", cutoff_hz)
    nyquist = 0.5 / dt
    if cutoff_hz >= nyquist:
        raise ValueError(
            f"lowpass_hz = {cutoff_hz:g} Hz must be below the Nyquist frequency "
            f"{nyquist:g} Hz of the recording"
        )
    sos = scipy.signal.butter(LOWPASS_ORDER, cutoff_hz, fs=1.0 / dt, output="sos")
    return scipy.signal.sosfiltfilt(sos, values, axis=0)


def read_recording(
    path: str | Path,
    *,
    vehicle=None,
    units: str | None = None,
    gravity_included: bool | None = None,
    gravity: float = STANDARD_GRAVITY,
    lowpass_hz: float | None = None,
    jitter: float = JITTER,
) -> Recording:
    """Read a pass file (CSV or netCDF, by its suffix ``.nc``) into a :class:`Recording`.

    Parameters
    ----------
    path : str or Path
        The pass file.
    vehicle : vehicle model, optional
        Which sensors to read (:func:`sensor_columns`); default the quarter car.
    units : {"m/s2", "g"}
        Units of the CSV accelerations (required for CSV; netCDF files are in m s-2).
    gravity_included : bool
        Whether the CSV readings include gravity (required for CSV).
    gravity : float
        Local gravity [m s-2] removed when it is included (default 9.80665).
    lowpass_hz : float, optional
        Cut-off of the zero-phase low-pass [Hz] (:func:`lowpass`); None: no filter.
    jitter : float
        Allowed deviation of a time step from the median step (fraction).

    Raises
    ------
    ValueError
        Naming the file and the column or line: no such file, missing column, NaN or
        inf, non-monotonic or non-uniform time, undeclared or unknown units, a
        cut-off above Nyquist.

    Warns
    -----
    RecordingWarning
        When a CSV channel's mean reading contradicts the declared units/gravity.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such pass file")
    gravity = _checks.positive("gravity", gravity)
    if path.suffix == ".nc":
        rec = _read_netcdf(path, vehicle=vehicle, jitter=jitter)
    else:
        rec = _read_csv_pass(
            path,
            vehicle=vehicle,
            units=units,
            gravity_included=gravity_included,
            gravity=gravity,
            jitter=jitter,
        )
    if lowpass_hz is not None:
        sensors = {
            k: lowpass(v, dt=rec.dt, cutoff_hz=lowpass_hz)
            for k, v in rec.sensors.items()
        }
        rec = dataclasses.replace(rec, sensors=sensors)
    return rec


def _read_csv_pass(path, *, vehicle, units, gravity_included, gravity, jitter):
    if units is None:
        raise ValueError(
            f"{path}: the units of the accelerations are not declared (signals.units: "
            f"{' or '.join(UNITS)})"
        )
    if units not in UNITS:
        raise ValueError(f"units must be one of {', '.join(UNITS)}, got {units!r}")
    if not isinstance(gravity_included, bool):
        raise ValueError(
            f"{path}: whether the readings include gravity is not declared "
            f"(signals.gravity_included: true or false), got {gravity_included!r}"
        )
    cols = sensor_columns(vehicle)
    data = read_table(path, ["time_s", *cols], ["position_m", "speed_mps"])
    t = data["time_s"]
    dt = _check_time(path, t, jitter=jitter)
    scale = STANDARD_GRAVITY if units == "g" else 1.0
    sensors = {}
    for col, name in cols.items():
        raw = data[col]
        _check_convention(
            path,
            col,
            float(raw.mean()),
            units=units,
            gravity_included=gravity_included,
            gravity=gravity,
        )
        a = raw * scale
        sensors[name] = a - gravity if gravity_included else a
    position = data.get("position_m")
    if position is not None:
        try:
            _checks.increasing("position_m", position)
        except ValueError as err:
            raise ValueError(f"{path}: column {err}") from None
    speed = data.get("speed_mps")
    if speed is not None and np.any(speed <= 0):
        i = int(np.flatnonzero(speed <= 0)[0])
        raise ValueError(f"{path}, line {i + 2}: column speed_mps must be > 0")
    return Recording(
        path=str(path),
        time=t,
        dt=dt,
        sensors=sensors,
        position=position,
        speed=speed,
        sha256=sha256(path),
        kind="csv",
    )


def _read_netcdf(path, *, vehicle, jitter):
    import xarray as xr

    try:
        ds = xr.open_dataset(path, engine="netcdf4")
    except (OSError, ValueError) as err:
        raise ValueError(f"{path}: not a readable netCDF file ({err})") from None
    with ds:
        for name in ("time", "x"):
            if name not in ds.variables:
                raise ValueError(
                    f"{path}: missing variable {name} (bdpd simulate layout)"
                )
        t = np.asarray(ds.time.values, dtype=float)
        dt = _check_time(path, t, jitter=jitter)
        multi = "sensor_acceleration" in ds
        if vehicle is not None and not isinstance(vehicle, QuarterCar):
            if not multi:
                raise ValueError(
                    f"{path}: a quarter-car pass, but the vehicle is multi-axle"
                )
            names = [str(s) for s in ds.sensor.values]
            want = list(as_linear(vehicle).sensors)
            missing = [s for s in want if s not in names]
            if missing:
                raise ValueError(f"{path}: missing sensor(s) {', '.join(missing)}")
            raw = {s: ds.sensor_acceleration.values[:, names.index(s)] for s in want}
        else:
            if multi:
                raise ValueError(
                    f"{path}: a multi-axle pass; give its vehicle file (a quarter car "
                    "was assumed)"
                )
            raw = {}
            for name in ("body_acceleration", "axle_acceleration"):
                if name not in ds:
                    raise ValueError(f"{path}: missing variable {name}")
                raw[name] = ds[name].values
        sensors = {}
        for name, v in raw.items():
            v = np.asarray(v, dtype=float)
            if not np.all(np.isfinite(v)):
                raise ValueError(f"{path}: variable {name} contains NaN or inf")
            sensors[name] = v
        truth = {k: np.asarray(ds[k].values) for k in TRUTH_VARIABLES if k in ds}
        position = np.asarray(ds.x.values, dtype=float)
        speed = np.asarray(ds.speed.values, dtype=float) if "speed" in ds else None
    return Recording(
        path=str(path),
        time=t,
        dt=dt,
        sensors=sensors,
        position=position,
        speed=speed,
        truth=truth,
        sha256=sha256(path),
        kind="netcdf",
    )


def positions(
    rec: Recording, *, bridge_start: float, speed: float | None = None
) -> np.ndarray:
    """First axle's position from the bridge start [m] at every sample.

    From the file's position channel if any, else the trapezoidal integral of its
    speed channel, else ``speed`` [m s-1] times the time since the first sample; in
    the last two cases the distance is counted from the first sample. Then
    ``bridge_start`` (where the first axle reaches the bridge, in those units) is
    subtracted.

    Raises
    ------
    ValueError
        If none of the three is available.
    """
    bridge_start = _checks.finite("bridge_start", bridge_start)
    if rec.position is not None:
        travelled = rec.position
    elif rec.speed is not None:
        travelled = scipy.integrate.cumulative_trapezoid(
            rec.speed, rec.time, initial=0.0
        )
    elif speed is not None:
        travelled = _checks.positive("speed", speed) * (rec.time - rec.time[0])
    else:
        raise ValueError(
            f"{rec.path}: no position_m or speed_mps column; declare the pass's speed"
        )
    return travelled - bridge_start


@dataclass(frozen=True, eq=False)
class RecordedProfile:
    """Apparent profile(s) of a recording (Eq. 9 from zero initial conditions).

    Attributes
    ----------
    time : ndarray (N,)
        [s] from the first sample.
    x : ndarray (N,)
        First axle's position from the bridge start [m].
    ap : ndarray (N,) or (N, contacts)
        Apparent profile [m]; contact c lies at ``x - offsets[c]``.
    names : tuple of str
        ``("axle1",)`` for the quarter car; the contacts of a multi-axle vehicle.
    offsets : ndarray (contacts,)
        [m behind the first axle].
    """

    time: np.ndarray
    x: np.ndarray
    ap: np.ndarray
    names: tuple
    offsets: np.ndarray

    @property
    def contact_x(self) -> np.ndarray:
        """(N, contacts) position of each contact from the bridge start [m]."""
        return self.x[:, None] - self.offsets[None, :]

    @property
    def ap2d(self) -> np.ndarray:
        return self.ap if self.ap.ndim == 2 else self.ap[:, None]


def invert(rec: Recording, vehicle, *, x: np.ndarray) -> RecordedProfile:
    """Apparent profile(s) of a recording from zero initial conditions (paper §7.2).

    The state of the vehicle when the recording starts is unknown, so the inversion
    (Eqs. 8-9, :func:`bdpd.inversion.apparent_profile` or
    :func:`~bdpd.inversion.apparent_profiles`) starts from rest at zero; the error
    this makes is removed by :mod:`bdpd.drift`.
    """
    time = rec.time - rec.time[0]
    if vehicle is None or isinstance(vehicle, QuarterCar):
        vehicle = QuarterCar() if vehicle is None else vehicle
        ap = apparent_profile(
            rec.sensors["body_acceleration"],
            rec.sensors["axle_acceleration"],
            vehicle=vehicle,
            dt=rec.dt,
            initial_conditions="zero",
        )
        return RecordedProfile(time, x, ap, ("axle1",), np.zeros(1))
    prof = apparent_profiles(
        rec.sensors, vehicle=vehicle, dt=rec.dt, initial_conditions="zero"
    )
    return RecordedProfile(
        time, x, prof.profiles, tuple(prof.names), np.asarray(prof.offsets)
    )


def check_covers(path, x_contacts: np.ndarray, span: float) -> None:
    """Raise unless every contact's position covers the bridge [0, span] [m]."""
    lo, hi = float(np.max(x_contacts[0])), float(np.min(x_contacts[-1]))
    if lo > 0.0 or hi < span:
        raise ValueError(
            f"{path}: the position channel covers x = [{lo:.4g}, {hi:.4g}] m from the "
            f"bridge start (every axle), not the bridge [0, {span:g}] m: check "
            "bridge_start and the position/speed"
        )
    if not math.isfinite(lo):
        raise ValueError(f"{path}: positions are not finite")
