"""Compiled loops (numba) of the batched passes and their post-processing.

The coupled vehicle-bridge recurrence is a scalar recurrence per time step: ~20 modal
updates and a few vehicle terms. In numpy each of its ~45 operations per step is a
call on an array of passes x modes whose cost is the call, not the arithmetic (README
"How it is fast": ~0.25 ms of CPU per pass in the loop against ~1.5e5 floating-point
operations), so the loops are compiled with numba (``njit(cache=True)``, IEEE
semantics: no ``fastmath``, so a pass gives the same bits whatever else is
compiled or batched).

:func:`coupled_passes` is written for any linear vehicle with ``d`` DOFs and ``c``
tyre contacts on a bridge in modal coordinates, with the wheel positions any sequence
(they enter only through the mode shapes sampled under each contact per step):

* vehicle (Newmark average acceleration, as :func:`bdpd.vbi.single._coupled`):
  ``K_hat u[n+1] = M (a0 u + a2 v + a)[n] + C (a1 u + v)[n] + T^T (k_t p + c_t
  p')[n+1]`` with ``p`` the contact displacement (road + bridge under the contact),
  ``p'`` its rate, ``T`` (c x d) the tyre map, ``k_t``, ``c_t`` the tyre stiffnesses
  and dampers; contact force on the bridge ``F = -P + k_t (T u - p) + c_t (T v -
  p')`` (``P`` the static axle loads, up positive);
* bridge (each mode's Newmark step, :func:`bdpd.vbi.path.modal_step`): the predicted
  modal state ``q_hat = W [q, q', Q][n]``, the displacement and rate under the
  contacts ``[w, w'] = [Phi q_hat, Phi q'_hat + v Phi' q_hat] + G F[n+1]`` with ``G``
  (2c x c) the displacement and rate under each contact per unit force at each
  contact within the step (``Phi h0 Phi^T`` plus the static flexibility of the modes
  left out); so each step solves the c x c system ``(I - gam G) F = F_hat + gam (r +
  w_hat)`` (``gam``: contact force per unit contact displacement and rate);
* off the bridge (approach, run-out) the vehicle on the rigid road, by the real form
  of its diagonalised Newmark step (as :class:`bdpd.newmark.LTIIntegrator`).

:func:`quarter_car_passes` is the same for the quarter car, written out in scalars;
:func:`quarter_car_ap` the quarter car's inversion; :class:`GridSpline` the spline of
:func:`bdpd.difference.on_grid` for many passes at the same positions.

Passes are the outermost loop and each is computed from its own inputs only, in a
fixed order of operations: a pass's result is bit-for-bit independent of the other
passes of the call (batch invariance by construction).

Numba caches the compiled code in ``NUMBA_CACHE_DIR`` if set, else next to this file
(``__pycache__``) where that is writable, else in numba's per-user cache directory:
set ``NUMBA_CACHE_DIR`` to a writable shared directory on a cluster or for a
read-only install so that jobs do not compile again (README "How it is fast").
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
    force_out,
    modal_out,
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
    zin,
    zstep,
    e0,
    e1,
    zout,
    pout,
    zpair,
    stiffness,
    path_of,
    first,
    phi,
    flex,
    on,
    stepw,
    h0,
    rest_start,
):  # pragma: no cover - compiled
    """Coupled Newmark passes of linear vehicles over modal bridges, pass by pass.

    Parameters (P passes, V distinct vehicles, U distinct wheel paths, n samples, d
    vehicle DOFs, c contacts, nb samples of the bridge window, m modes)
    ----------
    out : (3d + c, P, n) float
        Written: vehicle displacements, velocities, accelerations (d each) and the
        bridge displacement under each contact [m] (0 off the window) per sample.
    force_out : (P, n, c)
        Written: contact forces on the bridge [N] (negative: compression).
    modal_out : (P, nb, 2, m)
        Written: modal displacements and velocities in the window.
    x0 : (P, 2d)
        Displacements and velocities ``[u, v]`` at sample 0 (the accelerations
        follow from the equation of motion on the road).
    road : (P, n, 2c)
        Road elevation [m] and its rate [m s-1] under each contact.
    dt : float
        Time step [s].
    vehicle_of : (P,) int
        Vehicle of each pass (index into the vehicle arrays, :func:`vehicle_step`).
    mass, damping, kinv : (V, d, d)
        ``M``, ``C`` and ``K_hat^-1`` of the vehicle's Newmark step.
    bmat : (V, d, 2c)
        ``K_hat^-1 T^T [k_t, c_t]``: displacement per unit contact displacement and
        rate.
    tmap : (V, c, d)
        Tyre map ``T``.
    kt, static_load : (V, 2c), (V, c)
        Tyre stiffness [N m-1] and damping [N s m-1] per contact; static contact load
        [N].
    gam : (V, c, 2c)
        Contact force per unit contact displacement and rate within the step.
    zin, zstep, e0, e1, zout, pout : (V, 2d, 2d), (V, 2d, 2d), (V, 2d, 2c),
        (V, 2d, 2c), (V, 3d, 2d), (V, 3d, 2c)
        The vehicle on the rigid road in the real form of its diagonalised Newmark
        step (:func:`vehicle_step`): ``z = zin [u, v]``, ``z[k+1] = zstep z[k] + e0
        rho[k] + e1 rho[k+1]``, ``[u, v, a][k] = zout z[k] + pout rho[k]``, with
        ``rho = [p, p']`` the contacts' displacements and rates.
    zpair : (V, 2d) int
        The state paired with each in ``zstep``'s 2 x 2 blocks (itself: a 1 x 1
        block); the other entries of ``zstep`` are zero.
    stiffness : (V, d, d)
        ``K`` (read by :func:`quarter_car_passes` only).
    path_of : (P,) int
        Wheel path of each pass (index into the bridge arrays).
    first : int
        First sample of the bridge window (the window is ``first .. first + nb``).
    phi : (U, nb, 2c, m)
        Mode shapes under each contact in the window (0 for a contact off the
        bridge), then the speed times their slopes (the convective part of the
        contact rate).
    flex : (U, nb, 2c, c)
        Displacement and rate under contact i per unit force at contact j within the
        same step (``Phi h0 Phi^T`` plus the static flexibility of the modes left out).
    on : (U, nb, c) bool
        Whether a contact's rows of ``phi`` are non-zero (the modal sums skip the
        others: the same sums, without their exact zeros).
    stepw : (U, 2, 3, m), h0 : (U, 2, m)
        Modal Newmark step ``[q, q'][k+1] = stepw @ [q, q', Q][k] + h0 Q[k+1]``.
    rest_start : bool
        With the window at sample 0: the bridge at rest there (``q = 0``, the
        convention of :mod:`bdpd.vbi.axles`) rather than displaced under the
        initial load (``q = h0 Q``, :mod:`bdpd.vbi.single`).
    """
    n_pass = out.shape[1]
    n = out.shape[2]
    d = mass.shape[1]
    c = tmap.shape[1]
    c2 = 2 * c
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
    v1 = np.empty(d)
    hv = np.empty(d)
    z = np.empty(ns)
    z1 = np.empty(ns)
    rho = np.empty(c2)  # contact displacements and rates at the previous sample
    what = np.empty(c2)
    force = np.empty(c)
    amat = np.empty((c, c))
    q = np.empty(m)
    qd = np.empty(m)
    qf = np.empty(m)
    qh = np.empty(m)
    qdh = np.empty(m)
    for ip in range(n_pass):
        iv = vehicle_of[ip]
        ig = path_of[ip]
        for i in range(ns):
            s = 0.0
            for jj in range(ns):
                s += zin[iv, i, jj] * x0[ip, jj]
            z[i] = s
        for ic in range(c2):
            rho[ic] = road[ip, 0, ic]
        for i in range(3 * d):  # [u, v] given, a from the equation of motion
            s = 0.0
            for jj in range(ns):
                s += zout[iv, i, jj] * z[jj]
            for ic in range(c2):
                s += pout[iv, i, ic] * rho[ic]
            out[i, ip, 0] = s
        for i in range(d):
            out[i, ip, 0] = u[i] = x0[ip, i]
            out[d + i, ip, 0] = v[i] = x0[ip, d + i]
            a[i] = out[2 * d + i, ip, 0]
        for ic in range(c):
            out[3 * d + ic, ip, 0] = 0.0
            s = 0.0
            sv = 0.0
            for i in range(d):
                s += tmap[iv, ic, i] * u[i]
                sv += tmap[iv, ic, i] * v[i]
            force[ic] = (
                -static_load[iv, ic]
                + kt[iv, ic] * (s - rho[ic])
                + kt[iv, c + ic] * (sv - rho[c + ic])
            )
            force_out[ip, 0, ic] = force[ic]
        eigen = True  # z holds the state (off the bridge window)
        for i in range(m):
            q[i] = 0.0
            qd[i] = 0.0
            qf[i] = 0.0
        if first == 0 and nb > 0:  # the initial load on the bridge
            for i in range(m):
                s = 0.0
                for ic in range(c):
                    s += phi[ig, 0, ic, i] * force[ic]
                qf[i] = s
                if not rest_start:
                    q[i] = h0[ig, 0, i] * s
                    qd[i] = h0[ig, 1, i] * s
                modal_out[ip, 0, 0, i] = q[i]
                modal_out[ip, 0, 1, i] = qd[i]
        for k in range(1, n):
            j = k - first
            if j < 0 or j >= nb:
                # off the bridge: the vehicle on the rigid road (its eigen-components)
                if not eigen:
                    for i in range(ns):
                        s = 0.0
                        for jj in range(d):
                            s += zin[iv, i, jj] * u[jj] + zin[iv, i, d + jj] * v[jj]
                        z[i] = s
                    eigen = True
                for i in range(ns):  # zstep is block diagonal: 1x1 and 2x2 blocks
                    jp = zpair[iv, i]
                    if jp < i:
                        s = zstep[iv, i, jp] * z[jp] + zstep[iv, i, i] * z[i]
                    elif jp > i:
                        s = zstep[iv, i, i] * z[i] + zstep[iv, i, jp] * z[jp]
                    else:
                        s = zstep[iv, i, i] * z[i]
                    for ic in range(c2):
                        s += e0[iv, i, ic] * rho[ic] + e1[iv, i, ic] * road[ip, k, ic]
                    z1[i] = s
                for i in range(ns):
                    z[i] = z1[i]
                for ic in range(c2):
                    rho[ic] = road[ip, k, ic]
                for ic in range(c):
                    out[3 * d + ic, ip, k] = 0.0
                for i in range(3 * d):
                    s = 0.0
                    for jj in range(ns):
                        s += zout[iv, i, jj] * z[jj]
                    for ic in range(c2):
                        s += pout[iv, i, ic] * rho[ic]
                    out[i, ip, k] = s
                for i in range(d):
                    u[i] = out[i, ip, k]
                    v[i] = out[d + i, ip, k]
                    a[i] = out[2 * d + i, ip, k]
                for ic in range(c):
                    s = 0.0
                    sv = 0.0
                    for i in range(d):
                        s += tmap[iv, ic, i] * u[i]
                        sv += tmap[iv, ic, i] * v[i]
                    force_out[ip, k, ic] = (
                        -static_load[iv, ic]
                        + kt[iv, ic] * (s - rho[ic])
                        + kt[iv, c + ic] * (sv - rho[c + ic])
                    )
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
                v1[i] = a1c * (s - u[i]) - v[i]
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
            for ic in range(c):  # predicted contact displacement and rate
                s = 0.0
                sr = 0.0
                if on[ig, j, ic]:  # (a contact off the bridge has zero rows)
                    for i in range(m):
                        s += phi[ig, j, ic, i] * qh[i]
                        sr += phi[ig, j, ic, i] * qdh[i] + phi[ig, j, c + ic, i] * qh[i]
                what[ic] = s
                what[c + ic] = sr
            for ic in range(c):  # contact forces: (I - gam G) F = rhs
                s = 0.0
                sv = 0.0
                for i in range(d):
                    s += tmap[iv, ic, i] * u1[i]
                    sv += tmap[iv, ic, i] * v1[i]
                rhs = -static_load[iv, ic] + kt[iv, ic] * s + kt[iv, c + ic] * sv
                for jc in range(c2):
                    rhs += gam[iv, ic, jc] * (road[ip, k, jc] + what[jc])
                force[ic] = rhs
            for ic in range(c):
                for jc in range(c):
                    s = 0.0
                    for lc in range(c2):
                        s += gam[iv, ic, lc] * flex[ig, j, lc, jc]
                    amat[ic, jc] = (1.0 if ic == jc else 0.0) - s
            if c == 1:
                force[0] = force[0] / amat[0, 0]
            else:
                _solve_small(amat, force)
            for ic in range(c2):
                s = what[ic]
                for jc in range(c):
                    s += flex[ig, j, ic, jc] * force[jc]
                if ic < c:
                    out[3 * d + ic, ip, k] = s
                rho[ic] = road[ip, k, ic] + s
            for ic in range(c):
                force_out[ip, k, ic] = force[ic]
            for i in range(d):
                s = u1[i]
                for ic in range(c2):
                    s += bmat[iv, i, ic] * rho[ic]
                du = s - u[i]
                a[i] = a0c * du - a2c * v[i] - a[i]
                v[i] = a1c * du - v[i]
                u[i] = s
                out[i, ip, k] = u[i]
                out[d + i, ip, k] = v[i]
                out[2 * d + i, ip, k] = a[i]
            for i in range(m):
                qf[i] = 0.0
            for ic in range(c):
                if on[ig, j, ic]:
                    fc = force[ic]
                    for i in range(m):
                        qf[i] += phi[ig, j, ic, i] * fc
            for i in range(m):
                s = qf[i]
                q[i] = qh[i] + h0[ig, 0, i] * s
                qd[i] = qdh[i] + h0[ig, 1, i] * s
                modal_out[ip, j, 0, i] = q[i]
                modal_out[ip, j, 1, i] = qd[i]


@numba.njit(cache=True)
def quarter_car_passes(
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
    zin,
    zstep,
    e0,
    e1,
    zout,
    pout,
    zpair,
    stiffness,
    path_of,
    first,
    phi,
    flex,
    stepw,
    h0,
    flags,
):  # pragma: no cover - compiled
    """:func:`coupled_passes` of the quarter car (:class:`bdpd.vehicle.QuarterCar`:
    body and axle, diagonal mass matrix, the suspension damper between them, the tyre
    under the axle), written out in scalars: ~3x faster than the general loops over
    DOFs and contacts, whose sizes the compiler does not know. On the bridge it is
    the step of :func:`bdpd.vbi.single._coupled` operation for operation, so that it
    differs from the influence-matrix solver only in the order of the modal sums.
    Arguments as :func:`coupled_passes`, and ``flags`` (2, P), written: per pass 0
    if every output is finite (else NaN), and 1 if the tyre force ``-P + k_t (u_a -
    r - w)`` is tensile at some sample (contact lost; else 0), the expression of
    :meth:`bdpd.vbi.batch.BatchPasses.contact_force`."""
    n_pass = out.shape[1]
    n = out.shape[2]
    nb = phi.shape[1]
    m = phi.shape[3]
    a0c = 4.0 / dt**2
    a1c = 2.0 / dt
    a2c = 4.0 / dt
    q = np.empty(m)
    qd = np.empty(m)
    qf = np.empty(m)
    qh = np.empty(m)
    qdh = np.empty(m)
    for ip in range(n_pass):
        iv = vehicle_of[ip]
        ig = path_of[ip]
        mb, ms, cb = mass[iv, 0, 0], mass[iv, 1, 1], damping[iv, 0, 0]
        c00, c01 = damping[iv, 0, 0], damping[iv, 0, 1]
        c10, c11 = damping[iv, 1, 0], damping[iv, 1, 1]
        s00, s01 = stiffness[iv, 0, 0], stiffness[iv, 0, 1]
        s10, s11 = stiffness[iv, 1, 0], stiffness[iv, 1, 1]
        k00, k01 = kinv[iv, 0, 0], kinv[iv, 0, 1]
        k10, k11 = kinv[iv, 1, 0], kinv[iv, 1, 1]
        kt0, p0 = kt[iv, 0], static_load[iv, 0]
        t0, t1 = tmap[iv, 0, 0], tmap[iv, 0, 1]
        kap_b, kap_a = kt0 * k01, kt0 * k11
        kam = kap_a - 1.0
        zs = zstep[iv].copy()
        ze0 = e0[iv, :, 0].copy()
        ze1 = e1[iv, :, 0].copy()
        zo = zout[iv].copy()
        po = pout[iv, :, 0].copy()
        zi = zin[iv].copy()
        # the first sample: [u, v] given, a from the equation of motion
        ub, ua, vb, va = x0[ip, 0], x0[ip, 1], x0[ip, 2], x0[ip, 3]
        y0 = zi[0, 0] * ub + zi[0, 1] * ua + zi[0, 2] * vb + zi[0, 3] * va
        y1 = zi[1, 0] * ub + zi[1, 1] * ua + zi[1, 2] * vb + zi[1, 3] * va
        y2 = zi[2, 0] * ub + zi[2, 1] * ua + zi[2, 2] * vb + zi[2, 3] * va
        y3 = zi[3, 0] * ub + zi[3, 1] * ua + zi[3, 2] * vb + zi[3, 3] * va
        pprev = road[ip, 0, 0]
        ab = (
            zo[4, 0] * y0
            + zo[4, 1] * y1
            + zo[4, 2] * y2
            + zo[4, 3] * y3
            + po[4] * pprev
        )
        aa = (
            zo[5, 0] * y0
            + zo[5, 1] * y1
            + zo[5, 2] * y2
            + zo[5, 3] * y3
            + po[5] * pprev
        )
        out[0, ip, 0] = ub
        out[1, ip, 0] = ua
        out[2, ip, 0] = vb
        out[3, ip, 0] = va
        out[4, ip, 0] = ab
        out[5, ip, 0] = aa
        out[6, ip, 0] = 0.0
        eigen = True
        chk = (ub + ua + vb + va + ab + aa) * 0.0  # NaN once anything is not finite
        lost = -p0 + kt0 * ((ua - pprev) - 0.0) > 0.0
        for i in range(m):
            q[i] = 0.0
            qd[i] = 0.0
            qf[i] = 0.0
        if first == 0 and nb > 0:  # the bridge at rest under the initial load
            f = -p0 + kt0 * (t0 * ub + t1 * ua - road[ip, 0, 0])
            for i in range(m):
                s = phi[ig, 0, 0, i] * f
                qf[i] = s
                q[i] = h0[ig, 0, i] * s
                qd[i] = h0[ig, 1, i] * s
        for k in range(1, n):
            j = k - first
            rk = road[ip, k, 0]
            if j < 0 or j >= nb:  # off the bridge: the rigid road
                if not eigen:
                    y0 = zi[0, 0] * ub + zi[0, 1] * ua + zi[0, 2] * vb + zi[0, 3] * va
                    y1 = zi[1, 0] * ub + zi[1, 1] * ua + zi[1, 2] * vb + zi[1, 3] * va
                    y2 = zi[2, 0] * ub + zi[2, 1] * ua + zi[2, 2] * vb + zi[2, 3] * va
                    y3 = zi[3, 0] * ub + zi[3, 1] * ua + zi[3, 2] * vb + zi[3, 3] * va
                    eigen = True
                n0 = zs[0, 0] * y0 + zs[0, 1] * y1 + zs[0, 2] * y2 + zs[0, 3] * y3
                n1 = zs[1, 0] * y0 + zs[1, 1] * y1 + zs[1, 2] * y2 + zs[1, 3] * y3
                n2 = zs[2, 0] * y0 + zs[2, 1] * y1 + zs[2, 2] * y2 + zs[2, 3] * y3
                n3 = zs[3, 0] * y0 + zs[3, 1] * y1 + zs[3, 2] * y2 + zs[3, 3] * y3
                y0 = n0 + (ze0[0] * pprev + ze1[0] * rk)
                y1 = n1 + (ze0[1] * pprev + ze1[1] * rk)
                y2 = n2 + (ze0[2] * pprev + ze1[2] * rk)
                y3 = n3 + (ze0[3] * pprev + ze1[3] * rk)
                pprev = rk
                ub = (
                    zo[0, 0] * y0
                    + zo[0, 1] * y1
                    + zo[0, 2] * y2
                    + zo[0, 3] * y3
                    + po[0] * rk
                )
                ua = (
                    zo[1, 0] * y0
                    + zo[1, 1] * y1
                    + zo[1, 2] * y2
                    + zo[1, 3] * y3
                    + po[1] * rk
                )
                vb = (
                    zo[2, 0] * y0
                    + zo[2, 1] * y1
                    + zo[2, 2] * y2
                    + zo[2, 3] * y3
                    + po[2] * rk
                )
                va = (
                    zo[3, 0] * y0
                    + zo[3, 1] * y1
                    + zo[3, 2] * y2
                    + zo[3, 3] * y3
                    + po[3] * rk
                )
                ab = (
                    zo[4, 0] * y0
                    + zo[4, 1] * y1
                    + zo[4, 2] * y2
                    + zo[4, 3] * y3
                    + po[4] * rk
                )
                aa = (
                    zo[5, 0] * y0
                    + zo[5, 1] * y1
                    + zo[5, 2] * y2
                    + zo[5, 3] * y3
                    + po[5] * rk
                )
                out[0, ip, k] = ub
                out[1, ip, k] = ua
                out[2, ip, k] = vb
                out[3, ip, k] = va
                out[4, ip, k] = ab
                out[5, ip, k] = aa
                out[6, ip, k] = 0.0
                chk += (ub + ua + vb + va + ab + aa) * 0.0
                lost = lost or -p0 + kt0 * ((ua - rk) - 0.0) > 0.0
                continue
            eigen = False
            # the step of bdpd.vbi.single._coupled, operation for operation (a
            # diagonal mass matrix, the suspension damper between body and axle)
            hc = cb * (a1c * (ub - ua) + (vb - va))
            hb = mb * (a0c * ub + a2c * vb + ab) + hc
            ha = ms * (a0c * ua + a2c * va + aa) - hc
            ub0 = k00 * hb + k01 * ha
            ua0 = k10 * hb + k11 * ha
            what = 0.0
            for i in range(m):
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
                what += phi[ig, j, 0, i] * qh[i]
            g = flex[ig, j, 0, 0]
            w = (what + g * (-p0 + kt0 * (ua0 + kam * rk))) / (1.0 - g * kt0 * kam)
            out[6, ip, k] = w
            pprev = rk + w
            ub1 = ub0 + kap_b * pprev
            ua1 = ua0 + kap_a * pprev
            f = -p0 + kt0 * (ua1 - pprev)
            ab1 = a0c * (ub1 - ub) - a2c * vb - ab
            aa1 = a0c * (ua1 - ua) - a2c * va - aa
            vb = a1c * (ub1 - ub) - vb
            va = a1c * (ua1 - ua) - va
            ub, ua, ab, aa = ub1, ua1, ab1, aa1
            # the recorded accelerations from the equation of motion, M a = T^T k_t
            # p - C v - K u: equal to the recurrence's in exact arithmetic, without
            # its round-off walking from step to step (the step itself keeps the
            # recurrence, as bdpd.vbi.single._coupled)
            eb = -(c00 * vb + c01 * va) - (s00 * ub + s01 * ua)
            ea = kt0 * pprev - (c10 * vb + c11 * va) - (s10 * ub + s11 * ua)
            ab_out = eb / mb
            aa_out = ea / ms
            chk += (ub + ua + vb + va + ab + aa + ab_out + aa_out + w) * 0.0
            lost = lost or -p0 + kt0 * ((ua - rk) - w) > 0.0
            out[0, ip, k] = ub
            out[1, ip, k] = ua
            out[2, ip, k] = vb
            out[3, ip, k] = va
            out[4, ip, k] = ab_out
            out[5, ip, k] = aa_out
            for i in range(m):
                s = phi[ig, j, 0, i] * f
                qf[i] = s
                q[i] = qh[i] + h0[ig, 0, i] * s
                qd[i] = qdh[i] + h0[ig, 1, i] * s
        flags[0, ip] = chk
        flags[1, ip] = 1.0 if lost else 0.0


def vehicle_step(m, c, k, tyre_map, kt, static_load, dt, *, ct=None) -> tuple:
    """Arrays of one linear vehicle for :func:`coupled_passes` (its vehicle arguments,
    in order; :func:`quarter_car_passes` reads the same arrays).

    ``m, c, k`` (d x d) the vehicle on rigid ground (tyre springs and dampers
    included), ``tyre_map`` (c x d), ``kt``, ``static_load`` and ``ct`` (c,) [N m-1,
    N, N s m-1; ``ct`` None: no tyre damping]. The rigid-road step is the
    diagonalised Newmark step of :class:`bdpd.newmark.LTIIntegrator` (``y = V^-1 [u,
    v]``, ``y[k+1] = lam y[k] + g0 f[k] + g1 f[k+1]``, the load ``f = T^T (k_t p +
    c_t p')``) in real form: a real eigenvalue's component is one real state, a
    conjugate pair's is the real and imaginary part of one of them (the other is its
    conjugate, so ``Re(V y)`` takes it twice).
    """
    from bdpd.newmark import integrator

    a0c, a1c = 4.0 / dt**2, 2.0 / dt
    m, c, k = (np.asarray(x, dtype=float) for x in (m, c, k))
    t = np.asarray(tyre_map, dtype=float)
    kt = np.asarray(kt, dtype=float)
    ct = np.zeros_like(kt) if ct is None else np.asarray(ct, dtype=float)
    d, nc = m.shape[0], t.shape[0]
    kinv = np.linalg.inv(k + a0c * m + a1c * c)
    bmat = kinv @ np.hstack([t.T * kt, t.T * ct])  # (d, 2c)
    # F = -P + k_t (T u - p) + c_t (T v - p'), v = a1 (u - u_prev) - v_prev
    gam = (kt[:, None] + a1c * ct[:, None]) * (t @ bmat) - np.hstack(
        [np.diag(kt), np.diag(ct)]
    )
    integ = integrator(m, c, k, dt)
    load = np.hstack([t.T * kt, t.T * ct])  # (d, 2c): DOF loads per unit [p, p']
    minv = integ.minv
    # [u, v, a] from the components: a = M^-1 (f - K u - C v)
    rows = np.vstack([integ.vec, -minv @ np.hstack([k, c]) @ integ.vec])
    ge0, ge1 = integ.g0 @ load, integ.g1 @ load
    ns = 2 * d
    zin, zstep = np.zeros((ns, ns)), np.zeros((ns, ns))
    e0, e1 = np.zeros((ns, 2 * nc)), np.zeros((ns, 2 * nc))
    zout = np.zeros((3 * d, ns))
    s = 0
    for j, lam in enumerate(integ.lam):
        if lam.imag < 0 and integ._partner.count(j):  # the conjugate of another
            continue
        if integ._partner[j] is None:  # real eigenvalue: one real state
            zin[s], zstep[s, s] = integ.vinv[j].real, lam.real
            e0[s], e1[s], zout[:, s] = ge0[j].real, ge1[j].real, rows[:, j].real
            s += 1
            continue
        zin[s], zin[s + 1] = integ.vinv[j].real, integ.vinv[j].imag
        zstep[s, s] = zstep[s + 1, s + 1] = lam.real
        zstep[s, s + 1], zstep[s + 1, s] = -lam.imag, lam.imag
        e0[s], e0[s + 1] = ge0[j].real, ge0[j].imag
        e1[s], e1[s + 1] = ge1[j].real, ge1[j].imag
        zout[:, s], zout[:, s + 1] = 2.0 * rows[:, j].real, -2.0 * rows[:, j].imag
        s += 2
    if s != ns:
        raise ValueError(
            "the vehicle's Newmark step has an unpaired complex eigenvalue"
        )
    zpair = np.arange(ns)  # each state's partner in its 2 x 2 block of zstep
    for i in range(ns):
        for j in np.flatnonzero(zstep[i]):
            if j != i:
                zpair[i] = j
    pout = np.vstack([np.zeros((2 * d, 2 * nc)), minv @ load])
    return (
        m,
        c,
        kinv,
        bmat,
        t,
        np.concatenate([kt, ct]),
        np.asarray(static_load, dtype=float),
        gam,
        zin,
        zstep,
        e0,
        e1,
        zout,
        pout,
        zpair,
        k,
    )


# -- post-processing: the spline of bdpd.difference.on_grid, many rows at once ---------


@numba.njit(cache=True)
def _spline_rows(
    values, lo, dx, sub, inv_diag, sup, d0, d1, idx, t, out
):  # pragma: no cover
    """Not-a-knot cubic splines through ``values[:, lo:lo + n]`` at ``x`` spacings
    ``dx`` (n - 1,), evaluated at ``t`` (G,) past knot ``idx`` (G,): row by row.

    ``sub``, ``inv_diag``, ``sup`` are the tridiagonal system of the knot slopes after
    elimination (Thomas algorithm, no pivoting: the system is diagonally dominant
    from its second row on, and its first pivot equals the second row's entry), so
    that each row costs a forward and a back substitution.
    """
    n = dx.size + 1
    b = np.empty(n)
    slope = np.empty(n - 1)
    for r in range(values.shape[0]):
        for i in range(n - 1):
            slope[i] = (values[r, lo + i + 1] - values[r, lo + i]) / dx[i]
        b[0] = ((dx[0] + 2 * d0) * dx[1] * slope[0] + dx[0] ** 2 * slope[1]) / d0
        for i in range(1, n - 1):
            b[i] = 3 * (dx[i] * slope[i - 1] + dx[i - 1] * slope[i])
        b[n - 1] = (
            dx[n - 2] ** 2 * slope[n - 3]
            + (2 * d1 + dx[n - 2]) * dx[n - 3] * slope[n - 2]
        ) / d1
        for i in range(1, n):  # forward elimination
            b[i] -= sub[i] * b[i - 1]
        b[n - 1] *= inv_diag[n - 1]
        for i in range(n - 2, -1, -1):  # back substitution: b holds the slopes s
            b[i] = (b[i] - sup[i] * b[i + 1]) * inv_diag[i]
        for g in range(idx.size):
            i = idx[g]
            h = dx[i]
            tt = (b[i] + b[i + 1] - 2 * slope[i]) / h
            c0 = tt / h
            c1 = (slope[i] - b[i]) / h - tt
            x = t[g]
            out[r, g] = ((c0 * x + c1) * x + b[i]) * x + values[r, lo + i]


class GridSpline:
    """:func:`bdpd.difference.on_grid` of many passes sampled at the same positions.

    Prepared once for the positions ``x`` [m] and the ``grid`` (the checks of
    ``on_grid``, the window of :data:`bdpd.difference.SPLINE_MARGIN` samples around
    the grid, the factorised slope system), then ``spline(values)`` interpolates each
    row of ``values`` (R, len(x)) onto the grid: the same not-a-knot cubic spline as
    :class:`scipy.interpolate.CubicSpline` to round-off, each row independent of the
    others.
    """

    def __init__(self, x: np.ndarray, grid: np.ndarray) -> None:
        from bdpd import _checks
        from bdpd.difference import SPLINE_MARGIN

        x = _checks.finite_array("x", x)
        _checks.increasing("x", x)
        tol = 1e-6 * max(1.0, float(np.max(np.abs(grid))))
        if x.min() > grid[0] + tol or x.max() < grid[-1] - tol:
            raise ValueError(
                f"the pass covers x = [{x.min():g}, {x.max():g}] m, "
                f"not the bridge [{grid[0]:g}, {grid[-1]:g}] m"
            )
        lo = max(0, int(np.searchsorted(x, grid[0])) - SPLINE_MARGIN)
        hi = min(
            x.size, int(np.searchsorted(x, grid[-1], side="right")) + SPLINE_MARGIN
        )
        self.size, self.grid = x.size, grid
        self.x, self.lo, self.hi = x, lo, hi
        if hi - lo < 4:  # on_grid's line through too few samples
            self.dx = None
            return
        xs = x[lo:hi]
        n = xs.size
        dx = np.diff(xs)
        d0, d1 = xs[2] - xs[0], xs[-1] - xs[-3]
        diag = np.empty(n)
        sub = np.zeros(n)  # sub[i]: row i's sub-diagonal over the previous pivot
        sup = np.empty(n)
        diag[0], sup[0] = dx[1], d0
        diag[1:-1] = 2 * (dx[:-1] + dx[1:])
        sup[1:-1] = dx[:-1]
        low = np.empty(n)
        low[1:-1] = dx[1:]
        low[-1] = d1
        diag[-1], sup[-1] = dx[-2], 0.0
        piv = np.empty(n)
        piv[0] = diag[0]
        for i in range(1, n):
            sub[i] = low[i] / piv[i - 1]
            piv[i] = diag[i] - sub[i] * sup[i - 1]
        g = np.clip(grid, xs[0], xs[-1])
        idx = np.clip(np.searchsorted(xs, g, side="right") - 1, 0, n - 2)
        self.dx, self.d0, self.d1 = dx, float(d0), float(d1)
        self.sub, self.inv_diag, self.sup = sub, 1.0 / piv, sup
        self.idx, self.t = idx.astype(np.int64), g - xs[idx]

    def __call__(self, values: np.ndarray) -> np.ndarray:
        """(R, G) values on the grid of the rows of ``values`` (R, len(x))."""
        values = np.ascontiguousarray(values, dtype=float)
        if values.ndim != 2 or values.shape[1] != self.size:
            raise ValueError("values must have one row of len(x) samples per pass")
        if self.dx is None:
            lo, hi = self.lo, self.hi
            return np.array(
                [np.interp(self.grid, self.x[lo:hi], v[lo:hi]) for v in values]
            )
        out = np.empty((values.shape[0], self.grid.size))
        _spline_rows(
            values,
            self.lo,
            self.dx,
            self.sub,
            self.inv_diag,
            self.sup,
            self.d0,
            self.d1,
            self.idx,
            self.t,
            out,
        )
        return out


# -- the quarter car's inversion (bdpd.inversion.apparent_profile) ---------------------


@numba.njit(cache=True)
def quarter_car_ap(
    ab, aa, mb, ms, cb, kb, ks, dt, ub0, us0, vb0, vs0, out
):  # pragma: no cover
    """Apparent profile of :func:`bdpd.inversion.apparent_profile` into ``out`` (n,):
    its centre-of-gravity trapezoidal sums and the stroke oscillator of
    :func:`bdpd.inversion.oscillator_response` (its first step, then the recurrence
    in :func:`scipy.signal.lfilter`'s transposed direct form), operation for
    operation, in one compiled loop."""
    n = ab.size
    mt = mb + ms
    rb = mb / mt
    z0 = (mb * ub0 + ms * us0) / mt
    zd0 = (mb * vb0 + ms * vs0) / mt
    half_dt2 = 0.5 * dt**2
    # stroke oscillator: mu d'' + cb d' + kb d = -(mb/mt) f
    mass = mb * ms / mt
    u0 = ub0 - us0
    v0 = vb0 - vs0
    s_eff = mass + 0.5 * dt * cb + 0.25 * dt**2 * kb
    a1n = -(2.0 * mass - 0.5 * dt**2 * kb) / s_eff
    a2n = (mass - 0.5 * dt * cb + 0.25 * dt**2 * kb) / s_eff
    b0n = 0.25 * dt**2 / s_eff
    b1n = 2.0 * b0n
    fo_prev = 0.0
    d_prev = 0.0
    zf0 = 0.0
    zf1 = 0.0
    ssum = 0.0
    tsum = 0.0
    acc_prev = 0.0
    vel_prev = zd0
    for i in range(n):
        f = mb * ab[i] + ms * aa[i]
        acc = f / mt
        fo = -rb * f
        if i == 0:
            z = z0
            d = u0
        else:
            mean_acc = 0.5 * (acc_prev + acc)
            tsum += dt * vel_prev + half_dt2 * mean_acc
            z = z0 + tsum
            ssum += mean_acc
            vel_prev = zd0 + dt * ssum
            if i == 1:
                a0 = (fo_prev - cb * v0 - kb * u0) / mass
                a1 = (
                    fo
                    - kb * (u0 + dt * v0 + 0.25 * dt**2 * a0)
                    - cb * (v0 + 0.5 * dt * a0)
                ) / s_eff
                d = u0 + dt * v0 + 0.25 * dt**2 * (a0 + a1)
                zf0 = b1n * fo + b0n * fo_prev - a1n * d - a2n * d_prev
                zf1 = b0n * fo - a2n * d
            else:
                d = zf0 + b0n * fo
                zf0 = zf1 + fo * b1n - d * a1n
                zf1 = fo * b0n - d * a2n
        out[i] = (z - rb * d) + f / ks
        acc_prev = acc
        fo_prev = fo
        d_prev = d


__all__ = [
    "GridSpline",
    "coupled_passes",
    "quarter_car_ap",
    "quarter_car_passes",
    "vehicle_step",
]
