"""Vehicle calibration: suspension and tyre properties from passes over a known profile.

An instrumented vehicle drives over a stretch of road whose profile is known (a
surveyed approach, a calibration bump). On rigid ground the vehicle is a linear
time-invariant system driven by the profile under its tyres (and the profile's rate,
through the tyre damping), so its accelerations are a known function of its
properties. :func:`calibrate` finds the properties that make the simulated
accelerations match the measured ones, by nonlinear least squares
(:func:`scipy.optimize.least_squares`, trust-region reflective with bounds).

Forward model (the simulator's own, :func:`bdpd.vbi.rigid_road_pass`): the vehicle's
:class:`~bdpd.vehicle.LinearVehicle` on rigid ground,
``M u'' + (C + T' ct T) u' + (K + T' kt T) u = T' (kt p + ct p')`` with ``p`` the
profile (linearly interpolated, :class:`~bdpd.road.SampledProfile`) under each tyre and
``p' = v dp/dx``, integrated by the Newmark average-acceleration recurrence
(:class:`~bdpd.newmark.LTIIntegrator`) at the record's own time step. The measured
channels are the accelerometers ``body_acceleration``/``axle_acceleration`` (quarter
car; sensors ``body_above_axle1``/``axle1``) or ``body_acceleration_K``/
``axle_acceleration_K`` (half car, axle K = 1..n front to rear), gravity removed,
positive up, in m s-2.

Unknowns of each pass besides the vehicle's properties:

* the vehicle's state when the fitted window starts (2 n displacements and
  velocities) and a constant bias of every accelerometer: they enter linearly and are
  eliminated at every evaluation by a linear least-squares solve (variable
  projection), so the record may start anywhere, in any state;
* the profile's position along the record, a shift ``position_offset`` [m] of the
  nominal position (a few centimetres of misplacement bias the stiffnesses), and a
  ``speed_factor`` (the speed, or the odometer's scale): the first axle is at
  ``s = s_c + offset + factor (s_nom - s_c)`` of the profile, ``s_c`` the profile's
  centre. Both are fitted unless taken from a registration (``fit_position`` /
  ``fit_speed`` False); their tolerances bound the search and fix the fitted window
  (the samples during which every axle stays on the profile for any offset and factor
  within the tolerances). A coarse scan over the offset precedes the fit.

Each channel's residual is divided by its noise level, estimated as the rms of the
measured channel at first and of its residual after a first fit (a second fit then
starts from the first): feasible weighted least squares. Standard errors are
``sqrt(diag(s^2 (J' J)^-1))`` from the Jacobian ``J`` of the weighted residual at the
solution with respect to every fitted quantity (the linear ones included),
``s^2 = sum r^2 / (m - p)`` the residual variance.

Identifiability. The response to a known profile is unchanged when every mass,
damping and stiffness is multiplied by one factor (the equations of motion scale as a
whole), so not every mass may be free: masses come from weighing and at most all but
one may be freed (:data:`MASSES`). With the masses known, the body and axle
accelerations of a quarter car determine ``k_s``, ``c_s``, ``k_t`` and ``c_t``: the
axle's equation gives the tyre force, the body's the suspension force, each linear in
its own stiffness and damping over a broadband profile. A pass at one speed excites
the profile's wavelengths at one set of frequencies; class A roads are broadband
enough for both modes (body bounce ~0.7 Hz needs a few seconds of record, see
``docs/calibration.md``).

The result's vehicle file (:meth:`CalibrationResult.vehicle_document`) is one
:func:`bdpd.vehicle.load_vehicle` reads: a ``half_car``, or a ``quarter_car`` (a
tyre damping within :data:`SIGNIFICANCE` standard errors of 0 left out; a larger one
makes it a ``linear`` vehicle). The known stretch must be rigid ground (not a bridge).
"""

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.optimize

from bdpd import _checks
from bdpd.newmark import LTIIntegrator
from bdpd.recording import JITTER
from bdpd.road import SampledProfile
from bdpd.vbi import path
from bdpd.vehicle.half_car import HALF_CAR_KEYS, HalfCar
from bdpd.vehicle.linear import LinearVehicle, standard_sensors
from bdpd.vehicle.quarter_car import QuarterCar

MODELS = ("quarter_car", "half_car")
"""Vehicle models :func:`calibrate` fits."""

FITTABLE = {
    "quarter_car": (
        "body_mass",
        "axle_mass",
        "suspension_stiffness",
        "suspension_damping",
        "tyre_stiffness",
        "tyre_damping",
    ),
    "half_car": (
        "body_mass",
        "body_pitch_inertia",
        "axle_mass",
        "suspension_stiffness",
        "suspension_damping",
        "tyre_stiffness",
        "tyre_damping",
    ),
}
"""Properties that may be freed, per model (the half car's geometry is never fitted)."""

MASSES = {
    "quarter_car": ("body_mass", "axle_mass"),
    "half_car": ("body_mass", "body_pitch_inertia", "axle_mass"),
}
"""The inertias of each model: they may not all be free together."""

