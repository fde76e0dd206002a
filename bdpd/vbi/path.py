"""The bridge seen along the wheel path: mode shapes, slopes, static corrections.

Helpers of :mod:`bdpd.vbi.axles`, all evaluated at arbitrary positions (one row per
axle and sample), so nothing here assumes constant speed or axles on a time grid.
"""

import numpy as np
import scipy.linalg
import scipy.signal
import scipy.sparse

from bdpd.beam import BeamModel
from bdpd.modal import ModalBridge
from bdpd.newmark import BETA, GAMMA, modal_impulse_response
from bdpd.road import SampledProfile, SmoothProfile

SLOPE_STEP = 1e-7
"""Half step [m] of the central difference for slopes of FE models other than the beam
(whose Hermite slopes are exact)."""


def slope_rows(fe, x: np.ndarray, y: float | None) -> scipy.sparse.csr_matrix:
    """Matrix mapping the free DOFs to dw/dx at positions ``x`` (rows 0 off the bridge).

    Exact Hermite derivatives for :class:`bdpd.beam.BeamModel`; a model with its own
    ``slope_interpolation(x, y)`` uses it; otherwise a central difference of
    ``fe.interpolation`` with half step :data:`SLOPE_STEP` (one-sided at the ends).
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    if hasattr(fe, "slope_interpolation"):
        return fe.slope_interpolation(x, y)
    length = fe.length
    tol = 1e-9 * length
    on = (x >= -tol) & (x <= length + tol)
    if isinstance(fe, BeamModel):
        n, h = fe.elements, length / fe.elements
        xs = np.clip(x[on], 0.0, length)
        e = np.minimum((xs / h).astype(int), n - 1)
        xi = xs / h - e
        vals = np.stack(
            [
                (-6 * xi + 6 * xi**2) / h,
                1 - 4 * xi + 3 * xi**2,
                (6 * xi - 6 * xi**2) / h,
                -2 * xi + 3 * xi**2,
            ],
            axis=-1,
        )
        dofs = 2 * e[:, None] + np.arange(4)[None, :]
        full_to_free = -np.ones(2 * (n + 1), dtype=int)
        full_to_free[fe.free_dofs] = np.arange(fe.free_dofs.size)
        cols = full_to_free[dofs]
        rows = np.broadcast_to(np.flatnonzero(on)[:, None], cols.shape)
        keep = cols >= 0
        return scipy.sparse.csr_matrix(
            (vals[keep], (rows[keep], cols[keep])),
            shape=(x.size, fe.free_dofs.size),
        )
    h = SLOPE_STEP
    lo = np.clip(x - h, 0.0, length)
    hi = np.clip(x + h, 0.0, length)
    diff = fe.interpolation(hi, y) - fe.interpolation(lo, y)
    scale = np.where(on, 1.0 / np.maximum(hi - lo, 1e-300), 0.0)
    return scipy.sparse.diags(scale) @ diff


def residual_flexibility(
    bridge: ModalBridge,
    rows: scipy.sparse.csr_matrix,
    probe: scipy.sparse.csr_matrix,
    axles: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Static flexibility of the modes left out between every pair of axles.

    Parameters
    ----------
    rows : sparse (steps * axles, dof)
        Interpolation rows, sample-major (axle index fastest).
    probe : sparse (1, dof)
        Interpolation row of the probe point.

    Returns
    -------
    res : ndarray (steps, axles, axles)
        ``N_i (K^-1 - Phi Omega^-2 Phi^T) N_j^T`` [m N-1] at each sample.
    res_probe : ndarray (steps, axles)
        The same from each axle to the probe.
    """
    flex = bridge.flexibility() - (bridge.shapes / bridge.omega**2) @ bridge.shapes.T
    steps = rows.shape[0] // axles
    res = np.empty((steps, axles, axles))
    fp = np.asarray(probe @ flex).ravel()
    res_probe = np.asarray(rows @ fp).reshape(steps, axles)
    block = max(1, 4096 // axles)
    for s0 in range(0, steps, block):
        s1 = min(steps, s0 + block)
        part = rows[s0 * axles : s1 * axles]
        nf = np.asarray(part @ flex).reshape(s1 - s0, axles, -1)
        dense = part.toarray().reshape(s1 - s0, axles, -1)
        res[s0:s1] = nf @ dense.transpose(0, 2, 1)
    return res, res_probe


def modal_step(omega: np.ndarray, zeta: np.ndarray, dt: float):
    """Newmark step of unit-mass modal oscillators as linear maps.

    Returns ``w`` (2, 3, m) and ``h0`` (2, m): ``[q, q'][n+1] = w[:, :, j] @ [q[n],
    q'[n], Q[n]] + h0 Q[n+1]`` per mode j, the modal force ``Q`` at both ends of the
    step (accelerations eliminated through the equation of motion at step n).
    """
    c = 2 * zeta * omega
    k = omega**2
    s_eff = 1 + GAMMA * dt * c + BETA * dt**2 * k

    def step(u, v, q0, q1):
        a0 = q0 - c * v - k * u
        a1 = (
            q1
            - k * (u + dt * v + (0.5 - BETA) * dt**2 * a0)
            - c * (v + (1 - GAMMA) * dt * a0)
        ) / s_eff
        u1 = u + dt * v + dt**2 * ((0.5 - BETA) * a0 + BETA * a1)
        v1 = v + dt * ((1 - GAMMA) * a0 + GAMMA * a1)
        return np.stack([u1, v1])

    one, zero = np.ones_like(omega), np.zeros_like(omega)
    w = np.stack(
        [
            step(one, zero, zero, zero),
            step(zero, one, zero, zero),
            step(zero, zero, one, zero),
        ],
        axis=1,
    )
    h0 = step(zero, zero, zero, one)
    return w, h0


def impulse_responses(
    omega: np.ndarray, zeta: np.ndarray, dt: float, steps: int
) -> tuple[np.ndarray, np.ndarray]:
    """Displacement and velocity responses (steps, m) to a unit modal force at step 0.

    ``q[n] = sum_l hu[n - l] Q[l]`` (and ``hv`` for q') is the Newmark response from
    rest. The velocity follows from the trapezoidal rule of average acceleration,
    ``q[n+1] - q[n] = dt/2 (q'[n] + q'[n+1])``.
    """
    hu = modal_impulse_response(omega, zeta, dt, steps)
    hv = scipy.signal.lfilter([2.0 / dt, -2.0 / dt], [1.0, 1.0], hu, axis=0)
    return hu, hv


def road_rate(road, x: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """dr/dt = v dr/dx of the road under the wheels [m s-1] (same shape as ``x``).

    Exact for :class:`~bdpd.road.SmoothProfile` (0) and for the linear interpolation of
    :class:`~bdpd.road.SampledProfile` (the mean of the two segments at a sample
    point); a central difference of ``road.elevation`` otherwise.
    """
    x = np.asarray(x, dtype=float)
    if isinstance(road, SmoothProfile):
        return np.zeros_like(x)
    if hasattr(road, "slope"):
        return speed * road.slope(x)
    if isinstance(road, SampledProfile):
        xs, zs = road.x, road.z
        seg = np.diff(zs) / np.diff(xs)
        i = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, seg.size - 1)
        slope = seg[i]
        at_node = (np.abs(xs[np.clip(i, 0, xs.size - 1)] - x) < 1e-12) & (i > 0)
        slope = np.where(at_node, 0.5 * (seg[i] + seg[np.maximum(i - 1, 0)]), slope)
        return speed * slope
    h = SLOPE_STEP
    return speed * (road.elevation(x + h) - road.elevation(x - h)) / (2 * h)
