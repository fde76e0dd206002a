"""Vehicle-bridge interaction with several axles: any linear vehicle over the bridge.

The run (paper §5, generalised): the first axle starts ``approach`` metres before the
bridge, every other axle ``axle_spacing[k]`` metres behind it (so on the approach road,
even with no approach); the vehicle starts in static equilibrium on the road under its
axles with zero velocity, drives at constant ``speed`` (or accelerates:
:mod:`bdpd.vbi.kinematics`), and the run ends when the **last** axle leaves the bridge
(or is ``exit`` metres past it). Off the bridge a tyre rides the rigid road; on it, its
contact point follows ``p_k = r(x_k) + w_b(x_k)``. The tyre force on the road or
bridge (positive up, so -P_k at rest) is, as in VBI-2D,

    F_k = -P_k + kt_k (z_k - p_k) + ct_k (z'_k - p'_k),
    p'_k = r'(x_k) v + dw/dt(x_k) + v dw/dx(x_k)

with ``z = T u`` the tops of the tyres: tyre damping acts on the relative velocity
including the convective term ``v dw/dx`` under the moving wheel.

The bridge is the modal model of :class:`~bdpd.modal.ModalBridge` (all modes: the FE
model itself), each mode integrated by the same Newmark average-acceleration scheme as
the vehicle, driven by the modal forces ``Q = sum_k phi(x_k) F_k`` of every axle on it.
Each axle's force therefore moves the bridge under every axle. Truncated modes add
their static flexibility between every pair of axles (modal acceleration method; its
rate is left out of the convective term).

Solvers (both the Newmark solution of the same equations):

``coupled``
    Vehicle and bridge as one system at every step (VBI-2D's "Coupled"): the step's
    contact forces solve an (axles x axles) system whose matrix, like the whole step
    map, depends only on the positions and is formed for all steps at once before the
    (short) Python loop over the steps on the bridge.
``iterative``
    The paper's scheme (§3): whole histories of vehicle response, contact forces and
    bridge response (the modal convolution, by FFT), until ``max |w_new - w_old| <=
    tol max |w_new|`` over all axles; a final vehicle solve on the last ``w``.

Memory: the crossing stores, per sample on the bridge, the mode shapes and slopes at
every axle (``2 x axles x modes`` numbers) and two (axles x axles) influence matrices
-- not a dense influence matrix over (steps x axles)^2. The axles need not be on a
common time grid and the positions need not be linear in time: everything is
evaluated at the positions ``x[n, k]`` and speeds ``velocity[n]`` the crossing holds,
so a variable-speed crossing is only another pair of those arrays
(:func:`axle_crossing` builds them from :func:`bdpd.vbi.kinematics.pass_kinematics`).
"""

import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.signal
import scipy.sparse

from bdpd import _checks
from bdpd.modal import ModalBridge
from bdpd.newmark import integrator
from bdpd.vbi import path
from bdpd.vbi.axle_solvers import (
    _contact_force,
    _coupled,
    _iterative,
    _tyre_load,
    _under,
)
from bdpd.vbi.kinematics import SpeedProfile, check_motion, pass_kinematics
from bdpd.vbi.single import (
    APPROACH,
    DT,
    SOLVERS,
    SPEED,
    TOLERANCE,
    Crossing,
    _describe_road,
    _motion_description,
)
from bdpd.vehicle.linear import LinearVehicle, as_linear, check_axle_spacing


@dataclass(frozen=True)
class VehicleState:
    """State of a vehicle at one sample: DOF ``displacement`` [m, rad] and
    ``velocity`` (n,), and ``contact_rate`` p' under each tyre (N,) [m s-1] (needed by
    the inversion only where tyre damping is non-zero)."""

    displacement: np.ndarray
    velocity: np.ndarray
    contact_rate: np.ndarray


