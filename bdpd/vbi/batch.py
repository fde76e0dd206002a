"""Many quarter-car passes at once: the coupled solver over a batch of passes.

A study evaluates thousands of passes that share the kinematics of a crossing (bridge
length, speed, time step, approach, run-out) and differ in the road track, the
vehicle, the bridge (a crack depth, a transverse position on a plate). Every pass of a
batch runs the compiled step loop :func:`bdpd.vbi.kernels.coupled_passes` over its
whole record (approach, bridge, run-out):

* the bridge by its **modal recurrence** on the wheel path (:class:`ModalPath`): mode
  shapes sampled under the wheel, the static flexibility of the modes left out on the
  diagonal, each mode's Newmark step (:func:`bdpd.vbi.path.modal_step`). It is the
  same Newmark solution as the influence matrix ``G`` of a :class:`Crossing`
  (``G[k, i] = sum_j phi_j(x_k) h_j[k - i] phi_j(x_i)``, ``h`` the impulse response of
  that recurrence), written as a recurrence: no ``G`` to build, so a path at a new
  crack depth or a new transverse position costs a sampling of the modes, not a
  crossing build;
* the vehicle on the approach and the run-out by the same Newmark step with the
  bridge absent (the rigid road).

The kernel computes the passes one after another, each from its own inputs in a fixed
order of operations: a pass's result does not depend on which passes share its batch,
bit for bit (tested). It is written for what comes next: the wheel positions ``x``
are any sequence (variable speed enters only through the kinematics), and a vehicle
with several contacts is a kernel call with a contact axis (``d`` DOFs, ``c``
contacts, a c x c solve per step).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.sparse

from bdpd.modal import ModalBridge
from bdpd.vbi.path import modal_step
from bdpd.vbi.single import crossing_kinematics
from bdpd.vehicle import QuarterCar


@dataclass(frozen=True, eq=False)
class ModalPath:
    """A bridge seen from one wheel path: what the batched kernel needs of a crossing.

    Attributes
    ----------
    bridge : ModalBridge
        The bridge (modes, damping).
    time, x : ndarray (steps,)
        Sample times [s] and wheel positions [m from the bridge start], as the
        :class:`~bdpd.vbi.Crossing` of the same kinematics.
    first_on_bridge : int
        First sample with the wheel on the bridge.
    phi : ndarray (nb, m)
        Mode shapes under the wheel at the ``nb`` samples on the bridge.
    diagonal : ndarray (nb,)
        Displacement under the wheel per unit force there within the same step [m
        N-1]: ``h0 |phi_k|^2`` plus the static flexibility of the modes left out.
    step : ndarray (2, 3, m)
        Modal Newmark step ``[q, q'][n+1] = step @ [q, q', Q][n] + h0 Q[n+1]``.
    h0 : ndarray (2, m)
        Response of the step to the modal force at its end.
    """

    bridge: ModalBridge
    dt: float
    time: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    first_on_bridge: int
    phi: np.ndarray = field(repr=False)
    diagonal: np.ndarray = field(repr=False)
    step: np.ndarray = field(repr=False)
    h0: np.ndarray = field(repr=False)
    track: float | None = None

    @property
    def steps(self) -> int:
        """Samples of the pass."""
        return self.time.size

    @property
    def samples_on_bridge(self) -> int:
        """Samples with the wheel on the bridge."""
        return self.phi.shape[0]

    @property
    def shape_key(self) -> tuple:
        """Passes whose paths share this key can run in one batch."""
        return (
            self.steps,
            self.first_on_bridge,
            self.samples_on_bridge,
            self.phi.shape[1],
            self.dt,
        )


def static_flexibility(bridge: ModalBridge) -> np.ndarray | None:
    """``K^-1 - Phi Omega^-2 Phi^T`` [m N-1] of a truncated bridge (None if all modes
    are kept): computed once per bridge, sampled for every wheel path."""
    if not bridge.truncated:
        return None
    return bridge.flexibility() - (bridge.shapes / bridge.omega**2) @ bridge.shapes.T


def modal_path(
    bridge: ModalBridge,
    *,
    speed: float | None = None,
    approach: float,
    dt: float,
    track: float | None = None,
    acceleration: float = 0.0,
    exit: float = 0.0,
    flexibility: np.ndarray | None = None,
    wheel: WheelRows | None = None,
) -> ModalPath:
    """The wheel path of a pass over ``bridge`` (keywords as :func:`bdpd.vbi.crossing`).

    ``flexibility`` is :func:`static_flexibility` of the bridge, computed if not
    given (pass it when sampling many tracks of one bridge). ``wheel``
    (:func:`wheel_rows` of the same keywords and track on a bridge of the same FE
    mesh) saves the kinematics and the interpolation rows.
    """
    if wheel is None:
        wheel = wheel_rows(
            bridge,
            speed=speed,
            approach=approach,
            dt=dt,
            track=track,
            acceleration=acceleration,
            exit=exit,
        )
    t, x, first, n_wheel = wheel.time, wheel.x, wheel.first_on_bridge, wheel.rows
    phi = np.ascontiguousarray(n_wheel @ bridge.shapes)
    w, h0 = modal_step(bridge.omega, bridge.zeta, dt)
    diagonal = (phi * phi) @ h0[0]
    if bridge.truncated:
        flex = static_flexibility(bridge) if flexibility is None else flexibility
        # diag(N flex N^T), the rows' nonzeros summed in their CSR order
        nf = n_wheel @ flex
        rows = np.repeat(np.arange(n_wheel.shape[0]), np.diff(n_wheel.indptr))
        diagonal = diagonal + np.bincount(
            rows,
            weights=n_wheel.data * nf[rows, n_wheel.indices],
            minlength=n_wheel.shape[0],
        )
    for a in (phi, diagonal):
        a.flags.writeable = False
    return ModalPath(
        bridge=bridge,
        dt=float(dt),
        time=t,
        x=x,
        first_on_bridge=first,
        phi=phi,
        diagonal=diagonal,
        step=w,
        h0=h0,
        track=wheel.track,
    )


@dataclass(frozen=True, eq=False)
class WheelRows:
    """The kinematics of a pass and the FE interpolation rows under the wheel: what
    :func:`modal_path` needs of the path, shared by every bridge of one FE mesh."""

    time: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    first_on_bridge: int
    rows: scipy.sparse.csr_matrix = field(repr=False)
    track: float | None = None


def wheel_rows(
    bridge: ModalBridge,
    *,
    speed: float | None = None,
    approach: float,
    dt: float,
    track: float | None = None,
    acceleration: float = 0.0,
    exit: float = 0.0,
) -> WheelRows:
    """:class:`WheelRows` of a pass over ``bridge`` (keywords as :func:`modal_path`)."""
    t, x, first, nb = crossing_kinematics(
        bridge,
        speed=speed,
        approach=approach,
        dt=dt,
        acceleration=acceleration,
        exit=exit,
    )
    for a in (t, x):
        a.flags.writeable = False
    rows = bridge.fe.interpolation(x[first : first + nb], track)
    return WheelRows(time=t, x=x, first_on_bridge=first, rows=rows, track=track)


@dataclass(frozen=True, eq=False)
class BatchPasses:
    """Time histories of a batch of passes, one row per pass (SI units, up positive).

    ``states`` (7, passes, steps): body and axle displacement [m], velocity [m s-1],
    acceleration [m s-2] (``u_b, u_a, v_b, v_a, a_b, a_a``) and the bridge
    displacement under the wheel w_b [m] (0 off the bridge); ``road`` (passes, steps)
    the road elevation; ``x`` the wheel positions (steps,); ``finite`` (passes,)
    whether every state of the pass is finite; ``contact_lost`` (passes,) whether its
    :meth:`contact_force` is tensile at some sample (both found by the kernel).
    """

    x: np.ndarray
    road: np.ndarray
    states: np.ndarray = field(repr=False)
    weight: np.ndarray = field(repr=False)
    tyre_stiffness: np.ndarray = field(repr=False)
    finite: np.ndarray = field(repr=False)
    contact_lost: np.ndarray = field(repr=False)

    @property
    def body_acceleration(self) -> np.ndarray:
        return self.states[4]

    @property
    def axle_acceleration(self) -> np.ndarray:
        return self.states[5]

    @property
    def bridge_displacement(self) -> np.ndarray:
        return self.states[6]

    def contact_force(self, i: int) -> np.ndarray:
        """(steps,) tyre force [N] of pass ``i`` (negative: compression)."""
        return -self.weight[i] + self.tyre_stiffness[i] * (
            self.states[1, i] - self.road[i] - self.states[6, i]
        )

    def initial_state(self, i: int) -> tuple[float, float, float, float]:
        """(u_body, u_axle, v_body, v_axle) of pass ``i`` at the first sample."""
        return tuple(float(self.states[k, i, 0]) for k in range(4))


def simulate_batch(
    paths: Sequence[ModalPath],
    vehicles: Sequence[QuarterCar],
    roads: np.ndarray,
) -> BatchPasses:
    """Coupled Newmark passes of quarter cars, one per row, by the compiled kernel.

    Parameters
    ----------
    paths : sequence of ModalPath
        The wheel path of each pass; all with the same :attr:`ModalPath.shape_key`.
    vehicles : sequence of QuarterCar
        The true vehicle of each pass.
    roads : ndarray (passes, steps)
        Road elevation [m] under the wheel at each sample.

    Returns
    -------
    BatchPasses
        Equal to :func:`bdpd.vbi.simulate_pass` (``solver="coupled"``) of each pass to
        round-off; each row independent of the other rows bit for bit
        (:func:`bdpd.vbi.kernels.coupled_passes` runs the passes one after another).
    """
    n_pass = len(paths)
    if len(vehicles) != n_pass or roads.shape[0] != n_pass:
        raise ValueError("paths, vehicles and roads must have one entry per pass")
    keys = {p.shape_key for p in paths}
    if len(keys) != 1:
        raise ValueError("the passes of a batch must share their kinematics")
    r = np.asarray(roads, dtype=float)
    p0 = paths[0]
    if r.shape != (n_pass, p0.steps):
        raise ValueError("roads must have one row of steps samples per pass")
    if not np.all(np.isfinite(r)):
        raise ValueError("road elevations must be finite")
    states, flags = _batch(paths, vehicles, r)
    return BatchPasses(
        x=p0.x,
        road=r,
        states=states,
        weight=np.array([veh.weight for veh in vehicles]),
        tyre_stiffness=np.array([veh.tyre_stiffness for veh in vehicles]),
        finite=flags[0] == 0.0,
        contact_lost=flags[1] == 1.0,
    )


def _unique(items, key) -> tuple[list, np.ndarray]:
    """Distinct items (by ``key``) in order of appearance, and each item's index."""
    index: dict = {}
    of = np.empty(len(items), dtype=np.int64)
    distinct = []
    for i, item in enumerate(items):
        kk = key(item)
        if kk not in index:
            index[kk] = len(distinct)
            distinct.append(item)
        of[i] = index[kk]
    return distinct, of


