"""Vehicle-bridge interaction, single contact: the quarter car over approach and span.

The run (paper §5): the wheel starts ``approach`` metres before the bridge in static
equilibrium on the road with zero vertical velocity, drives at constant ``speed`` and
the run ends when the wheel leaves the bridge. On the approach the vehicle rides the
rigid road; on the bridge the contact point follows ``p = r + w_b``. Beyond the paper
(:mod:`bdpd.vbi.kinematics`): a uniform ``acceleration`` or a speed profile, and a
run-out of ``exit`` metres of rigid road after the bridge, over which the record goes
on (the bridge then vibrates freely: the probe keeps recording).

Two solvers of the same Newmark-discretised equations (average acceleration for the
vehicle and the bridge):

``iterative``
    The paper's scheme (§3, Fig. 3): start with ``w_b = 0``; solve the vehicle for the
    whole history; contact force (Eq. 6, here ``F = -W + k_s (u_s - r - w_b)``, equal
    to Eq. 6 at every step because the vehicle is in equilibrium); solve the bridge for
    the whole history; new ``w_b`` under the wheel (Eq. 7); repeat until
    ``max |w_new - w_old| <= tol * max |w_new|`` (a stricter form of the paper's 1 %
    test on the maximum displacement). A last vehicle solve on the final ``w_b`` makes
    the reported vehicle response consistent with the reported bridge displacement.
``coupled``
    Vehicle and bridge solved together at each step (exact, no iteration): the
    monolithic Newmark solution, to which ``iterative`` converges.

The bridge enters through its influence matrix ``G`` on the crossing: ``w_b[k] =
sum_i G[k, i] F[i]``, with ``G[k, i] = sum_j phi_j(x_k) h_j[k - i] phi_j(x_i)`` built
from the Newmark impulse response ``h_j`` of every kept mode: with all modes (the
default of :func:`bdpd.modal.modal_bridge`) this is the full FE model; with fewer, the
static response of the modes left out is added on the diagonal (modal acceleration
method, :meth:`bdpd.modal.ModalBridge.residual_flexibility`). ``G`` depends only on the bridge, the speed,
the time step and the track, so a :class:`Crossing` is built once and reused for any
number of passes with other roads or vehicles. Nothing in ``G`` assumes constant
speed: the bridge is time-invariant, so the same sum holds for any wheel positions
``x_k``, and a variable-speed crossing costs what a constant-speed one does.
"""

import json
import warnings
from dataclasses import dataclass, field

import numpy as np

from bdpd import _checks
from bdpd.modal import ModalBridge
from bdpd.newmark import integrator, modal_impulse_response
from bdpd.road import RoadProfile as Profile
from bdpd.vbi.kinematics import SpeedProfile, check_motion, pass_kinematics
from bdpd.vehicle import QuarterCar

SOLVERS = ("coupled", "iterative")

SPEED = 25.0
"""Vehicle speed [m/s] of the paper's passes."""
APPROACH = 100.0
"""Approach road before the bridge [m] (paper: 100 m, the vehicle settles on it)."""
DT = 0.001
"""Time step and sampling interval [s]."""
TOLERANCE = 0.01
"""Relative tolerance of the iterative solver (paper: 1 %)."""


class ConvergenceError(RuntimeError):
    """The iterative VBI solver did not converge within its iteration limit."""


def converged(
    w_new: np.ndarray,
    w: np.ndarray,
    iterations: int,
    *,
    tol: float,
    max_iterations: int,
) -> bool:
    """Whether the iterative scheme has converged: max |w_new - w| <= tol max |w_new|
    (paper §3: 1 %); a ConvergenceError after ``max_iterations`` iterations."""
    change = np.max(np.abs(w_new - w))
    scale = np.max(np.abs(w_new))
    if change <= tol * scale:
        return True
    if iterations >= max_iterations:
        raise ConvergenceError(
            f"iterative VBI did not converge in {max_iterations} iterations "
            f"(last relative change {change / scale:.3g} > tol {tol:g}); "
            "raise max_iterations or use solver='coupled'"
        )
    return False