@dataclass(frozen=True, eq=False)
class AxleCrossing:
    """Kinematics of a multi-axle pass and the bridge along it (:func:`axle_crossing`).

    Arrays: ``time`` (N,), ``x`` (N, axles) positions from the bridge start,
    ``velocity`` (N,); and for the samples ``start`` ... N-1 (the window, from the
    first axle's arrival): ``rows`` (nw, 2 axles, modes) = mode shapes at the axles,
    then ``velocity`` times their slopes; ``gu``/``gd`` (nw, axles, axles) the
    displacement / contact-rate under each axle per unit force of each axle at the
    same step; ``residual`` (static flexibility of truncated modes, or None);
    ``probe_rows`` (modes,) and ``probe_residual``. ``speed`` is the speed when the
    first axle reaches the bridge.
    """

    bridge: ModalBridge
    speed: float
    approach: float
    dt: float
    track: float | None
    axle_spacing: np.ndarray = field(repr=False)
    time: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    velocity: np.ndarray = field(repr=False)
    start: int
    rows: np.ndarray = field(repr=False)
    gu: np.ndarray = field(repr=False)
    gd: np.ndarray = field(repr=False)
    residual: np.ndarray | None = field(repr=False)
    probe_x: float
    probe_rows: np.ndarray = field(repr=False)
    probe_residual: np.ndarray | None = field(repr=False)
    step: tuple = field(repr=False)
    impulse: tuple = field(repr=False)
    acceleration: float = 0.0
    exit: float = 0.0
    speed_profile: SpeedProfile | None = None

    @property
    def steps(self) -> int:
        """Number of samples of the pass."""
        return self.time.size

    @property
    def axles(self) -> int:
        """Number of axles (contact points)."""
        return self.axle_spacing.size

    @property
    def shapes(self) -> np.ndarray:
        """Mode shapes at the axles, (nw, axles, modes) (0 off the bridge)."""
        return self.rows[:, : self.axles]

    @property
    def nbytes(self) -> int:
        """Memory held by the crossing's arrays [bytes]."""
        arrays = [self.time, self.x, self.velocity, self.rows, self.gu, self.gd]
        arrays += [a for a in (self.residual, self.probe_residual) if a is not None]
        arrays += list(self.impulse)
        return int(sum(a.nbytes for a in arrays))

    def describe(self) -> dict:
        """JSON-serialisable description (bridge, kinematics; ``acceleration``,
        ``exit`` and ``speed_profile`` only when set)."""
        return {
            "bridge": self.bridge.describe(),
            "speed": self.speed,
            "approach": self.approach,
            "dt": self.dt,
            "track": self.track,
            "probe_x": self.probe_x,
            "axle_spacing": self.axle_spacing.tolist(),
            **_motion_description(self),
        }


def axle_crossing(
    bridge: ModalBridge,
    axle_spacing,
    *,
    speed: float | None = None,
    approach: float = APPROACH,
    dt: float = DT,
    track: float | None = None,
    probe: float | None = None,
    acceleration: float = 0.0,
    exit: float = 0.0,
    speed_profile: SpeedProfile | tuple | None = None,
) -> AxleCrossing:
    """Prepare the passes of a vehicle with axles ``axle_spacing`` over ``bridge``.

    Parameters
    ----------
    bridge : ModalBridge
        The bridge (:func:`bdpd.modal.modal_bridge`).
    axle_spacing : array_like
        Axle positions [m] behind the first (``vehicle.linear().axle_spacing``).
    speed, approach, dt, track, probe
        As :func:`bdpd.vbi.crossing`: speed [m s-1] when the first axle reaches the
        bridge (default :data:`~bdpd.vbi.SPEED`), approach of the first axle [m],
        time step [s], transverse track [m] (plates), probe position [m].
    acceleration, exit, speed_profile
        As :func:`bdpd.vbi.crossing`: uniform acceleration [m s-2] over the whole
        record, run-out [m], or speeds along the road (first axle). Samples ``t_n = n
        dt`` until the last sample with the last axle at most ``exit`` past the
        bridge; braking that stops the vehicle before then raises ValueError.
    """
    spacing = check_axle_spacing(axle_spacing)
    speed, acceleration, exit, profile = check_motion(
        speed,
        default_speed=SPEED,
        acceleration=acceleration,
        exit=exit,
        speed_profile=speed_profile,
    )
    approach = _checks.non_negative("approach", approach)
    dt = _checks.positive("dt", dt)
    time, x1, velocity = pass_kinematics(
        bridge.length,
        speed=speed,
        approach=approach,
        dt=dt,
        acceleration=acceleration,
        exit=exit,
        wheelbase=float(spacing[-1]),
        speed_profile=profile,
    )
    return crossing_along(
        bridge,
        spacing,
        time=time,
        x_first=x1,
        velocity=velocity,
        approach=approach,
        track=track,
        probe=probe,
        speed=speed,
        acceleration=acceleration,
        exit=exit,
        speed_profile=profile,
    )