DEFAULT_FREE = (
    "suspension_stiffness",
    "suspension_damping",
    "tyre_stiffness",
    "tyre_damping",
)
"""Properties freed by default: every stiffness and damping, no mass."""

POSITION_TOLERANCE = 0.5
"""Default largest |position_offset| [m] searched."""
SPEED_TOLERANCE = 0.02
"""Default largest |speed_factor - 1| searched."""
MAX_EVALUATIONS = 400
SIGNIFICANCE = 2.0
"""A quarter car's tyre damping within this many standard errors of 0 is written as
none (a ``quarter_car`` file; :attr:`CalibrationResult.tyre_damping_dropped`)."""
"""Default limit of residual evaluations of each least-squares fit."""

_DAMPING = ("suspension_damping", "tyre_damping")
_PER_AXLE = ("axle_mass", *DEFAULT_FREE)


class CalibrationError(ValueError):
    """The calibration failed: no convergence, or the data do not identify it."""


@dataclass(frozen=True)
class CalibrationPass:
    """One recorded pass over the known profile.

    Parameters
    ----------
    time : array_like (N,)
        Sample times [s], uniform within :data:`bdpd.recording.JITTER` (1 %) of the
        mean step; the samples are taken as uniform at the mean step (as the
        inversion takes them).
    accelerations : mapping of str to array_like (N,)
        Measured accelerations [m s-2], gravity removed, positive up, by channel name
        (``body_acceleration``, ``axle_acceleration``; half car ``..._K``).
    position : array_like (N,)
        Nominal position [m] of the first axle on the profile's x axis at each sample
        (e.g. ``position_m - profile_start``, or ``speed * (t - t0) - profile_start``).
    name : str
        Label for messages (e.g. the file name).
    """

    time: np.ndarray
    accelerations: Mapping
    position: np.ndarray
    name: str = "pass"


@dataclass(frozen=True)
class Estimate:
    """A fitted quantity: ``value``, ``standard_error`` (same unit) and whether the
    value sits on a bound of the search (``at_bound``: then the standard error is
    that of the unconstrained curvature and only indicative)."""

    value: float
    standard_error: float
    at_bound: bool = False


@dataclass(frozen=True)
class PassFit:
    """What the fit found for one pass: ``position_offset`` [m] and
    ``speed_factor`` (None where taken from the registration), the initial state
    (``initial_state``: DOF displacements then velocities at the window start),
    ``bias`` per channel [m s-2], ``residual_rms`` per channel [m s-2] and the window
    (``start``, ``stop``: sample indices, ``stop`` exclusive)."""

    name: str
    position_offset: Estimate | None
    speed_factor: Estimate | None
    initial_state: np.ndarray
    bias: dict
    residual_rms: dict
    start: int
    stop: int


@dataclass(frozen=True, eq=False)
class CalibrationResult:
    """Result of :func:`calibrate`.

    ``properties``: the vehicle-file properties of the calibrated vehicle (fixed ones
    as given, fitted ones estimated); ``estimates``: every fitted property by name
    (``"tyre_stiffness"``, or ``"tyre_stiffness[1]"`` per axle of a half car);
    ``passes``: one :class:`PassFit` each; ``cost`` (half the sum of squared weighted
    residuals), ``evaluations``, ``status`` and ``message`` of the final
    :func:`scipy.optimize.least_squares` run; ``correlation`` of the fitted
    properties (in ``estimates`` order).
    """

    model: str
    properties: dict
    estimates: dict
    passes: tuple
    cost: float
    evaluations: int
    status: int
    message: str
    correlation: np.ndarray = field(repr=False)

    def vehicle(self):
        """The calibrated vehicle (:func:`vehicle_document`'s model)."""
        from bdpd.vehicle import vehicle_from_dict

        return vehicle_from_dict(self.vehicle_document())

    @property
    def tyre_damping_dropped(self) -> bool:
        """Whether a quarter car's fitted tyre damping is left out of the vehicle
        file: it is not significantly different from 0 (within
        :data:`SIGNIFICANCE` standard errors), so the car is written as a
        ``quarter_car`` (which has none) rather than a ``linear`` vehicle."""
        est = self.estimates.get("tyre_damping")
        return (
            self.model == "quarter_car"
            and est is not None
            and est.value > 0
            and est.value <= SIGNIFICANCE * est.standard_error
        )

    def vehicle_document(self) -> dict:
        """The vehicle file of the calibrated vehicle (see :func:`vehicle_document`;
        a quarter car's insignificant tyre damping is left out,
        :attr:`tyre_damping_dropped`)."""
        props = dict(self.properties)
        if self.tyre_damping_dropped:
            props["tyre_damping"] = 0.0
        return vehicle_document(self.model, props)

    def describe(self) -> dict:
        """JSON-serialisable summary: estimates with standard errors, per-pass fits."""

        def est(e):
            if e is None:
                return None
            return {
                "value": e.value,
                "standard_error": e.standard_error,
                "at_bound": e.at_bound,
            }

        return {
            "model": self.model,
            "estimates": {k: est(v) for k, v in self.estimates.items()},
            "passes": [
                {
                    "name": p.name,
                    "position_offset_m": est(p.position_offset),
                    "speed_factor": est(p.speed_factor),
                    "bias_mps2": p.bias,
                    "residual_rms_mps2": p.residual_rms,
                    "samples": p.stop - p.start,
                }
                for p in self.passes
            ],
            "cost": self.cost,
            "evaluations": self.evaluations,
            "status": self.status,
            "message": self.message,
        }