def _quarter_car_key(veh: QuarterCar) -> tuple:
    m, c, k = veh.matrices()
    return (m.tobytes(), c.tobytes(), k.tobytes(), veh.tyre_stiffness, veh.weight)


def _batch(paths, vehicles, r):
    """:func:`simulate_batch`'s states (7, passes, steps) (u_b, u_a, v_b, v_a, a_b,
    a_a and w_b) and flags (2, passes), by
    :func:`bdpd.vbi.kernels.quarter_car_passes`."""
    from bdpd.vbi.kernels import quarter_car_passes, vehicle_step  # lazy: numba

    p0 = paths[0]
    n, first, dt = p0.steps, p0.first_on_bridge, p0.dt
    cars, vehicle_of = _unique(vehicles, _quarter_car_key)
    tyre_map = np.array([[0.0, 1.0]])
    parts = [
        vehicle_step(*veh.matrices(), tyre_map, [veh.tyre_stiffness], [veh.weight], dt)
        for veh in cars
    ]
    arrays = [np.ascontiguousarray(np.stack(a)) for a in zip(*parts, strict=True)]
    distinct, path_of = _unique(paths, id)
    phi = np.stack([p.phi for p in distinct])[:, :, None, :]  # (U, nb, 1, m)
    flex = np.stack([p.diagonal for p in distinct])[:, :, None, None]
    stepw = np.stack([p.step for p in distinct])
    h0 = np.stack([p.h0 for p in distinct])
    # static start on the road: body and axle at r[0], at rest
    x0 = np.zeros((len(paths), 4))
    x0[:, 0] = x0[:, 1] = r[:, 0]
    out = np.empty((7, len(paths), n))
    flags = np.empty((2, len(paths)))
    quarter_car_passes(
        out,
        x0,
        np.ascontiguousarray(r)[:, :, None],
        dt,
        vehicle_of,
        *arrays,
        path_of,
        first,
        np.ascontiguousarray(phi),
        np.ascontiguousarray(flex),
        np.ascontiguousarray(stepw),
        np.ascontiguousarray(h0),
        flags,
    )
    return out, flags


__all__ = [
    "BatchPasses",
    "ModalPath",
    "modal_path",
    "wheel_rows",
    "WheelRows",
    "simulate_batch",
    "static_flexibility",
]