def crossing_along(
    bridge: ModalBridge,
    axle_spacing: np.ndarray,
    *,
    time: np.ndarray,
    x_first: np.ndarray,
    velocity: np.ndarray,
    approach: float,
    track: float | None = None,
    probe: float | None = None,
    on_bridge: np.ndarray | None = None,
    speed: float | None = None,
    acceleration: float = 0.0,
    exit: float = 0.0,
    speed_profile: SpeedProfile | None = None,
) -> AxleCrossing:
    """An :class:`AxleCrossing` for given kinematics (constant time step ``time[1]``).

    ``x_first`` [m] and ``velocity`` [m s-1] of the first axle at each sample need not
    be linear in time: the hook for variable speed (axle k at ``x_first -
    axle_spacing[k]``). ``speed`` [m s-1] is recorded as the speed at the bridge
    (default ``velocity[0]``); ``acceleration``, ``exit`` and ``speed_profile`` only
    describe how the kinematics were made (provenance).

    ``on_bridge`` (samples x axles, bool), optional, overrides which samples count as
    on the bridge (default: ``0 <= x <= L`` within 1e-9 L). An axle exactly at a
    support is where the rule matters: there ``w = 0`` but the convective term ``v
    dw/dx`` of tyre damping is not, and another program's position round-off may put
    the wheel on either side (VBI-2D's 5-axle run does both).
    """
    spacing = np.asarray(axle_spacing, dtype=float)
    dt = float(time[1] - time[0])
    length = bridge.length
    probe = (
        0.5 * length if probe is None else _checks.in_range("probe", probe, 0, length)
    )
    x = x_first[:, None] - spacing[None, :]
    tol = 1e-9 * length
    on_any = (x >= -tol) & (x <= length + tol)
    if on_bridge is not None:
        on_bridge = np.asarray(on_bridge, dtype=bool)
        if on_bridge.shape != x.shape:
            raise ValueError(
                f"on_bridge must have shape {x.shape}, got {on_bridge.shape}"
            )
        on_any = on_any & on_bridge
    if not on_any.any():
        raise ValueError("dt is too large: no sample with an axle on the bridge")
    start = int(np.argmax(on_any.any(axis=1)))
    if time.size - start < 3:
        raise ValueError("dt is too large for the bridge: fewer than 3 samples on it")
    xw = x[start:].ravel()
    na, nw = spacing.size, time.size - start
    mask = scipy.sparse.diags(on_any[start:].ravel().astype(float))
    n_rows = (mask @ bridge.fe.interpolation(xw, track)).tocsr()
    shapes = np.asarray(n_rows @ bridge.shapes).reshape(nw, na, -1)
    slopes = np.asarray(mask @ path.slope_rows(bridge.fe, xw, track) @ bridge.shapes)
    slopes = slopes.reshape(nw, na, -1) * velocity[start:, None, None]
    rows = np.concatenate([shapes, slopes], axis=1)
    n_probe = bridge.fe.interpolation(np.array([probe]), track)
    probe_rows = np.asarray(n_probe @ bridge.shapes)[0]
    w, h0 = path.modal_step(bridge.omega, bridge.zeta, dt)
    gu = (shapes * h0[0]) @ shapes.transpose(0, 2, 1)
    gd = (shapes * h0[1] + slopes * h0[0]) @ shapes.transpose(0, 2, 1)
    residual = probe_residual = None
    if bridge.truncated:
        residual, probe_residual = path.residual_flexibility(
            bridge, n_rows, n_probe, na
        )
        gu = gu + residual
    for a in (time, x, velocity, rows, gu, gd):
        a.flags.writeable = False
    return AxleCrossing(
        bridge=bridge,
        speed=float(velocity[0]) if speed is None else float(speed),
        approach=float(approach),
        dt=dt,
        track=track,
        axle_spacing=spacing,
        time=time,
        x=x,
        velocity=velocity,
        start=start,
        rows=rows,
        gu=gu,
        gd=gd,
        residual=residual,
        probe_x=float(probe),
        probe_rows=probe_rows,
        probe_residual=probe_residual,
        step=(w, h0),
        impulse=path.impulse_responses(bridge.omega, bridge.zeta, dt, nw),
        acceleration=float(acceleration),
        exit=float(exit),
        speed_profile=speed_profile,
    )