# -- the model ------------------------------------------------------------------------


def linear_vehicle(model: str, properties: Mapping) -> LinearVehicle:
    """The :class:`LinearVehicle` of a quarter or half car with these properties.

    The quarter car takes an optional ``tyre_damping`` (N s m-1, default 0; the
    :class:`~bdpd.vehicle.QuarterCar` itself has none): its matrices are those of
    ``QuarterCar.linear()`` with that tyre damping.
    """
    if model == "quarter_car":
        props = dict(properties)
        ct = _checks.non_negative("tyre_damping", props.pop("tyre_damping", 0.0))
        car = QuarterCar(**props)
        lin = car.linear()
        if ct == 0:
            return lin
        t = lin.tyre_map
        return LinearVehicle(
            mass=lin.mass,
            damping=lin.damping,
            stiffness=lin.stiffness,
            tyre_map=t,
            tyre_stiffness=lin.tyre_stiffness,
            tyre_damping=[ct],
            axle_spacing=lin.axle_spacing,
            dof_names=lin.dof_names,
            sensors=standard_sensors(t, np.array([[1.0, 0.0]])),
            model="linear",
        )
    if model == "half_car":
        return HalfCar(**properties).linear()
    raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")


def vehicle_document(model: str, properties: Mapping) -> dict:
    """The vehicle-file mapping (:func:`bdpd.vehicle.load_vehicle`) of a calibrated car.

    A quarter car without tyre damping is written as ``model: quarter_car``; with
    tyre damping > 0 (which the ``quarter_car`` file cannot hold) as ``model: linear``
    by its matrices (the same car, sensors ``axle1`` and ``body_above_axle1``). A half
    car is a ``half_car`` file.
    """
    props = {k: _plain(v) for k, v in properties.items()}
    if model == "half_car":
        return {"model": "half_car", **{k: props[k] for k in HALF_CAR_KEYS}}
    ct = props.pop("tyre_damping", 0.0)
    if ct == 0:
        return {"model": "quarter_car", **props}
    mb, ms = props["body_mass"], props["axle_mass"]
    kb, cb, kt = (
        props["suspension_stiffness"],
        props["suspension_damping"],
        props["tyre_stiffness"],
    )
    return {
        "model": "linear",
        "dof_names": ["body", "axle"],
        "mass": [[mb, 0.0], [0.0, ms]],
        "damping": [[cb, -cb], [-cb, cb]],
        "stiffness": [[kb, -kb], [-kb, kb]],
        "tyre_map": [[0.0, 1.0]],
        "tyre_stiffness": [kt],
        "tyre_damping": [ct],
        "axle_spacing": [0.0],
        "sensors": {"axle1": [0.0, 1.0], "body_above_axle1": [1.0, 0.0]},
    }


def _plain(v):
    if isinstance(v, list | tuple | np.ndarray):
        return [float(x) for x in v]
    return float(v)


def channels(model: str, axles: int) -> tuple[tuple[str, str], ...]:
    """(record column, vehicle sensor) pairs the fit compares, in order."""
    if model == "quarter_car":
        return (
            ("body_acceleration", "body_above_axle1"),
            ("axle_acceleration", "axle1"),
        )
    return tuple(
        pair
        for k in range(1, axles + 1)
        for pair in (
            (f"body_acceleration_{k}", f"body_above_axle{k}"),
            (f"axle_acceleration_{k}", f"axle{k}"),
        )
    )


# -- parameters ----------------------------------------------------------------------


def _slots(model: str, properties: Mapping, free: Sequence[str]) -> list:
    """(property, index or None) of every free scalar, in FITTABLE order."""
    out = []
    for name in FITTABLE[model]:
        if name not in free:
            continue
        value = properties[name]
        if isinstance(value, list | tuple | np.ndarray):
            out += [(name, i) for i in range(len(value))]
        else:
            out.append((name, None))
    return out


def _label(slot) -> str:
    name, i = slot
    return name if i is None else f"{name}[{i}]"


def _get(props, slot) -> float:
    name, i = slot
    return float(props[name] if i is None else props[name][i])


def _set(props: dict, slot, value: float) -> None:
    name, i = slot
    if i is None:
        props[name] = float(value)
    else:
        vals = list(props[name])
        vals[i] = float(value)
        props[name] = vals


def _scale(model: str, props: Mapping, slot) -> float:
    """Typical magnitude of a free property (the unit of its fitted variable)."""
    value = abs(_get(props, slot))
    name, i = slot
    if name not in _DAMPING:
        return value
    # damping: a tenth of the critical damping of the spring it acts with
    j = 0 if i is None else i
    spring = (
        "suspension_stiffness" if name == "suspension_damping" else "tyre_stiffness"
    )
    k = props[spring] if i is None else props[spring][j]
    m = props["axle_mass"] if model == "quarter_car" else props["axle_mass"][j]
    return max(value, 0.2 * np.sqrt(float(k) * float(m)))


