"""Compiled step loops (numba) of the batched coupled solver.

The coupled vehicle-bridge recurrence is a scalar recurrence per time step: ~20 modal
updates and a few vehicle terms. In numpy each of its ~45 operations per step is a
call on an array of passes x modes whose cost is the call, not the arithmetic (README
"How it is fast": ~0.25 ms of CPU per pass in the loop against ~1.5e5 floating-point
operations), so the loop is compiled with numba (``njit(cache=True)``, IEEE
semantics: no ``fastmath``, so a pass gives the same bits whatever else is
compiled or batched).

:func:`coupled_passes` is written for any linear vehicle with ``d`` DOFs and ``c``
tyre contacts on a bridge in modal coordinates, with the wheel positions any sequence
(they enter only through the mode shapes sampled under each contact per step):

* vehicle (Newmark average acceleration, as :func:`bdpd.vbi.single._coupled`):
  ``K_hat u[n+1] = M (a0 u + a2 v + a)[n] + C (a1 u + v)[n] + T^T k_t p[n+1]`` with
  ``p`` the contact displacement (road + bridge under the contact), ``T`` (c x d) the
  tyre map, ``k_t`` the tyre stiffnesses; contact force on the bridge
  ``F = -P + k_t (T u - p)`` (``P`` the static axle loads, up positive);
* bridge (each mode's Newmark step, :func:`bdpd.vbi.path.modal_step`): the predicted
  modal state ``q_hat = W [q, q', Q][n]``, the displacement under the contacts
  ``w = Phi q_hat + G F[n+1]`` with ``G`` (c x c) the flexibility between the contacts
  within the step (``Phi h0 Phi^T`` plus the static flexibility of the modes left
  out); so each step solves the c x c system ``(I - gam G) F = -P + k_t T u_hat +
  gam (r + Phi q_hat)``, ``gam = k_t T K_hat^-1 T^T k_t - k_t``;
* off the bridge (approach, run-out) the same step with ``w = 0``: the vehicle on the
  rigid road.

Passes are the outermost loop and each is computed from its own inputs only, in a
fixed order of operations: a pass's result is bit-for-bit independent of the other
passes of the call (batch invariance by construction).

Numba caches the compiled code next to this file (``__pycache__``) or, where that is
not writable (a read-only install), in ``NUMBA_CACHE_DIR`` if set, else numba's
per-user cache directory: set ``NUMBA_CACHE_DIR`` to a writable shared directory on a
cluster so that jobs do not compile again (README "How it is fast").
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _solve_small(a, b):  # pragma: no cover - compiled
    """Solve ``a x = b`` in place (c x c, Gaussian elimination, partial pivoting)."""
    n = b.size
    for i in range(n):
        piv = i
        for r in range(i + 1, n):
            if abs(a[r, i]) > abs(a[piv, i]):
                piv = r
        if piv != i:
            for col in range(n):
                tmp = a[i, col]
                a[i, col] = a[piv, col]
                a[piv, col] = tmp
            tmp = b[i]
            b[i] = b[piv]
            b[piv] = tmp
        for r in range(i + 1, n):
            f = a[r, i] / a[i, i]
            for col in range(i, n):
                a[r, col] -= f * a[i, col]
            b[r] -= f * b[i]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for col in range(i + 1, n):
            s -= a[i, col] * b[col]
        b[i] = s / a[i, i]


@numba.njit(cache=True)
def coupled_passes(
    out,
    x0,
    road,
    dt,
    vehicle_of,
    mass,
    damping,
    kinv,
    bmat,
    tmap,
    kt,
    static_load,
    gam,
    stiffness,
    minv,
    lam,
    vec,
    vinv,
    g0,
    g1,
    path_of,
    first,
    phi,
    flex,
    stepw,
    h0,
):  # pragma: no cover - compiled
    """Coupled Newmark passes of linear vehicles over modal bridges, pass by pass.

    Parameters (P passes, V distinct vehicles, U distinct wheel paths, n samples, d
    vehicle DOFs, c contacts, nb samples of the bridge window, m modes)
    ----------
    out : (3d + c, P, n) float
        Written: vehicle displacements, velocities, accelerations (d each) and the
        bridge displacement under each contact [m] (0 off the window) per sample.
    x0 : (P, 2d)
        Displacements and velocities ``[u, v]`` at sample 0 (the accelerations
        follow from the equation of motion on the road).
    road : (P, n, c)
        Road elevation under each contact [m].
    dt : float
        Time step [s].
    vehicle_of : (P,) int
        Vehicle of each pass (index into the vehicle arrays).
    mass, damping, kinv : (V, d, d)
        ``M``, ``C`` and ``K_hat^-1`` of the vehicle's Newmark step.
    bmat : (V, d, c)
        ``K_hat^-1 T^T k_t``: displacement per unit contact displacement.
    tmap : (V, c, d)
        Tyre map ``T``.
    kt, static_load : (V, c)
        Tyre stiffness [N m-1] and static contact load [N] per contact.
    gam : (V, c, c)
        ``k_t T bmat - diag(k_t)``.
    stiffness, minv : (V, d, d)
        ``K`` and ``M^-1``.
    lam, vec, vinv, g0, g1 : complex (V, 2d), (V, 2d, 2d), (V, 2d, 2d), (V, 2d, d)
        The vehicle's diagonalised Newmark step on the rigid road
        (:class:`bdpd.newmark.LTIIntegrator`): ``y = vinv [u, v]``, ``y[k+1] = lam
        y[k] + g0 f[k] + g1 f[k+1]`` for the load ``f = T^T k_t p`` on the DOFs.
    path_of : (P,) int
        Wheel path of each pass (index into the bridge arrays).
    first : int
        First sample of the bridge window (the window is ``first .. first + nb``).
    phi : (U, nb, c, m)
        Mode shapes under each contact in the window (0 for a contact off the bridge).
    flex : (U, nb, c, c)
        ``G``: displacement under contact i per unit force at contact j within the
        same step [m N-1].
    stepw : (U, 2, 3, m), h0 : (U, 2, m)
        Modal Newmark step ``[q, q'][k+1] = stepw @ [q, q', Q][k] + h0 Q[k+1]``.
    """
    n_pass = out.shape[1]
    n = out.shape[2]
    d = mass.shape[1]
    c = kt.shape[1]
    nb = phi.shape[1]
    m = phi.shape[3]
    ns = 2 * d
    a0c = 4.0 / dt**2
    a1c = 2.0 / dt
    a2c = 4.0 / dt
    u = np.empty(d)
    v = np.empty(d)
    a = np.empty(d)
    u1 = np.empty(d)
    hv = np.empty(d)
    fprev = np.empty(d)  # load on the DOFs at the previous sample
    fnext = np.empty(d)
    y = np.empty(ns, dtype=np.complex128)
    what = np.empty(c)
    force = np.empty(c)
    pc = np.empty(c)
    amat = np.empty((c, c))
    q = np.empty(m)
    qd = np.empty(m)
    qf = np.empty(m)
    qh = np.empty(m)
    qdh = np.empty(m)
    for ip in range(n_pass):
        iv = vehicle_of[ip]
        ig = path_of[ip]
        for i in range(d):
            u[i] = x0[ip, i]
            v[i] = x0[ip, d + i]
        for i in range(d):
            s = 0.0
            for ic in range(c):
                s += tmap[iv, ic, i] * kt[iv, ic] * road[ip, 0, ic]
            fprev[i] = s
        for i in range(d):  # a = M^-1 (f - C v - K u) at the first sample
            s = 0.0
            for jj in range(d):
                r_ = fprev[jj]
                for ll in range(d):
                    r_ -= damping[iv, jj, ll] * v[ll] + stiffness[iv, jj, ll] * u[ll]
                s += minv[iv, i, jj] * r_
            a[i] = s
        for i in range(d):
            out[i, ip, 0] = u[i]
            out[d + i, ip, 0] = v[i]
            out[2 * d + i, ip, 0] = a[i]
        for i in range(c):
            out[3 * d + i, ip, 0] = 0.0
        eigen = False  # whether y holds the state (off the bridge window)
        for i in range(m):
            q[i] = 0.0
            qd[i] = 0.0
            qf[i] = 0.0
        if first == 0 and nb > 0:  # the bridge at rest under the initial load
            for ic in range(c):
                s = 0.0
                for i in range(d):
                    s += tmap[iv, ic, i] * u[i]
                force[ic] = -static_load[iv, ic] + kt[iv, ic] * (s - road[ip, 0, ic])
            for i in range(m):
                s = 0.0
                for ic in range(c):
                    s += phi[ig, 0, ic, i] * force[ic]
                qf[i] = s
                q[i] = h0[ig, 0, i] * s
                qd[i] = h0[ig, 1, i] * s
        for k in range(1, n):
            j = k - first
            if j < 0 or j >= nb:
                # off the bridge: the vehicle on the rigid road, by its eigen-components
                if not eigen:
                    for jj in range(ns):
                        s = 0.0j
                        for i in range(d):
                            s += vinv[iv, jj, i] * u[i] + vinv[iv, jj, d + i] * v[i]
                        y[jj] = s
                    eigen = True
                for i in range(d):
                    s = 0.0
                    for ic in range(c):
                        s += tmap[iv, ic, i] * kt[iv, ic] * road[ip, k, ic]
                    fnext[i] = s
                for jj in range(ns):
                    s = lam[iv, jj] * y[jj]
                    for i in range(d):
                        s += g0[iv, jj, i] * fprev[i] + g1[iv, jj, i] * fnext[i]
                    y[jj] = s
                for i in range(d):
                    su = 0.0
                    sv = 0.0
                    for jj in range(ns):
                        su += (vec[iv, i, jj] * y[jj]).real
                        sv += (vec[iv, d + i, jj] * y[jj]).real
                    u[i] = su
                    v[i] = sv
                for i in range(d):  # a = M^-1 (f - C v - K u)
                    s = 0.0
                    for jj in range(d):
                        r_ = fnext[jj]
                        for ll in range(d):
                            r_ -= (
                                damping[iv, jj, ll] * v[ll]
                                + stiffness[iv, jj, ll] * u[ll]
                            )
                        s += minv[iv, i, jj] * r_
                    a[i] = s
                for i in range(d):
                    out[i, ip, k] = u[i]
                    out[d + i, ip, k] = v[i]
                    out[2 * d + i, ip, k] = a[i]
                    fprev[i] = fnext[i]
                for ic in range(c):
                    out[3 * d + ic, ip, k] = 0.0
                continue
            eigen = False
            # vehicle: history part of the step, u_hat = K_hat^-1 (M (..) + C (..))
            for i in range(d):
                s = 0.0
                for jj in range(d):
                    s += mass[iv, i, jj] * (a0c * u[jj] + a2c * v[jj] + a[jj])
                    s += damping[iv, i, jj] * (a1c * u[jj] + v[jj])
                hv[i] = s
            for i in range(d):
                s = 0.0
                for jj in range(d):
                    s += kinv[iv, i, jj] * hv[jj]
                u1[i] = s
            for i in range(m):  # predicted modal state
                qh[i] = (
                    stepw[ig, 0, 0, i] * q[i]
                    + stepw[ig, 0, 1, i] * qd[i]
                    + stepw[ig, 0, 2, i] * qf[i]
                )
                qdh[i] = (
                    stepw[ig, 1, 0, i] * q[i]
                    + stepw[ig, 1, 1, i] * qd[i]
                    + stepw[ig, 1, 2, i] * qf[i]
                )
            for ic in range(c):
                s = 0.0
                for i in range(m):
                    s += phi[ig, j, ic, i] * qh[i]
                what[ic] = s
            for ic in range(c):  # contact forces: (I - gam G) F = rhs
                s = 0.0
                for i in range(d):
                    s += tmap[iv, ic, i] * u1[i]
                rhs = -static_load[iv, ic] + kt[iv, ic] * s
                for jc in range(c):
                    rhs += gam[iv, ic, jc] * (road[ip, k, jc] + what[jc])
                force[ic] = rhs
            for ic in range(c):
                for jc in range(c):
                    s = 0.0
                    for lc in range(c):
                        s += gam[iv, ic, lc] * flex[ig, j, lc, jc]
                    amat[ic, jc] = (1.0 if ic == jc else 0.0) - s
            if c == 1:
                force[0] = force[0] / amat[0, 0]
            else:
                _solve_small(amat, force)
            for ic in range(c):
                s = what[ic]
                for jc in range(c):
                    s += flex[ig, j, ic, jc] * force[jc]
                out[3 * d + ic, ip, k] = s
                pc[ic] = road[ip, k, ic] + s
            for i in range(d):
                s = u1[i]
                for ic in range(c):
                    s += bmat[iv, i, ic] * pc[ic]
                du = s - u[i]
                a[i] = a0c * du - a2c * v[i] - a[i]
                v[i] = a1c * du - v[i]
                u[i] = s
                out[i, ip, k] = u[i]
                out[d + i, ip, k] = v[i]
                out[2 * d + i, ip, k] = a[i]
                s = 0.0
                for ic in range(c):
                    s += tmap[iv, ic, i] * kt[iv, ic] * pc[ic]
                fprev[i] = s
            for i in range(m):
                s = 0.0
                for ic in range(c):
                    s += phi[ig, j, ic, i] * force[ic]
                qf[i] = s
                q[i] = qh[i] + h0[ig, 0, i] * s
                qd[i] = qdh[i] + h0[ig, 1, i] * s


def vehicle_step(m, c, k, tyre_map, kt, static_load, dt) -> tuple:
    """Arrays of one linear vehicle for :func:`coupled_passes` (its vehicle arguments,
    in order).

    ``m, c, k`` (d x d) the vehicle on rigid ground (tyre springs included),
    ``tyre_map`` (c x d), ``kt`` and ``static_load`` (c,) [N m-1, N].
    """
    from bdpd.newmark import integrator

    a0c, a1c = 4.0 / dt**2, 2.0 / dt
    m, c, k = (np.asarray(x, dtype=float) for x in (m, c, k))
    t = np.asarray(tyre_map, dtype=float)
    kt = np.asarray(kt, dtype=float)
    kinv = np.linalg.inv(k + a0c * m + a1c * c)
    bmat = kinv @ (t.T * kt)
    gam = kt[:, None] * (t @ bmat) - np.diag(kt)
    integ = integrator(m, c, k, dt)
    return (
        m,
        c,
        kinv,
        bmat,
        t,
        kt,
        np.asarray(static_load, dtype=float),
        gam,
        k,
        integ.minv,
        integ.lam.astype(complex),
        integ.vec.astype(complex),
        integ.vinv.astype(complex),
        integ.g0.astype(complex),
        integ.g1.astype(complex),
    )


__all__ = ["coupled_passes", "vehicle_step"]