@dataclass(frozen=True, eq=False)
class AxlePassResult:
    """Time histories of a multi-axle pass (SI, positive up; N samples, n DOFs).

    ``displacement``/``velocity``/``acceleration`` (N, n) of the vehicle DOFs (in
    ``vehicle.dof_names`` order); per axle (N, axles): ``x``, ``road_profile`` r,
    ``bridge_displacement`` w_b (0 off the bridge), ``bridge_rate`` dw/dt + v dw/dx
    under the axle, ``contact_force`` F (-P at rest), ``contact_lost`` (tension);
    ``probe_displacement`` (N,); ``speed`` (N,) the vehicle's speed [m s-1].
    """

    time: np.ndarray
    x: np.ndarray
    road_profile: np.ndarray
    road_rate: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    bridge_displacement: np.ndarray
    bridge_rate: np.ndarray
    contact_force: np.ndarray
    probe_displacement: np.ndarray
    contact_lost: np.ndarray
    iterations: int
    solver: str
    vehicle: object
    inputs: dict
    speed: np.ndarray | None = None

    @property
    def linear(self) -> LinearVehicle:
        """The vehicle's linear model."""
        return as_linear(self.vehicle)

    @property
    def apparent_profile_truth(self) -> np.ndarray:
        """r + w_b under each axle (N, axles): what the apparent profiles estimate."""
        return self.road_profile + self.bridge_displacement

    @property
    def initial_state(self) -> VehicleState:
        """The state at the first sample (for the inversion's true initial state)."""
        return VehicleState(
            displacement=self.displacement[0].copy(),
            velocity=self.velocity[0].copy(),
            contact_rate=self.road_rate[0] + self.bridge_rate[0],
        )

    def sensor_accelerations(self) -> dict[str, np.ndarray]:
        """Noise-free readings of every sensor of the vehicle [m s-2], by name."""
        return {
            name: self.acceleration @ row for name, row in self.linear.sensors.items()
        }


