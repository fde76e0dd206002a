"""Solvers of :mod:`bdpd.vbi.axles`: the coupled step-by-step Newmark solution and the
paper's whole-history iteration, for any linear vehicle with several axles."""

import numpy as np
import scipy.signal

from bdpd.vbi.single import converged
from bdpd.vehicle.linear import LinearVehicle


def _tyre_load(lin: LinearVehicle, p: np.ndarray, pd: np.ndarray) -> np.ndarray:
    return (lin.tyre_stiffness * p + lin.tyre_damping * pd) @ lin.tyre_map


def _contact_force(lin, u, v, p, pd):
    t = lin.tyre_map
    return (
        -lin.static_loads
        + lin.tyre_stiffness * (u @ t.T - p)
        + lin.tyre_damping * (v @ t.T - pd)
    )


def _under(cross, q, qd, force):
    """Bridge displacement and rate under each axle (N, axles) from the modal state."""
    s, na = cross.start, cross.axles
    w = np.zeros((cross.steps, na))
    wr = np.zeros_like(w)
    under = np.einsum("nim,nm->ni", cross.rows, q)
    w[s:] = under[:, :na]
    wr[s:] = np.einsum("nim,nm->ni", cross.shapes, qd) + under[:, na:]
    if cross.residual is not None:
        w[s:] += np.einsum("nij,nj->ni", cross.residual, force[s:])
    return w, wr


def _coupled(cross, lin, integ, r, rd, u0, v0, damped):
    """Monolithic Newmark solution step by step (VBI-2D's Coupled procedure), by the
    compiled kernel :func:`bdpd.vbi.kernels.coupled_passes` (a batch of one pass):
    the vehicle on the rigid road until the first axle arrives, then the coupled step
    with the axles' cross-flexibility (and, with tyre damping, their contact rates:
    the bridge's modal velocity and the speed times the mode shapes' slopes under
    each axle). ``integ`` is unused (the kernel diagonalises the same step).

    Returns u, v, a (N, dofs), the contact forces (N, axles) and the modal state q,
    q' (window samples, modes).
    """
    from bdpd.vbi.kernels import coupled_passes, vehicle_step  # lazy: numba

    del integ, damped  # without tyre damping the rate terms vanish exactly
    m, c, k = lin.full_matrices()
    na, nv = lin.axles, lin.dofs
    arrays = vehicle_step(
        m,
        c,
        k,
        lin.tyre_map,
        lin.tyre_stiffness,
        lin.static_loads,
        cross.dt,
        ct=lin.tyre_damping,
    )
    w, h0 = cross.step
    n_s, s = cross.steps, cross.start
    out = np.empty((3 * nv + na, 1, n_s))
    force = np.empty((1, n_s, na))
    modal = np.empty((1, n_s - s, 2, w.shape[2]))
    coupled_passes(
        out,
        force,
        modal,
        np.concatenate([u0, v0])[None],
        np.ascontiguousarray(np.hstack([r, rd]))[None],
        cross.dt,
        np.zeros(1, dtype=np.int64),
        *(np.ascontiguousarray(x[None]) for x in arrays),
        np.zeros(1, dtype=np.int64),
        s,
        np.ascontiguousarray(cross.rows[None]),
        np.ascontiguousarray(np.concatenate([cross.gu, cross.gd], axis=1)[None]),
        np.ascontiguousarray(
            np.any(cross.rows != 0.0, axis=2).reshape(1, -1, 2, na).any(axis=2)
        ),
        np.ascontiguousarray(w[None]),
        np.ascontiguousarray(h0[None]),
        True,
    )
    u, v, a = (out[i * nv : (i + 1) * nv, 0].T for i in range(3))
    return u, v, a, force[0], modal[0, :, 0], modal[0, :, 1]


def _iterative(cross, lin, integ, r, rd, u0, v0, tol, max_iterations):
    """The paper's whole-history iteration (§3, Fig. 3) with several axles."""
    s = cross.start
    hu, hv = cross.impulse
    nw = cross.steps - s
    shapes = cross.shapes
    w = np.zeros_like(r)
    wr = np.zeros_like(r)

    def vehicle(w, wr):
        p, pd = r + w, rd + wr
        u, v, a = integ.response(_tyre_load(lin, p, pd), u0, v0)
        return u, v, a, _contact_force(lin, u, v, p, pd)

    iterations = 0
    while True:
        u, v, a, force = vehicle(w, wr)
        modal = np.einsum("nim,ni->nm", shapes, force[s:])
        q = scipy.signal.fftconvolve(hu, modal, axes=0)[:nw]
        qd = scipy.signal.fftconvolve(hv, modal, axes=0)[:nw]
        w_new, wr = _under(cross, q, qd, force)
        iterations += 1
        done = converged(w_new, w, iterations, tol=tol, max_iterations=max_iterations)
        w = w_new
        if done:
            break
    # the reported vehicle response is the one on the reported w (as the single-contact
    # solver); the probe follows from the final forces
    u, v, a, force = vehicle(w, wr)
    modal = np.einsum("nim,ni->nm", shapes, force[s:])
    q = scipy.signal.fftconvolve(hu, modal, axes=0)[:nw]
    return u, v, a, force, w, wr, q, iterations