@dataclass(frozen=True, eq=False)
class Crossing:
    """Kinematics of a pass and the bridge's influence matrices on it.

    Build with :func:`crossing`. Attributes are read-only arrays: ``time``, ``x``
    (wheel positions) and ``velocity`` (speeds) per sample; ``influence`` (nb, nb)
    over the ``nb`` samples on the bridge from ``first_on_bridge``;
    ``probe_influence`` (steps - first_on_bridge, nb), the probe's rows running on
    over the run-out. ``speed`` is the speed at the bridge start.
    """

    bridge: ModalBridge
    speed: float
    approach: float
    dt: float
    track: float | None
    time: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    first_on_bridge: int
    influence: np.ndarray = field(repr=False)
    probe_x: float
    probe_influence: np.ndarray = field(repr=False)
    velocity: np.ndarray | None = field(default=None, repr=False)
    acceleration: float = 0.0
    exit: float = 0.0
    speed_profile: SpeedProfile | None = None

    @property
    def steps(self) -> int:
        """Number of samples of the pass (time steps + 1)."""
        return self.time.size

    @property
    def samples_on_bridge(self) -> int:
        """Number of samples with the wheel on the bridge (``influence`` is square
        in them)."""
        return self.influence.shape[0]

    def describe(self) -> dict:
        """JSON-serialisable description (bridge, kinematics).

        ``acceleration``, ``exit`` and ``speed_profile`` appear only when set, so a
        constant-speed pass is described as before.
        """
        d = {
            "bridge": self.bridge.describe(),
            "speed": self.speed,
            "approach": self.approach,
            "dt": self.dt,
            "track": self.track,
            "probe_x": self.probe_x,
        }
        return {**d, **_motion_description(self)}


def _motion_description(cross) -> dict:
    """The kinematics keys beyond constant speed without run-out (only those set)."""
    d = {}
    if cross.acceleration != 0:
        d["acceleration"] = cross.acceleration
    if cross.speed_profile is not None:
        d["speed_profile"] = cross.speed_profile.describe()
    if cross.exit != 0:
        d["exit"] = cross.exit
    return d