def check_free(model: str, free: Sequence[str]) -> tuple[str, ...]:
    """Validated names of the free properties (ValueError naming ``free``)."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    if isinstance(free, str) or not isinstance(free, Sequence):
        raise ValueError(f"free must be a list of property names, got {free!r}")
    free = tuple(free)
    unknown = [f for f in free if f not in FITTABLE[model]]
    if unknown:
        raise ValueError(
            f"free: unknown or not fittable {', '.join(map(repr, unknown))}; allowed "
            f"for {model}: {', '.join(FITTABLE[model])}"
        )
    if len(set(free)) != len(free):
        raise ValueError(f"free: a property is listed twice: {list(free)}")
    if not free:
        raise ValueError("free: nothing to fit (an empty list)")
    masses = MASSES[model]
    if all(m in free for m in masses):
        raise ValueError(
            f"free: every mass is free ({', '.join(masses)}): scaling every mass, "
            "damping and stiffness by one factor leaves the response to a known "
            "profile unchanged, so they cannot all be identified; keep at least one "
            "at its weighed value"
        )
    return free


# -- forward model --------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class _System:
    """The vehicle on rigid ground: full M, C, K, tyre map, tyre stiffness and
    damping, and the rows of the fitted sensors (in :func:`channels` order)."""

    m: np.ndarray
    c: np.ndarray
    k: np.ndarray
    tyre_map: np.ndarray
    kt: np.ndarray
    ct: np.ndarray
    rows: np.ndarray


def _system(model: str, props: Mapping) -> _System:
    """The :class:`_System` of ``linear_vehicle(model, props)``, built directly for
    the quarter car (the fit builds one at every evaluation)."""
    if model == "quarter_car":
        mb, ms = props["body_mass"], props["axle_mass"]
        kb, cb = props["suspension_stiffness"], props["suspension_damping"]
        kt, ct = props["tyre_stiffness"], props["tyre_damping"]
        return _System(
            m=np.diag([mb, ms]),
            c=np.array([[cb, -cb], [-cb, cb + ct]]),
            k=np.array([[kb, -kb], [-kb, kb + kt]]),
            tyre_map=np.array([[0.0, 1.0]]),
            kt=np.array([kt]),
            ct=np.array([ct]),
            rows=np.eye(2),
        )
    lin = linear_vehicle(model, props)
    m, c, k = lin.full_matrices()
    names = [sensor for _, sensor in channels(model, lin.axles)]
    return _System(
        m=m,
        c=c,
        k=k,
        tyre_map=lin.tyre_map,
        kt=lin.tyre_stiffness,
        ct=lin.tyre_damping,
        rows=np.array([lin.sensors[nm] for nm in names]),
    )


@dataclass(frozen=True, eq=False)
class _Pass:
    """A pass prepared for the fit: the window's data."""

    name: str
    dt: float
    position: np.ndarray  # nominal first-axle position in the window
    rate: np.ndarray  # d position / dt in the window
    measured: np.ndarray  # (n, channels)
    start: int
    stop: int


def _free_responses(integ: LTIIntegrator, sys_: _System, steps: int):
    """A basis of the free (unloaded) responses: sensor accelerations (steps, ch, 2n)
    and the state at the first sample of each (2n, 2n: columns).

    The free Newmark recurrence is ``s[k] = A^k s[0]`` with ``A = V diag(lam) V^-1``
    the step matrix, so its responses span ``Re, Im (V_j lam_j^k)`` (one of each
    complex-conjugate pair, both parts; a real eigenvalue gives one column).
    """
    n = sys_.m.shape[0]
    lam, vec = integ.lam, integ.vec
    picks = []
    for j in range(lam.size):
        if abs(lam[j].imag) <= 1e-12 * abs(lam[j]):
            picks.append((j, "real"))
        elif lam[j].imag > 0:
            picks += [(j, "real"), (j, "imag")]
    if len(picks) != 2 * n:  # pragma: no cover - a defective step matrix
        raise CalibrationError("the vehicle's Newmark step matrix is defective")
    k = np.arange(steps)
    # sensor rows of the acceleration a = -M^-1 (C v + K u) of each eigenvector
    g = sys_.rows @ (
        -(integ.minv @ sys_.c) @ vec[n:] - (integ.minv @ sys_.k) @ vec[:n]
    )  # (ch, 2n) complex
    out = np.empty((steps, sys_.rows.shape[0], 2 * n))
    first = np.empty((2 * n, 2 * n))
    for col, (j, part) in enumerate(picks):
        z = np.exp(np.log(lam[j]) * k)
        resp = g[:, j][None, :] * z[:, None]
        out[:, :, col] = resp.real if part == "real" else resp.imag
        first[:, col] = vec[:, j].real if part == "real" else vec[:, j].imag
    return out, first


