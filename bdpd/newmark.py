"""Newmark average-acceleration integration (beta = 1/4, gamma = 1/2).

Two forms of the same scheme:

* :func:`step_matrices` / :func:`lti_response`: a linear time-invariant system
  ``M u'' + C u' + K u = f(t)`` (``M`` invertible) written as the exact one-step
  recurrence of the Newmark scheme on the state ``s = [u, u']``,
  ``s[k+1] = A s[k] + B0 f[k] + B1 f[k+1]``. Diagonalising ``A`` turns it into
  independent first-order recurrences, run by :func:`scipy.signal.lfilter` in C: the
  whole history costs microseconds instead of a Python loop over time steps. This is
  exact (the same recurrence, re-associated), not an approximation.
* :func:`impulse_response`: the displacement response of uncoupled modal oscillators to
  a unit force at one step, used to build the bridge's influence matrix.

The accelerations satisfy the equation of motion at every step (``a[k] = M^-1 (f[k] -
C v[k] - K u[k])``), as in the Newmark scheme started from a consistent state.
"""

import functools

import numpy as np
import scipy.signal

BETA = 0.25
GAMMA = 0.5


def step_matrices(
    m: np.ndarray, c: np.ndarray, k: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One Newmark step as a linear map of the state and the loads.

    Parameters
    ----------
    m, c, k : ndarray (n, n)
        Mass, damping and stiffness matrices; ``m`` must be invertible.
    dt : float
        Time step [s].

    Returns
    -------
    a_mat, b0, b1 : ndarray
        ``(2n, 2n)``, ``(2n, n)``, ``(2n, n)`` with ``s[k+1] = a_mat s[k] + b0 f[k] +
        b1 f[k+1]``, ``s = [u, v]``.
    """
    n = m.shape[0]
    minv = np.linalg.inv(m)
    s_eff = m + GAMMA * dt * c + BETA * dt**2 * k
    s_inv = np.linalg.inv(s_eff)

    def step(u0, v0, f0, f1):
        a0 = minv @ (f0 - c @ v0 - k @ u0)
        a1 = s_inv @ (
            f1
            - k @ (u0 + dt * v0 + (0.5 - BETA) * dt**2 * a0)
            - c @ (v0 + (1 - GAMMA) * dt * a0)
        )
        u1 = u0 + dt * v0 + dt**2 * ((0.5 - BETA) * a0 + BETA * a1)
        v1 = v0 + dt * ((1 - GAMMA) * a0 + GAMMA * a1)
        return np.concatenate([u1, v1])

    eye, zero = np.eye(n), np.zeros((n, n))
    a_mat = np.column_stack(
        [step(eye[:, j], np.zeros(n), np.zeros(n), np.zeros(n)) for j in range(n)]
        + [step(np.zeros(n), eye[:, j], np.zeros(n), np.zeros(n)) for j in range(n)]
    )
    b0 = np.column_stack(
        [step(zero[:, j], zero[:, j], eye[:, j], zero[:, j]) for j in range(n)]
    )
    b1 = np.column_stack(
        [step(zero[:, j], zero[:, j], zero[:, j], eye[:, j]) for j in range(n)]
    )
    return a_mat, b0, b1


class LTIIntegrator:
    """Newmark integration of a fixed LTI system over whole load histories.

    Parameters
    ----------
    m, c, k : ndarray (n, n)
        System matrices (``m`` invertible, the step matrix diagonalisable: true for any
        system without a rigid-body mode).
    dt : float
        Time step [s].
    """

    def __init__(self, m: np.ndarray, c: np.ndarray, k: np.ndarray, dt: float) -> None:
        self.m, self.c, self.k, self.dt = m, c, k, dt
        self.minv = np.linalg.inv(m)
        a_mat, b0, b1 = step_matrices(m, c, k, dt)
        lam, vec = np.linalg.eig(a_mat)
        if np.linalg.cond(vec) > 1e8:
            raise ValueError(
                "Newmark step matrix is not diagonalisable (rigid-body mode?)"
            )
        self.lam = lam
        self.vec = vec
        self.vinv = np.linalg.inv(vec)
        self.g0 = self.vinv @ b0
        self.g1 = self.vinv @ b1
        self._partner = _conjugate_partners(lam)

    def response(
        self, f: np.ndarray, u0: np.ndarray, v0: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Displacements, velocities and accelerations for loads ``f`` (steps x n).

        ``f[0]`` is the load at the initial state ``(u0, v0)``.
        """
        f = np.asarray(f, dtype=float)
        n = self.m.shape[0]
        y0 = self.vinv @ np.concatenate([u0, v0])
        # real BLAS products (numpy's mixed real/complex matmul is slow)
        drive = (f[:-1] @ self.g0.real.T + f[1:] @ self.g1.real.T) + 1j * (
            f[:-1] @ self.g0.imag.T + f[1:] @ self.g1.imag.T
        )
        y = np.empty((2 * n, f.shape[0]), dtype=complex)
        y[:, 0] = y0
        done = set()
        for j in range(2 * n):
            if j in done:
                continue
            y[j, 1:], _ = scipy.signal.lfilter(
                [1.0], [1.0, -self.lam[j]], drive[:, j], zi=[self.lam[j] * y0[j]]
            )
            # the conjugate eigenvalue's component is the conjugate (real data)
            partner = self._partner[j]
            if partner is not None:
                y[partner] = np.conj(y[j])
                done.add(partner)
        y = y.T
        s = y.real @ self.vec.real.T - y.imag @ self.vec.imag.T
        s[0] = np.concatenate([u0, v0])  # exact, not through the eigenbasis
        u, v = s[:, :n], s[:, n:]
        a = (f - v @ self.c.T - u @ self.k.T) @ self.minv.T
        return u, v, a


def integrator(m: np.ndarray, c: np.ndarray, k: np.ndarray, dt: float) -> LTIIntegrator:
    """The :class:`LTIIntegrator` of ``(m, c, k, dt)``, shared between calls.

    Building one (an eigen-decomposition of the step matrix) costs more than a whole
    response; passes and inversions of the same vehicle reuse it. The integrator is
    never modified after construction, so sharing it changes no result.
    """
    m, c, k = (np.ascontiguousarray(a, dtype=float) for a in (m, c, k))
    return _integrator(m.shape, m.tobytes(), c.tobytes(), k.tobytes(), float(dt))


@functools.lru_cache(maxsize=256)
def _integrator(shape, m: bytes, c: bytes, k: bytes, dt: float) -> LTIIntegrator:
    def arr(b):
        return np.frombuffer(b, dtype=float).reshape(shape).copy()

    return LTIIntegrator(arr(m), arr(c), arr(k), dt)


def _conjugate_partners(lam: np.ndarray) -> list[int | None]:
    """For each eigenvalue, the index of its complex conjugate (None if real)."""
    partners: list[int | None] = [None] * lam.size
    for j in range(lam.size):
        if lam[j].imag > 0:
            i = int(np.argmin(np.abs(lam - np.conj(lam[j]))))
            partners[j] = i
    return partners


def modal_impulse_response(
    omega: np.ndarray, zeta: np.ndarray, dt: float, steps: int
) -> np.ndarray:
    """Newmark displacement response of unit modal oscillators to a unit step force.

    Each mode ``q'' + 2 zeta omega q' + omega^2 q = f`` starts at rest; ``f = 1`` at
    step 0 only. By linearity the response to any force history from rest is the
    discrete convolution ``q[k] = sum_i h[k - i] f[i]``.

    After the forced step the mode recurs freely on its 2 x 2 Newmark step matrix
    ``A``, so ``h`` obeys ``h[d+1] = tr(A) h[d] - det(A) h[d-1]`` for ``d >= 1``: the
    response of a second-order recursive filter, run by :func:`scipy.signal.lfilter`
    per mode from the first values of the recurrence.

    Returns
    -------
    ndarray (steps, m)
        ``h[d, j]`` for lags ``d = 0 .. steps-1``.
    """
    c = 2 * zeta * omega
    k = omega**2
    s_eff = 1 + GAMMA * dt * c + BETA * dt**2 * k

    def step(u, v, a):
        a1 = (
            -k * (u + dt * v + (0.5 - BETA) * dt**2 * a)
            - c * (v + (1 - GAMMA) * dt * a)
        ) / s_eff
        u1 = u + dt * v + dt**2 * ((0.5 - BETA) * a + BETA * a1)
        v1 = v + dt * ((1 - GAMMA) * a + GAMMA * a1)
        return u1, v1, a1

    a = 1.0 / s_eff  # the step that carries the unit force, from rest
    u, v = BETA * dt**2 * a, GAMMA * dt * a
    h = np.empty((steps, omega.size))
    h[0] = u
    if steps == 1:
        return h
    u1, v1, a1 = step(u, v, a)
    h[1] = u1
    if steps == 2:
        return h
    # free step matrix A (same for every free step): trace and determinant
    one, zero = np.ones_like(omega), np.zeros_like(omega)
    a11, a21, _ = step(one, zero, -k)
    a12, a22, _ = step(zero, one, -c)
    tr, det = a11 + a22, a11 * a22 - a12 * a21
    impulse = np.zeros(steps - 1)
    impulse[0] = 1.0
    for j in range(omega.size):
        # y[n] = tr y[n-1] - det y[n-2], y[0] = h[1], y[1] = A-step of s1
        y0 = h[1, j]
        y1 = a11[j] * u1[j] + a12[j] * v1[j]
        b = [y0, y1 - tr[j] * y0]
        h[1:, j] = scipy.signal.lfilter(b, [1.0, -tr[j], det[j]], impulse)
    return h
