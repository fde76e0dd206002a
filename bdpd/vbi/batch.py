"""Many quarter-car passes at once: the coupled solver vectorised across passes.

A study evaluates thousands of passes that share the kinematics of a crossing (bridge
length, speed, time step, approach, run-out) and differ in what the per-pass Python
loop of :func:`bdpd.vbi.simulate_pass` cannot batch: the road track, the vehicle, the
bridge (a crack depth, a transverse position on a plate). Here every pass of a batch
runs the same step loop on arrays whose first axis is the pass:

* the bridge by its **modal recurrence** on the wheel path (:class:`ModalPath`): mode
  shapes sampled under the wheel, the static flexibility of the modes left out on the
  diagonal, each mode's Newmark step (:func:`bdpd.vbi.path.modal_step`). It is the
  same Newmark solution as the influence matrix ``G`` of a :class:`Crossing`
  (``G[k, i] = sum_j phi_j(x_k) h_j[k - i] phi_j(x_i)``, ``h`` the impulse response of
  that recurrence), written as a recurrence: no ``G`` to build, so a path at a new
  crack depth or a new transverse position costs a sampling of the modes, not a
  crossing build;
* the vehicle on the approach and the run-out by its diagonalised Newmark recurrence
  along the time axis (:func:`scipy.signal.lfilter` with ``axis``), passes grouped by
  vehicle.

Every operation is elementwise across passes or a reduction over the modes of one pass
(contiguous, in a fixed order), never a BLAS product whose blocking depends on the
batch size: a pass's result does not depend on which passes share its batch, bit for
bit (tested). The kernel is written for what comes next: the wheel positions ``x`` are
any sequence (variable speed enters only through the kinematics), and several contact
points would add a contact axis to ``phi`` and the per-step solve (the multi-axle
recurrence of :mod:`bdpd.vbi.axle_solvers` has the same modal form).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.signal
import scipy.sparse

from bdpd.modal import ModalBridge
from bdpd.newmark import integrator
from bdpd.vbi.path import modal_step
from bdpd.vbi.single import crossing_kinematics
from bdpd.vehicle import QuarterCar

MAX_BATCH = 256
"""Passes per kernel call (memory: about 0.3 MB per pass of 4401 samples)."""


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
    the road elevation; ``x`` the wheel positions (steps,).
    """

    x: np.ndarray
    road: np.ndarray
    states: np.ndarray = field(repr=False)
    weight: np.ndarray = field(repr=False)
    tyre_stiffness: np.ndarray = field(repr=False)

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
    """Coupled Newmark passes of quarter cars, one per row, vectorised across rows.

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
        round-off; each row independent of the other rows bit for bit.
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
    states = np.concatenate(
        [
            _batch(
                paths[i : i + MAX_BATCH],
                vehicles[i : i + MAX_BATCH],
                r[i : i + MAX_BATCH],
            )
            for i in range(0, n_pass, MAX_BATCH)
        ],
        axis=1,
    )
    return BatchPasses(
        x=p0.x,
        road=r,
        states=states,
        weight=np.array([veh.weight for veh in vehicles]),
        tyre_stiffness=np.array([veh.tyre_stiffness for veh in vehicles]),
    )


def _vehicle_groups(vehicles: Sequence[QuarterCar]) -> dict[tuple, list[int]]:
    groups: dict[tuple, list[int]] = {}
    for i, veh in enumerate(vehicles):
        m, c, k = veh.matrices()
        key = (m.tobytes(), c.tobytes(), k.tobytes(), veh.tyre_stiffness)
        groups.setdefault(key, []).append(i)
    return groups


def rigid_road_batch(
    vehicle: QuarterCar,
    dt: float,
    load: np.ndarray,
    u0: np.ndarray,
    v0: np.ndarray,
) -> np.ndarray:
    """Newmark response of one vehicle to axle loads, many histories at once.

    The batched form of :meth:`bdpd.newmark.LTIIntegrator.response` with the load on
    the axle only (``f = [0, load]``: the tyre on a rigid profile): ``load`` (passes,
    steps) [N], initial states ``u0``, ``v0`` (passes, 2). Elementwise along the time
    axis (``lfilter`` per eigen-component), so each row is independent of the others.

    Returns
    -------
    ndarray (6, passes, steps)
        Body and axle displacement [m], velocity [m s-1], acceleration [m s-2]:
        ``u_b, u_a, v_b, v_a, a_b, a_a``.
    """
    m, c, k = vehicle.matrices()
    integ = integrator(m, c, k, dt)
    s0 = np.concatenate([u0, v0], axis=1)  # (passes, 4)
    out = np.empty((6, *load.shape))
    for b0 in range(0, load.shape[0], ROAD_BLOCK):  # blocks that stay in cache
        rows = slice(b0, b0 + ROAD_BLOCK)
        out[:, rows] = _rigid_block(integ, c, k, load[rows], s0[rows])
    return out


ROAD_BLOCK = 16
"""Passes per block of :func:`rigid_road_batch` (its arrays stay in the CPU cache)."""


def _rigid_block(integ, c, k, load, s0):
    """:func:`rigid_road_batch` of a few passes."""
    vinv, vec, minv = integ.vinv, integ.vec, integ.minv
    # accelerations straight from the eigen-components: a = M^-1 (f - C v - K u)
    to_acc = -minv @ np.hstack([k, c]) @ vec  # (2, 4) complex
    s = np.zeros((6, *load.shape))
    done: set[int] = set()
    for j in range(4):
        if j in done:
            continue
        y0 = sum(vinv[j, i] * s0[:, i] for i in range(4))
        drive = load[:, :-1] * integ.g0[j, 1] + load[:, 1:] * integ.g1[j, 1]
        y = np.empty(load.shape, dtype=complex)
        y[:, 0] = y0
        y[:, 1:], _ = scipy.signal.lfilter(
            [1.0], [1.0, -integ.lam[j]], drive, axis=1, zi=(integ.lam[j] * y0)[:, None]
        )
        partner = integ._partner[j]
        twice = 1.0
        if partner is not None:  # the conjugate component adds the conjugate
            done.add(partner)
            twice = 2.0
        yr, yi = y.real.copy(), y.imag.copy()
        for i, coef in enumerate((*vec[:, j], *to_acc[:, j])):
            s[i] += (twice * coef.real) * yr - (twice * coef.imag) * yi
    s[:4, :, 0] = s0.T  # exact, not through the eigenbasis
    s[4] += load * minv[0, 1]
    s[5] += load * minv[1, 1]
    rhs = [
        (load[:, 0] if i == 1 else 0.0)
        - sum(c[i, j] * s0[:, 2 + j] + k[i, j] * s0[:, j] for j in range(2))
        for i in range(2)
    ]
    for i in range(2):  # the initial sample from the initial state itself
        s[4 + i, :, 0] = minv[i, 0] * rhs[0] + minv[i, 1] * rhs[1]
    return s


def _batch(paths, vehicles, r):
    """:func:`simulate_batch` of at most :data:`MAX_BATCH` passes: (7, passes, steps)
    of u_b, u_a, v_b, v_a, a_b, a_a and w_b."""
    nps = len(paths)
    p0 = paths[0]
    n, first, nb = p0.steps, p0.first_on_bridge, p0.samples_on_bridge
    dt = p0.dt
    start = max(first, 1)
    end = first + nb
    out = np.zeros((7, nps, n))
    ks = np.array([veh.tyre_stiffness for veh in vehicles])
    weight = np.array([veh.weight for veh in vehicles])
    groups = _vehicle_groups(vehicles)
    # approach (and the initial sample): vehicle on the rigid road, static start
    for rows in groups.values():
        veh = vehicles[rows[0]]
        rr = r[rows, :start]
        u0 = np.stack([rr[:, 0], rr[:, 0]], axis=1)
        out[:6, rows, :start] = rigid_road_batch(
            veh, dt, veh.tyre_stiffness * rr, u0, np.zeros_like(u0)
        )
    # per-pass coefficients of the vehicle's Newmark step (as bdpd.vbi.single._coupled)
    a0c, a1c, a2c = 4.0 / dt**2, 2.0 / dt, 4.0 / dt
    kinv = np.empty((nps, 2, 2))
    for i, veh in enumerate(vehicles):
        m, c, k = veh.matrices()
        kinv[i] = np.linalg.inv(k + a0c * m + a1c * c)
    k00, k01, k10, k11 = kinv[:, 0, 0], kinv[:, 0, 1], kinv[:, 1, 0], kinv[:, 1, 1]
    mb = np.array([veh.body_mass for veh in vehicles])
    ms = np.array([veh.axle_mass for veh in vehicles])
    cb = np.array([veh.suspension_damping for veh in vehicles])
    kap_b, kap_a = ks * k01, ks * k11
    kam = kap_a - 1.0
    # bridge: per-pass modal arrays, sample-major so that each step reads a block
    phi = np.ascontiguousarray(np.stack([p.phi for p in paths], axis=1))  # (nb, P, m)
    gdiag = np.ascontiguousarray(np.stack([p.diagonal for p in paths], axis=1))
    st = np.stack([p.step for p in paths])  # (P, 2, 3, m)
    s00, s01, s02 = st[:, 0, 0], st[:, 0, 1], st[:, 0, 2]
    s10, s11, s12 = st[:, 1, 0], st[:, 1, 1], st[:, 1, 2]
    h0 = np.stack([p.h0 for p in paths])  # (P, 2, m)
    h00, h01 = h0[:, 0], h0[:, 1]
    denom = 1.0 - gdiag * (ks * kam)  # (nb, P)
    q = np.zeros(phi.shape[1:])
    qd = np.zeros_like(q)
    qf = np.zeros_like(q)  # modal force of the last step
    if start > first:  # the first bridge sample is the initial one: bridge at rest
        f0 = -weight + ks * (out[1, :, first] - r[:, first])
        qf = phi[0] * f0[:, None]
        q, qd = h00 * qf, h01 * qf
    ub, ua, vb, va, ab, aa = (out[i, :, start - 1].copy() for i in range(6))
    rt = np.ascontiguousarray(r[:, start:end].T)
    hist = np.empty((end - start, 7, nps))
    for kk in range(start, end):
        j = kk - first
        qh = s00 * q + s01 * qd + s02 * qf
        qdh = s10 * q + s11 * qd + s12 * qf
        phij = phi[j]
        what = np.add.reduce(phij * qh, axis=1)
        hc = cb * (a1c * (ub - ua) + (vb - va))
        hb = mb * (a0c * ub + a2c * vb + ab) + hc
        ha = ms * (a0c * ua + a2c * va + aa) - hc
        ub0 = k00 * hb + k01 * ha
        ua0 = k10 * hb + k11 * ha
        rk = rt[kk - start]
        wk = (what + gdiag[j] * (-weight + ks * (ua0 + kam * rk))) / denom[j]
        p = rk + wk
        ub1 = ub0 + kap_b * p
        ua1 = ua0 + kap_a * p
        fk = -weight + ks * (ua1 - p)
        ab1 = a0c * (ub1 - ub) - a2c * vb - ab
        aa1 = a0c * (ua1 - ua) - a2c * va - aa
        vb = a1c * (ub1 - ub) - vb
        va = a1c * (ua1 - ua) - va
        ub, ua, ab, aa = ub1, ua1, ab1, aa1
        qf = phij * fk[:, None]
        q = qh + h00 * qf
        qd = qdh + h01 * qf
        row = hist[kk - start]
        row[0], row[1], row[2], row[3] = ub, ua, vb, va
        row[4], row[5], row[6] = ab, aa, wk
    out[:, :, start:end] = hist.transpose(1, 2, 0)
    if end < n:  # run-out: the rigid road again, from the state at the last sample
        last = end - 1
        for rows in groups.values():
            veh = vehicles[rows[0]]
            load = veh.tyre_stiffness * r[rows, last:]
            load[:, 0] += veh.tyre_stiffness * out[6, rows, last]
            u0 = out[0:2, rows, last].T
            v0 = out[2:4, rows, last].T
            out[:6, rows, end:] = rigid_road_batch(veh, dt, load, u0, v0)[:, :, 1:]
    return out


__all__ = [
    "MAX_BATCH",
    "BatchPasses",
    "ModalPath",
    "modal_path",
    "wheel_rows",
    "WheelRows",
    "rigid_road_batch",
    "simulate_batch",
    "static_flexibility",
]