def _forward_basis(sys_: _System, p, pass_: _Pass, profile):
    """Sensor accelerations from rest (n, ch) and the basis of the linear unknowns.

    Returns ``(forced, basis)``: the response to the profile from zero state, and
    ``basis`` (n, ch, 2 dofs + ch): the responses to unit initial displacements and
    velocities, then unit biases of each channel.
    """
    offset, factor, centre, spacing = p
    s = centre + offset + factor * (pass_.position - centre)
    x = s[:, None] - spacing[None, :]
    r = profile.elevation(x.ravel()).reshape(x.shape)
    rd = path.road_rate(profile, x, (factor * pass_.rate)[:, None])
    integ = LTIIntegrator(sys_.m, sys_.c, sys_.k, pass_.dt)
    n = sys_.m.shape[0]
    rows = sys_.rows
    f = (sys_.kt * r + sys_.ct * rd) @ sys_.tyre_map
    zero = np.zeros(n)
    _, _, a = integ.response(f, zero, zero)
    forced = a @ rows.T
    steps, ch = forced.shape
    basis = np.zeros((steps, ch, 2 * n + ch))
    free, first = _free_responses(integ, sys_, steps)
    # responses to unit initial displacements and velocities (a basis that does not
    # depend on the eigensolver's ordering and phases of the eigenvectors)
    basis[:, :, : 2 * n] = free @ np.linalg.inv(first)
    for i in range(ch):
        basis[:, i, 2 * n + i] = 1.0
    return forced, basis


class _Problem:
    """The least-squares problem: variables, bounds, weighted residuals."""

    def __init__(
        self,
        model,
        properties,
        slots,
        passes,
        profile,
        *,
        fit_position,
        fit_speed,
        position_tolerance,
        speed_tolerance,
    ):
        self.model = model
        self.base = dict(properties)
        self.slots = slots
        self.passes = passes
        self.profile = profile
        self.fit_position = fit_position
        self.fit_speed = fit_speed
        self.position_tolerance = position_tolerance
        self.speed_tolerance = speed_tolerance
        self.centre = 0.5 * (profile.x[0] + profile.x[-1])
        lin = linear_vehicle(model, properties)
        self.spacing = lin.axle_spacing
        names = channels(model, lin.axles)
        self.channel_names = tuple(c for c, _ in names)
        self.sensor_names = tuple(s for _, s in names)
        self.scales = np.array([_scale(model, properties, s) for s in slots])
        self.sigma = [np.sqrt(np.mean(p.measured**2, axis=0)) for p in passes]
        # variables: properties / scale, then per pass offset / 0.01 m, (factor-1)/0.01
        x0, lo, hi = [], [], []
        for slot, sc in zip(slots, self.scales, strict=True):
            x0.append(_get(properties, slot) / sc)
            lo.append(0.0 if slot[0] in _DAMPING else 1e-3 * x0[-1])
            hi.append(np.inf)
        for _ in passes:
            if fit_position:
                x0.append(0.0)
                lo.append(-position_tolerance / 0.01)
                hi.append(position_tolerance / 0.01)
            if fit_speed:
                x0.append(0.0)
                lo.append(-speed_tolerance / 0.01)
                hi.append(speed_tolerance / 0.01)
        self.x0 = np.array(x0)
        self.lower = np.array(lo)
        self.upper = np.array(hi)

    # -- unpacking
    def properties(self, x) -> dict:
        props = dict(self.base)
        for slot, v, sc in zip(self.slots, x, self.scales, strict=False):
            _set(props, slot, v * sc)
        return props

    def registration(self, x, i) -> tuple[float, float]:
        j = len(self.slots) + i * (int(self.fit_position) + int(self.fit_speed))
        offset = factor = None
        if self.fit_position:
            offset = 0.01 * x[j]
            j += 1
        if self.fit_speed:
            factor = 1.0 + 0.01 * x[j]
        return (0.0 if offset is None else offset), (1.0 if factor is None else factor)

    def system(self, x) -> _System:
        return _system(self.model, self.properties(x))

    def _pass_model(self, sys_, x, i):
        offset, factor = self.registration(x, i)
        return _forward_basis(
            sys_,
            (offset, factor, self.centre, self.spacing),
            self.passes[i],
            self.profile,
        )

    def linear_solution(self, x):
        """Per pass: (weighted residual, linear unknowns) with the unknowns optimal."""
        sys_ = self.system(x)
        out = []
        for i, pass_ in enumerate(self.passes):
            forced, basis = self._pass_model(sys_, x, i)
            w = 1.0 / self.sigma[i]
            b = ((pass_.measured - forced) * w).ravel()
            a = (basis * w[None, :, None]).reshape(b.size, -1)
            coef = _least_squares(a, b)
            out.append((b - a @ coef, coef))
        return out

    def residual(self, x) -> np.ndarray:
        return np.concatenate([r for r, _ in self.linear_solution(x)])

    def full_residual(self, x, coefs) -> np.ndarray:
        """Weighted residual with the linear unknowns fixed at ``coefs``."""
        sys_ = self.system(x)
        out = []
        for i, pass_ in enumerate(self.passes):
            forced, basis = self._pass_model(sys_, x, i)
            model = forced + basis @ coefs[i]
            out.append(((pass_.measured - model) / self.sigma[i]).ravel())
        return np.concatenate(out)