def rigid_road_pass(
    vehicle, road, *, x_first: np.ndarray, dt: float, speed: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The vehicle on the rigid road only: u, v, a (N, n) and contact forces (N, N_ax).

    ``x_first`` [m]: the first axle's positions at the samples (``dt`` apart); the
    vehicle starts in static equilibrium on the road at rest.
    """
    lin = as_linear(vehicle)
    x = np.asarray(x_first, dtype=float)[:, None] - lin.axle_spacing[None, :]
    r = road.elevation(x.ravel()).reshape(x.shape)
    rd = path.road_rate(road, x, speed)
    m, c, k = lin.full_matrices()
    integ = integrator(m, c, k, dt)
    u, v, a = integ.response(
        _tyre_load(lin, r, rd),
        np.linalg.solve(k, lin.tyre_map.T @ (lin.tyre_stiffness * r[0])),
        np.zeros(lin.dofs),
    )
    return u, v, a, _contact_force(lin, u, v, r, rd)


def simulate_axles(
    cross: AxleCrossing | Crossing,
    vehicle,
    road,
    *,
    solver: str = "coupled",
    tol: float = TOLERANCE,
    max_iterations: int = 100,
) -> AxlePassResult:
    """Simulate one pass of a (multi-axle) ``vehicle`` over ``road`` and the bridge.

    Parameters
    ----------
    cross : AxleCrossing or Crossing
        The bridge and kinematics; a single-contact :class:`~bdpd.vbi.Crossing` is
        turned into the :class:`AxleCrossing` of the vehicle's axles (same bridge,
        speed, approach, time step, track and probe; built anew on every call, so
        build it once with :func:`axle_crossing` for repeated passes).
    vehicle : any vehicle model
        ``QuarterCar``, ``HalfCar``, ``ArticulatedTruck`` or ``LinearVehicle``.
    road : Profile
        ``road.elevation(x)`` [m] along the wheel path, x from the bridge start; must
        cover the last axle's start, ``-(approach + wheelbase)``.
    solver : {"coupled", "iterative"}
        See the module docstring.
    tol, max_iterations
        Of ``iterative``: relative tolerance and iteration limit (then
        :class:`~bdpd.vbi.ConvergenceError`).
    """
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {', '.join(SOLVERS)}, got {solver!r}")
    tol = _checks.positive("tol", tol)
    max_iterations = _checks.positive_int("max_iterations", max_iterations)
    lin = as_linear(vehicle)
    if isinstance(cross, Crossing):
        cross = axle_crossing(
            cross.bridge,
            lin.axle_spacing,
            speed=None if cross.speed_profile is not None else cross.speed,
            approach=cross.approach,
            dt=cross.dt,
            track=cross.track,
            probe=cross.probe_x,
            acceleration=cross.acceleration,
            exit=cross.exit,
            speed_profile=cross.speed_profile,
        )
    if cross.axle_spacing.shape != lin.axle_spacing.shape or not np.allclose(
        cross.axle_spacing, lin.axle_spacing, rtol=0, atol=1e-12
    ):
        raise ValueError(
            f"axle_spacing of the crossing {cross.axle_spacing.tolist()} differs from "
            f"the vehicle's {lin.axle_spacing.tolist()}"
        )
    x = cross.x
    r = _checks.finite_array("road elevation", road.elevation(x.ravel())).reshape(
        x.shape
    )
    damped = bool(np.any(lin.tyre_damping > 0))
    rd = (
        path.road_rate(road, x, cross.velocity[:, None]) if damped else np.zeros_like(r)
    )
    m, c, k = lin.full_matrices()
    integ = integrator(m, c, k, cross.dt)
    u0 = np.linalg.solve(k, lin.tyre_map.T @ (lin.tyre_stiffness * r[0]))
    v0 = np.zeros(lin.dofs)
    if solver == "coupled":
        u, v, a, force, q, qd = _coupled(cross, lin, integ, r, rd, u0, v0, damped)
        w, wr = _under(cross, q, qd, force)
        iterations = 0
    else:
        u, v, a, force, w, wr, q, iterations = _iterative(
            cross, lin, integ, r, rd, u0, v0, tol, max_iterations
        )
    s = cross.start
    probe = np.zeros(cross.steps)
    probe[s:] = q @ cross.probe_rows
    if cross.probe_residual is not None:
        probe[s:] += np.einsum("ni,ni->n", cross.probe_residual, force[s:])
    lost = force > 0
    if lost.any():
        warnings.warn(
            f"tyre contact lost at {int(lost.any(axis=1).sum())} samples (tension in a "
            "tyre): the linear contact model is outside its validity",
            RuntimeWarning,
            stacklevel=2,
        )
    return AxlePassResult(
        time=cross.time,
        x=x,
        road_profile=r,
        road_rate=rd,
        displacement=u,
        velocity=v,
        acceleration=a,
        bridge_displacement=w,
        bridge_rate=wr,
        contact_force=force,
        probe_displacement=probe,
        contact_lost=lost,
        iterations=iterations,
        solver=solver,
        vehicle=vehicle,
        inputs={
            **cross.describe(),
            "vehicle": vehicle.describe(),
            "road": _describe_road(road),
            "solver": solver,
            "tol": tol if solver == "iterative" else None,
        },
        speed=cross.velocity,
    )