def wheel_positions(
    length: float, *, speed: float, approach: float, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sample times [s] and wheel positions [m from the bridge start] of a pass.

    Samples ``t_k = k dt`` from the start of the approach until the last sample on the
    bridge (``x <= L``).
    """
    steps = int(np.floor((approach + length) / (speed * dt) + 1e-9))
    k = np.arange(steps + 1)
    t = k * dt
    x = -approach + k * (speed * dt)
    return t, x


def crossing(
    bridge: ModalBridge,
    *,
    speed: float | None = None,
    approach: float = APPROACH,
    dt: float = DT,
    track: float | None = None,
    probe: float | None = None,
    acceleration: float = 0.0,
    exit: float = 0.0,
    speed_profile: SpeedProfile | tuple | None = None,
) -> Crossing:
    """Prepare the passes of a vehicle at ``speed`` over ``bridge``.

    Parameters
    ----------
    bridge : ModalBridge
        Bridge in modal coordinates (:func:`bdpd.modal.modal_bridge`).
    speed : float, optional
        Vehicle speed [m s-1] when the wheel reaches the bridge (default
        :data:`SPEED` = 25, the paper's; with a ``speed_profile``, the profile's).
    approach : float
        Approach length before the bridge [m] (paper: 100); 0 allowed.
    dt : float
        Time step [s] (default 1 ms).
    track : float, optional
        Transverse wheel position [m] for plate bridges; None for beams.
    probe : float, optional
        Position [m] where the bridge displacement history is recorded (default
        midspan).
    acceleration : float
        Uniform longitudinal acceleration [m s-2] over the whole record, approach
        and run-out included (negative to brake; default 0, constant speed). A pass
        that would stop before the record ends, or start from rest within the
        approach, raises ValueError.
    exit : float
        Run-out [m] of rigid road after the bridge over which the record goes on
        (default 0: the record ends when the wheel leaves the bridge).
    speed_profile : SpeedProfile or (positions, speeds), optional
        Speeds [m s-1] at wheel positions [m from the bridge start], uniform
        acceleration between them, constant outside
        (:class:`~bdpd.vbi.kinematics.SpeedProfile`); excludes ``acceleration``.

    Notes
    -----
    With ``acceleration = 0``, no profile and no run-out, the positions and every
    matrix are computed with the arithmetic of the constant-speed code (bit for bit).
    """
    speed, acceleration, exit, profile = check_motion(
        speed,
        default_speed=SPEED,
        acceleration=acceleration,
        exit=exit,
        speed_profile=speed_profile,
    )
    approach = _checks.non_negative("approach", approach)
    dt = _checks.positive("dt", dt)
    length = bridge.length
    probe = (
        0.5 * length if probe is None else _checks.in_range("probe", probe, 0, length)
    )
    t, x, velocity, first, nb = _kinematics(
        length, speed, approach, dt, acceleration, exit, profile
    )
    on = slice(first, first + nb)
    n_wheel = bridge.fe.interpolation(x[on], track)  # (nb, dof), sparse
    n_probe = bridge.fe.interpolation(np.array([probe]), track)
    phi = np.asarray(n_wheel @ bridge.shapes)  # (nb, m) mode shapes under the wheel
    phi_probe = np.asarray(n_probe @ bridge.shapes)[0]  # (m,)
    h = modal_impulse_response(bridge.omega, bridge.zeta, dt, x.size - first)
    g, gp = influence_matrices(phi, phi_probe, h[:nb])
    if bridge.truncated:
        # static correction for the modes left out (modal acceleration method): they
        # respond quasi-statically, instantaneously, to the force at the wheel
        diag, probe_row = bridge.residual_flexibility(n_wheel, n_probe)
        rows = np.arange(nb)
        g[rows, rows] += diag
        gp[rows, rows] += probe_row
    if x.size - first > nb:  # run-out: the bridge vibrates freely, the probe records
        gp = np.concatenate([gp, run_out_influence(phi, phi_probe, h)])
    for a in (t, x, velocity):
        a.flags.writeable = False
    return Crossing(
        bridge=bridge,
        speed=speed,
        approach=approach,
        dt=dt,
        track=track,
        time=t,
        x=x,
        first_on_bridge=first,
        influence=g,
        probe_x=float(probe),
        probe_influence=gp,
        velocity=velocity,
        acceleration=acceleration,
        exit=exit,
        speed_profile=profile,
    )


def _kinematics(length, speed, approach, dt, acceleration, exit, profile):
    """Times, positions, speeds, first sample on the bridge and samples on it."""
    t, x, velocity = pass_kinematics(
        length,
        speed=speed,
        approach=approach,
        dt=dt,
        acceleration=acceleration,
        exit=exit,
        speed_profile=profile,
    )
    if t.size < 3:
        raise ValueError("dt is too large: fewer than 3 samples on the pass")
    tol = 1e-9 * length
    first = int(np.argmax(x >= -tol))
    # with no run-out the record ends on the bridge: every sample from ``first`` on
    nb = (
        x.size - first
        if exit == 0
        else int(np.count_nonzero(x[first:] <= length + tol))
    )
    if nb < 2:
        raise ValueError(
            "dt is too large for the bridge: fewer than 2 samples on the span"
        )
    return t, x, velocity, first, nb


def crossing_kinematics(
    bridge: ModalBridge,
    *,
    speed: float | None = None,
    approach: float = APPROACH,
    dt: float = DT,
    acceleration: float = 0.0,
    exit: float = 0.0,
    speed_profile: SpeedProfile | tuple | None = None,
) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Sample times [s], wheel positions [m], first sample on the bridge and samples on
    it of the pass that :func:`crossing` prepares (same keywords, same arithmetic)."""
    speed, acceleration, exit, profile = check_motion(
        speed,
        default_speed=SPEED,
        acceleration=acceleration,
        exit=exit,
        speed_profile=speed_profile,
    )
    approach = _checks.non_negative("approach", approach)
    dt = _checks.positive("dt", dt)
    t, x, _, first, nb = _kinematics(
        bridge.length, speed, approach, dt, acceleration, exit, profile
    )
    return t, x, first, nb


def run_out_influence(
    phi: np.ndarray, phi_probe: np.ndarray, h: np.ndarray
) -> np.ndarray:
    """Probe rows of the samples after the wheel has left the bridge.

    ``Gp[k, i] = sum_j phi_probe[j] h[k - i, j] phi[i, j]`` for ``k = nb ..
    len(h) - 1`` (free vibration after the last sample on the bridge, ``nb =
    len(phi)``), ``i < nb``.

    Parameters
    ----------
    phi : ndarray (nb, m)
        Mode shapes at the wheel positions on the bridge.
    phi_probe : ndarray (m,)
        Mode shapes at the probe.
    h : ndarray (steps, m)
        Newmark impulse responses over the window (lags 0 .. steps - 1).
    """
    nb, steps = phi.shape[0], h.shape[0]
    a = phi * phi_probe  # (nb, m)
    out = np.empty((steps - nb, nb))
    for row, k in enumerate(range(nb, steps)):
        out[row] = np.einsum("im,im->i", h[k - nb + 1 : k + 1][::-1], a)
    return out


def influence_matrices(
    phi: np.ndarray, phi_probe: np.ndarray, h: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Influence matrices on a crossing from the modal impulse responses.

    ``G[k, i] = sum_j phi[k, j] h[k - i, j] phi[i, j]`` for ``k >= i`` (0 above the
    diagonal): the displacement under the wheel at step k per unit contact force at
    step i; ``Gp`` the same with ``phi_probe[j]`` in place of ``phi[k, j]``.

    Parameters
    ----------
    phi : ndarray (nb, m)
        Mode shapes at the wheel positions of the steps on the bridge.
    phi_probe : ndarray (m,)
        Mode shapes at the probe point.
    h : ndarray (nb, m)
        Newmark impulse responses (:func:`bdpd.newmark.modal_impulse_response`).

    Notes
    -----
    Summed lag by lag: the entries ``(i + d, i)`` of lag ``d`` are a strided slice of
    the flattened matrix, so each lag costs two array products and no fancy indexing.
    """
    nb, m = phi.shape
    g = np.zeros((nb, nb))
    gp = np.zeros((nb, nb))
    g_flat, gp_flat = g.ravel(), gp.ravel()
    for d in range(nb):
        a = phi[: nb - d] * h[d]  # phi[i, j] h[d, j]
        diag = slice(d * nb, None, nb + 1)  # flat positions of (i + d, i)
        g_flat[diag] = np.einsum("ij,ij->i", phi[d:], a)
        gp_flat[diag] = a @ phi_probe
    return g, gp


@dataclass(frozen=True, eq=False)
class PassResult:
    """Time histories of one pass (SI units, everything positive up).

    ``contact_force`` is the tyre force on the road or bridge (negative: -W at rest);
    ``bridge_displacement`` is w_b under the wheel (0 on the approach);
    ``contact_lost`` flags samples where the tyre would be in tension (the linear model
    carries on, so such a pass is outside its validity); ``speed`` is the vehicle's
    speed at each sample [m s-1].
    """

    time: np.ndarray
    x: np.ndarray
    road_profile: np.ndarray
    body_displacement: np.ndarray
    axle_displacement: np.ndarray
    body_velocity: np.ndarray
    axle_velocity: np.ndarray
    body_acceleration: np.ndarray
    axle_acceleration: np.ndarray
    bridge_displacement: np.ndarray
    contact_force: np.ndarray
    probe_displacement: np.ndarray
    contact_lost: np.ndarray
    iterations: int
    solver: str
    vehicle: QuarterCar
    inputs: dict
    speed: np.ndarray | None = None

    @property
    def initial_state(self) -> tuple[float, float, float, float]:
        """(u_body, u_axle, v_body, v_axle) at the first sample [m, m s-1]."""
        return (
            float(self.body_displacement[0]),
            float(self.axle_displacement[0]),
            float(self.body_velocity[0]),
            float(self.axle_velocity[0]),
        )


def simulate_pass(
    cross: Crossing,
    vehicle: QuarterCar,
    road: Profile,
    *,
    solver: str = "coupled",
    tol: float = TOLERANCE,
    max_iterations: int = 100,
) -> PassResult:
    """Simulate one pass of ``vehicle`` over ``road`` and the bridge of ``cross``.

    Parameters
    ----------
    cross : Crossing
        Bridge and kinematics (:func:`crossing`).
    vehicle : QuarterCar or any vehicle model
        The (true) vehicle. A :class:`QuarterCar` on a :class:`Crossing` takes the
        single-contact path below (unchanged); any other vehicle, or an
        :class:`~bdpd.vbi.axles.AxleCrossing`, goes to
        :func:`bdpd.vbi.axles.simulate_axles` and returns its
        :class:`~bdpd.vbi.axles.AxlePassResult`.
    road : Profile
        Road elevation along the wheel path, ``road.elevation(x)`` [m], x from the
        bridge start (negative on the approach).
    solver : {"coupled", "iterative"}
        See the module docstring.
    tol : float
        Convergence tolerance of ``iterative`` (relative; paper 1 %).
    max_iterations : int
        Iteration limit of ``iterative``; exceeding it raises
        :class:`ConvergenceError`.
    """
    if not (isinstance(vehicle, QuarterCar) and isinstance(cross, Crossing)):
        from bdpd.vbi.axles import simulate_axles

        return simulate_axles(
            cross, vehicle, road, solver=solver, tol=tol, max_iterations=max_iterations
        )
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {', '.join(SOLVERS)}, got {solver!r}")
    tol = _checks.positive("tol", tol)
    max_iterations = _checks.positive_int("max_iterations", max_iterations)
    r = _checks.finite_array("road elevation", road.elevation(cross.x))
    if r.shape != cross.x.shape:
        raise ValueError("road.elevation(x) must return one value per position")
    m, c, k = vehicle.matrices()
    ks, weight, dt = vehicle.tyre_stiffness, vehicle.weight, cross.dt
    integ = integrator(m, c, k, dt)
    u0 = np.array([r[0], r[0]])  # static equilibrium on the road
    v0 = np.zeros(2)
    kb = cross.first_on_bridge
    ke = kb + cross.samples_on_bridge  # end of the samples on the bridge
    n = cross.steps
    w = np.zeros(n)
    if solver == "coupled":
        u, v, a, w, iterations = _coupled(cross, vehicle, integ, r, u0, v0)
    else:
        iterations = 0
        while True:
            f = np.zeros((n, 2))
            f[:, 1] = ks * (r + w)
            u, v, a = integ.response(f, u0, v0)
            force = -weight + ks * (u[:, 1] - r - w)
            w_new = np.zeros(n)
            w_new[kb:ke] = cross.influence @ force[kb:ke]
            iterations += 1
            done = converged(
                w_new, w, iterations, tol=tol, max_iterations=max_iterations
            )
            w = w_new
            if done:
                break
        f = np.zeros((n, 2))
        f[:, 1] = ks * (r + w)
        u, v, a = integ.response(f, u0, v0)
    force = -weight + ks * (u[:, 1] - r - w)
    probe = np.zeros(n)
    probe[kb:] = cross.probe_influence @ force[kb:ke]
    lost = force > 0
    if lost.any():
        warnings.warn(
            f"tyre contact lost at {int(lost.sum())} samples (tension in the tyre): "
            "the linear contact model is outside its validity",
            RuntimeWarning,
            stacklevel=2,
        )
    inputs = {
        **cross.describe(),
        "vehicle": vehicle.describe(),
        "road": _describe_road(road),
        "solver": solver,
        "tol": tol if solver == "iterative" else None,
    }
    return PassResult(
        time=cross.time,
        x=cross.x,
        road_profile=r,
        body_displacement=u[:, 0],
        axle_displacement=u[:, 1],
        body_velocity=v[:, 0],
        axle_velocity=v[:, 1],
        body_acceleration=a[:, 0],
        axle_acceleration=a[:, 1],
        bridge_displacement=w,
        contact_force=force,
        probe_displacement=probe,
        contact_lost=lost,
        iterations=iterations,
        solver=solver,
        vehicle=vehicle,
        inputs=inputs,
        speed=_velocity(cross),
    )


def _velocity(cross) -> np.ndarray:
    """The crossing's speed per sample [m s-1] (constant for an older crossing)."""
    if cross.velocity is not None:
        return cross.velocity
    return np.full(cross.steps, cross.speed)


def _describe_road(road: Profile) -> dict:
    if hasattr(road, "describe"):
        d = road.describe()
        json.dumps(d)
        return d
    return {"kind": type(road).__name__}


def _coupled(cross, vehicle, integ, r, u0, v0):
    """Monolithic Newmark solution, step by step, on the bridge (scalar recurrences)."""
    m, c, k = vehicle.matrices()
    ks, weight, dt = vehicle.tyre_stiffness, vehicle.weight, cross.dt
    mb, ms, cb = vehicle.body_mass, vehicle.axle_mass, vehicle.suspension_damping
    n, first = cross.steps, cross.first_on_bridge
    u = np.zeros((n, 2))
    v = np.zeros((n, 2))
    a = np.zeros((n, 2))
    w = np.zeros(n)
    force = np.zeros(n)
    start = max(first, 1)
    # approach (and the initial sample): vehicle on the rigid road
    fa = np.zeros((start, 2))
    fa[:, 1] = ks * r[:start]
    u[:start], v[:start], a[:start] = integ.response(fa, u0, v0)
    force[:start] = -weight + ks * (u[:start, 1] - r[:start])
    a0c, a1c, a2c = 4.0 / dt**2, 2.0 / dt, 4.0 / dt
    keff = k + a0c * m + a1c * c
    kinv = np.linalg.inv(keff)
    k00, k01, k10, k11 = kinv[0, 0], kinv[0, 1], kinv[1, 0], kinv[1, 1]
    kap_b, kap_a = ks * k01, ks * k11
    g = cross.influence
    end = first + cross.samples_on_bridge  # n without a run-out
    ub, ua = u[start - 1]
    vb, va = v[start - 1]
    ab, aa = a[start - 1]
    fb = force[first:]  # view: the bridge part of the force history
    for kk in range(start, end):
        j = kk - first
        hc = cb * (a1c * (ub - ua) + (vb - va))
        hb = mb * (a0c * ub + a2c * vb + ab) + hc
        ha = ms * (a0c * ua + a2c * va + aa) - hc
        ub0 = k00 * hb + k01 * ha
        ua0 = k10 * hb + k11 * ha
        gkk = g[j, j]
        what = g[j, :j] @ fb[:j]
        rk = r[kk]
        wk = (what + gkk * (-weight + ks * (ua0 + (kap_a - 1.0) * rk))) / (
            1.0 - gkk * ks * (kap_a - 1.0)
        )
        p = rk + wk
        ub1 = ub0 + kap_b * p
        ua1 = ua0 + kap_a * p
        fb[j] = -weight + ks * (ua1 - p)
        ab1 = a0c * (ub1 - ub) - a2c * vb - ab
        aa1 = a0c * (ua1 - ua) - a2c * va - aa
        vb = a1c * (ub1 - ub) - vb
        va = a1c * (ua1 - ua) - va
        ub, ua, ab, aa = ub1, ua1, ab1, aa1
        u[kk] = ub, ua
        v[kk] = vb, va
        a[kk] = ab, aa
        w[kk] = wk
    if end < n:  # run-out: the rigid road again, from the state at the last sample
        last = end - 1
        fr = np.zeros((n - last, 2))
        fr[:, 1] = ks * r[last:]
        fr[0, 1] += ks * w[last]
        u[end:], v[end:], a[end:] = (
            part[1:] for part in integ.response(fr, u[last], v[last])
        )
    return u, v, a, w, 0