def _least_squares(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """argmin |a c - b| for a tall, thin ``a`` of full column rank: normal equations
    on the column-normalised matrix and one step of iterative refinement (much faster
    than an orthogonal factorisation of the tall matrix, and as accurate here)."""
    norm = np.sqrt(np.einsum("ij,ij->j", a, a))
    an = a / norm
    gram = an.T @ an
    try:
        coef = np.linalg.solve(gram, an.T @ b)
        coef += np.linalg.solve(gram, an.T @ (b - an @ coef))
    except np.linalg.LinAlgError:
        raise CalibrationError(
            "the initial state and the accelerometer biases are not determined by "
            "the fitted window (too short a record on the profile?)"
        ) from None
    return coef / norm


def _window(
    position: np.ndarray, profile, spacing, centre, position_tolerance, speed_tolerance
):
    """Sample range [start, stop) where every axle stays on the profile for any
    registration within the tolerances (a 1e-9 relative rounding margin)."""
    lo, hi = profile.x[0], profile.x[-1]
    margin = 1e-9 * (hi - lo)
    d = position - centre
    # first axle at centre + offset + factor d, the last one spacing[-1] behind it
    s_max = (
        centre
        + position_tolerance
        + np.where(d > 0, 1 + speed_tolerance, 1 - speed_tolerance) * d
    )
    s_min = (
        centre
        - position_tolerance
        + np.where(d > 0, 1 - speed_tolerance, 1 + speed_tolerance) * d
    )
    ok = (s_max <= hi - margin) & (s_min - spacing[-1] >= lo + margin)
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return 0, 0
    # the longest contiguous run
    breaks = np.flatnonzero(np.diff(idx) > 1)
    starts = np.concatenate([[0], breaks + 1])
    stops = np.concatenate([breaks + 1, [idx.size]])
    j = int(np.argmax(stops - starts))
    return int(idx[starts[j]]), int(idx[stops[j] - 1]) + 1


def _prepare(pass_: CalibrationPass, names, profile, spacing, centre, ptol, stol):
    where = pass_.name
    t = _checks.finite_array(f"{where}: time", pass_.time)
    _checks.increasing(f"{where}: time", t)
    dt = float((t[-1] - t[0]) / (t.size - 1))
    if np.max(np.abs(np.diff(t) - dt)) > JITTER * dt:
        raise ValueError(
            f"{where}: time is not uniform (steps {np.min(np.diff(t)):.6g} to "
            f"{np.max(np.diff(t)):.6g} s, more than {100 * JITTER:g} % from the mean "
            "step); resample the record to a uniform step"
        )
    pos = _checks.finite_array(f"{where}: position", pass_.position)
    if pos.shape != t.shape:
        raise ValueError(f"{where}: position must have one value per time sample")
    _checks.increasing(f"{where}: position", pos)
    missing = [c for c in names if c not in pass_.accelerations]
    if missing:
        raise ValueError(
            f"{where}: missing channel(s) {', '.join(missing)}; the model needs "
            f"{', '.join(names)}"
        )
    acc = np.column_stack(
        [_checks.finite_array(f"{where}: {c}", pass_.accelerations[c]) for c in names]
    )
    if acc.shape[0] != t.size:
        raise ValueError(f"{where}: every channel needs one value per time sample")
    start, stop = _window(pos, profile, spacing, centre, ptol, stol)
    need = 10 * (2 * len(spacing) + len(names))
    if stop - start < need:
        raise ValueError(
            f"{where}: only {stop - start} samples have every axle on the profile "
            f"[{profile.x[0]:g}, {profile.x[-1]:g}] m (within the position and speed "
            f"tolerances {ptol:g} m, {stol:g}); the record must cover the profile "
            "(check profile_start)"
        )
    return _Pass(
        name=where,
        dt=dt,
        position=pos[start:stop],
        rate=np.gradient(pos, dt)[start:stop],
        measured=acc[start:stop],
        start=start,
        stop=stop,
    )


def calibrate(
    passes: Sequence[CalibrationPass],
    profile: SampledProfile,
    properties: Mapping,
    *,
    model: str = "quarter_car",
    free: Sequence[str] = DEFAULT_FREE,
    fit_position: bool = True,
    fit_speed: bool = True,
    position_tolerance: float = POSITION_TOLERANCE,
    speed_tolerance: float = SPEED_TOLERANCE,
    max_evaluations: int = MAX_EVALUATIONS,
) -> CalibrationResult:
    """Fit a vehicle's suspension and tyre properties to passes over a known profile.

    Parameters
    ----------
    passes : sequence of CalibrationPass
        The recorded passes (any number >= 1, any sampling; fitted jointly: one
        vehicle, each pass its own registration, initial state and biases).
    profile : SampledProfile
        The known profile, elevation [m] against x [m] (the pass positions' axis).
    properties : mapping
        The vehicle-file properties of ``model``: the masses (from weighing: the
        total and the declared split), the geometry (half car) and the initial
        guesses of the free properties. The quarter car takes ``tyre_damping``
        (default 0).
    model : {"quarter_car", "half_car"}
    free : sequence of str
        Properties to fit (:data:`FITTABLE`; a per-axle property frees every axle's
        value). Default: every stiffness and damping. Not every mass together
        (:data:`MASSES`).
    fit_position, fit_speed : bool
        Fit each pass's ``position_offset`` / ``speed_factor`` (else the nominal
        position is taken as registered).
    position_tolerance : float
        Largest |position_offset| [m] searched (default 0.5).
    speed_tolerance : float
        Largest |speed_factor - 1| searched (default 0.02).
    max_evaluations : int
        Limit of residual evaluations of each of the two fits (default 400).

    Returns
    -------
    CalibrationResult

    Raises
    ------
    ValueError
        Bad input, naming the argument, the pass and the channel; every mass free.
    CalibrationError
        The fit did not converge within ``max_evaluations``, a registration reached
        its tolerance, or the data do not identify the free properties (a singular
        Jacobian).
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    free = check_free(model, free)
    props = dict(properties)
    if model == "quarter_car":
        props.setdefault("tyre_damping", 0.0)
    lin = linear_vehicle(model, props)  # validates the properties
    if model == "half_car":
        props = HalfCar(**props).describe_properties()
    ptol = _checks.positive("position_tolerance", position_tolerance)
    stol = _checks.in_range("speed_tolerance", speed_tolerance, 0.0, 0.5)
    if stol == 0:
        raise ValueError("speed_tolerance must be > 0")
    max_evaluations = _checks.positive_int("max_evaluations", max_evaluations)
    if not isinstance(profile, SampledProfile):
        raise ValueError(
            f"profile must be a SampledProfile, got {type(profile).__name__}"
        )
    if isinstance(passes, CalibrationPass) or not passes:
        raise ValueError("passes must be a non-empty list of CalibrationPass")
    names = tuple(c for c, _ in channels(model, lin.axles))
    centre = 0.5 * (profile.x[0] + profile.x[-1])
    # the window keeps every axle on the profile for any registration searched
    prepared = [
        _prepare(
            p,
            names,
            profile,
            lin.axle_spacing,
            centre,
            ptol if fit_position else 0.0,
            stol if fit_speed else 0.0,
        )
        for p in passes
    ]
    problem = _Problem(
        model,
        props,
        _slots(model, props, free),
        prepared,
        profile,
        fit_position=bool(fit_position),
        fit_speed=bool(fit_speed),
        position_tolerance=ptol,
        speed_tolerance=stol,
    )
    x0 = problem.x0.copy()
    if fit_position:
        x0 = _scan_offsets(problem, x0)
    fit = None
    for _ in range(2):  # weights from the measured rms, then from the residuals
        fit = scipy.optimize.least_squares(
            problem.residual,
            x0,
            bounds=(problem.lower, problem.upper),
            method="trf",
            x_scale="jac",
            # lsmr: no dense SVD of the tall Jacobian at every step (slow on busy
            # multi-threaded BLAS); SciPy's lsmr path fails for one variable
            tr_solver="lsmr" if x0.size > 1 else "exact",
            max_nfev=max_evaluations,
            xtol=1e-10,
            ftol=1e-10,
        )
        if fit.status <= 0:
            raise CalibrationError(
                f"the calibration did not converge within {max_evaluations} "
                f"evaluations (max_evaluations): {fit.message}"
            )
        x0 = fit.x
        sols = problem.linear_solution(fit.x)
        # new noise levels: the rms of each channel's (unweighted) residual
        problem.sigma = [
            np.maximum(
                sigma * np.sqrt(np.mean(r.reshape(p.measured.shape) ** 2, axis=0)),
                1e-12 * np.sqrt(np.mean(p.measured**2, axis=0)),
            )
            for (r, _), p, sigma in zip(
                sols, problem.passes, problem.sigma, strict=True
            )
        ]
    return _result(problem, fit)


def _scan_offsets(problem: _Problem, x0: np.ndarray) -> np.ndarray:
    """Start each pass's offset at the best of a scan over its tolerance (1 cm step,
    other variables at their initial values)."""
    per = int(problem.fit_position) + int(problem.fit_speed)
    n = len(problem.slots)
    grid = np.arange(
        -problem.position_tolerance, problem.position_tolerance + 1e-12, 0.01
    )
    x = x0.copy()
    for i in range(len(problem.passes)):
        costs = []
        for d in grid:
            x[n + i * per] = d / 0.01
            r = problem.linear_solution(x)[i][0]
            costs.append(float(r @ r))
        x[n + i * per] = grid[int(np.argmin(costs))] / 0.01
    return x


def _result(problem: _Problem, fit) -> CalibrationResult:
    x = fit.x
    sols = problem.linear_solution(x)
    coefs = [c for _, c in sols]
    r0 = np.concatenate([r for r, _ in sols])
    # Jacobian of the weighted residual w.r.t. every fitted quantity
    cols = []
    for j in range(x.size):
        h = 1e-6 * max(1.0, abs(x[j]))
        # central difference, one-sided within the bounds (a damping at 0)
        lo = max(x[j] - h, problem.lower[j])
        hi = min(x[j] + h, problem.upper[j])
        xp, xm = x.copy(), x.copy()
        xp[j], xm[j] = hi, lo
        cols.append(
            (problem.full_residual(xp, coefs) - problem.full_residual(xm, coefs))
            / (hi - lo)
        )
    blocks = []
    for i, p in enumerate(problem.passes):
        _, basis = problem._pass_model(problem.system(x), x, i)
        w = 1.0 / problem.sigma[i]
        blocks.append(-(basis * w[None, :, None]).reshape(p.measured.size, -1))
    lin_cols = np.zeros((r0.size, sum(b.shape[1] for b in blocks)))
    row = col = 0
    for b in blocks:
        lin_cols[row : row + b.shape[0], col : col + b.shape[1]] = b
        row += b.shape[0]
        col += b.shape[1]
    jac = np.column_stack([*cols, lin_cols])
    dof = r0.size - jac.shape[1]
    s2 = float(r0 @ r0) / dof
    norm = np.sqrt(np.sum(jac * jac, axis=0))
    if np.any(norm == 0):
        bad = int(np.flatnonzero(norm == 0)[0])
        raise CalibrationError(
            f"the data do not identify {_variable_name(problem, bad)}: the residual "
            "does not depend on it"
        )
    jn = jac / norm
    sv = np.linalg.svd(jn, compute_uv=False)
    if sv[-1] < 1e-10 * sv[0]:
        raise CalibrationError(
            "the data do not identify the free properties (singular Jacobian, "
            f"condition number {sv[0] / max(sv[-1], 1e-300):.3g}); fix more of them"
        )
    cov = np.linalg.inv(jn.T @ jn) / np.outer(norm, norm) * s2
    se = np.sqrt(np.diag(cov))
    tol = 1e-6
    lo, hi = problem.lower, problem.upper
    at_lower = np.isfinite(lo) & (x <= lo + tol * np.maximum(1.0, np.abs(lo)))
    finite_hi = np.where(np.isfinite(hi), hi, 0.0)
    at_upper = np.isfinite(hi) & (x >= finite_hi - tol * np.maximum(1.0, finite_hi))
    n = len(problem.slots)
    props = problem.properties(x)
    estimates = {
        _label(slot): Estimate(
            value=_get(props, slot),
            standard_error=float(se[j] * problem.scales[j]),
            at_bound=bool(at_lower[j] or at_upper[j]),
        )
        for j, slot in enumerate(problem.slots)
    }
    per = int(problem.fit_position) + int(problem.fit_speed)
    for j in range(n, x.size):
        if at_lower[j] or at_upper[j]:
            i, k = divmod(j - n, per)
            what = (
                ("position_offset", "position_tolerance")
                if problem.fit_position and k == 0
                else ("speed_factor", "speed_tolerance")
            )
            raise CalibrationError(
                f"{problem.passes[i].name}: {what[0]} reached its bound "
                f"({what[1]}): the profile's registration is off by more than the "
                "tolerance, or the fit found a wrong alignment"
            )
    corr = cov[:n, :n] / np.outer(se[:n], se[:n])
    pass_fits = []
    for i, p in enumerate(problem.passes):
        offset, factor = problem.registration(x, i)
        j = n + i * per
        pos_est = speed_est = None
        if problem.fit_position:
            pos_est = Estimate(offset, float(0.01 * se[j]))
            j += 1
        if problem.fit_speed:
            speed_est = Estimate(factor, float(0.01 * se[j]))
        c = coefs[i]
        ch = len(problem.channel_names)
        resid = sols[i][0].reshape(p.measured.shape) * problem.sigma[i]
        pass_fits.append(
            PassFit(
                name=p.name,
                position_offset=pos_est,
                speed_factor=speed_est,
                initial_state=c[:-ch].copy(),
                bias={
                    nm: float(b)
                    for nm, b in zip(problem.channel_names, c[-ch:], strict=True)
                },
                residual_rms={
                    nm: float(v)
                    for nm, v in zip(
                        problem.channel_names,
                        np.sqrt(np.mean(resid**2, axis=0)),
                        strict=True,
                    )
                },
                start=p.start,
                stop=p.stop,
            )
        )
    return CalibrationResult(
        model=problem.model,
        properties={k: _plain(v) for k, v in props.items()},
        estimates=estimates,
        passes=tuple(pass_fits),
        cost=float(fit.cost),
        evaluations=int(fit.nfev),
        status=int(fit.status),
        message=str(fit.message),
        correlation=corr,
    )


def _variable_name(problem: _Problem, j: int) -> str:
    n = len(problem.slots)
    if j < n:
        return _label(problem.slots[j])
    return f"fitted quantity {j}"


__all__ = [
    "DEFAULT_FREE",
    "SIGNIFICANCE",
    "FITTABLE",
    "MASSES",
    "MODELS",
    "CalibrationError",
    "CalibrationPass",
    "CalibrationResult",
    "Estimate",
    "PassFit",
    "calibrate",
    "channels",
    "check_free",
    "linear_vehicle",
    "vehicle_document",
]
