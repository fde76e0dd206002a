"""Modal analysis of an FE bridge model and Rayleigh damping.

Works on any FE model that provides dense ``stiffness`` and ``mass`` over its free DOFs
and an ``interpolation(x, y)`` matrix (the beam of :mod:`bdpd.beam`, the plate of
:mod:`bdpd.plate`). With all modes kept (the default) the modal model is the FE model
itself, only written in mass-normalised eigenvectors: Newmark integration commutes
with the modal transformation, so results equal a direct integration of ``M u'' + C u'
+ K u = f`` to round-off. Rayleigh damping ``C = alpha M + beta K`` is diagonal in
that basis.
"""

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import scipy.linalg
import scipy.sparse

from bdpd import _checks

DAMPING_RATIO = 0.03
"""Rayleigh damping ratio of modes 1 and 2 (*unverified*: not in the paper)."""
DAMAGED_DAMPING = ("refit", "healthy")
"""How the damaged bridge's Rayleigh damping is set: ``"refit"`` (the default) fits
alpha, beta again on the damaged bridge's modes 1 and 2, so each bridge has the ratio
on its own first two modes; ``"healthy"`` keeps the healthy bridge's alpha, beta, so
``C = alpha M + beta K_damaged`` (still proportional: the modal solution stands).
The paper does not say which it used (*unverified*)."""
STUDY_MODES = 20
"""Modes the studies keep (the rest by a static correction: bridge displacement
within 1e-6 of the full FE model)."""


class BridgeFE(Protocol):
    """What the modal analysis and the VBI solvers need from an FE bridge model."""

    length: float
    stiffness: np.ndarray
    mass: np.ndarray

    def interpolation(
        self, x: np.ndarray, y: float | None = None
    ) -> scipy.sparse.csr_matrix: ...

    def describe(self) -> dict: ...


def rayleigh_coefficients(
    omega1: float, omega2: float, ratio: float
) -> tuple[float, float]:
    """Rayleigh coefficients giving damping ``ratio`` at two circular frequencies.

    Returns ``(alpha, beta)`` with ``C = alpha M + beta K`` and modal damping
    ``zeta(omega) = alpha / (2 omega) + beta omega / 2``, equal to ``ratio`` at
    ``omega1`` and ``omega2`` [rad s-1].
    """
    alpha = 2 * ratio * omega1 * omega2 / (omega1 + omega2)
    beta = 2 * ratio / (omega1 + omega2)
    return alpha, beta


@dataclass(frozen=True, eq=False)
class ModalBridge:
    """A bridge in mass-normalised modal coordinates.

    Attributes
    ----------
    fe : BridgeFE
        The FE model.
    omega : ndarray (m,)
        Circular natural frequencies [rad s-1], ascending.
    shapes : ndarray (n_dof, m)
        Mass-normalised mode shapes (``shapes.T @ M @ shapes = I``).
    damping_ratio : float
        Rayleigh damping ratio fitted on modes 1 and 2.
    zeta : ndarray (m,)
        Modal damping ratios implied by the Rayleigh coefficients.
    rayleigh : (float, float)
        Rayleigh coefficients (alpha [s-1], beta [s]) of ``C = alpha M + beta K``.
    rayleigh_given : bool
        True when alpha, beta were given (e.g. the healthy bridge's, kept for the
        damaged one) rather than fitted on this bridge's modes 1 and 2.
    stiffness_inverse : ndarray or None
        ``K^-1`` of ``fe`` if known (:meth:`flexibility`).
    """

    fe: BridgeFE
    omega: np.ndarray = field(repr=False)
    shapes: np.ndarray = field(repr=False)
    damping_ratio: float
    zeta: np.ndarray = field(repr=False)
    rayleigh: tuple[float, float]
    rayleigh_given: bool = False
    stiffness_inverse: np.ndarray | None = field(default=None, repr=False)

    def flexibility(self) -> np.ndarray:
        """``K^-1`` [m N-1 ...] over the free DOFs: :attr:`stiffness_inverse` if it was
        given (e.g. by :mod:`bdpd.cracked_bridge`), else a dense inverse of
        ``fe.stiffness``. Every static correction of the truncated modes uses this."""
        if self.stiffness_inverse is not None:
            return self.stiffness_inverse
        return scipy.linalg.inv(self.fe.stiffness, check_finite=False)

    @property
    def length(self) -> float:
        """Span L [m]."""
        return self.fe.length

    @property
    def frequencies(self) -> np.ndarray:
        """Natural frequencies [Hz] of the kept modes."""
        return self.omega / (2 * np.pi)

    def path_shapes(self, x: np.ndarray, y: float | None = None) -> np.ndarray:
        """Mode-shape values at wheel positions ``x`` [m] (rows) for each mode (columns).

        Zero where the wheel is off the bridge.
        """
        return np.asarray(self.fe.interpolation(x, y) @ self.shapes)

    @property
    def truncated(self) -> bool:
        """Whether modes were left out (then a static correction applies)."""
        return self.omega.size < self.fe.stiffness.shape[0]

    def residual_flexibility(
        self, n: scipy.sparse.csr_matrix, n_p: scipy.sparse.csr_matrix
    ) -> tuple[np.ndarray, np.ndarray]:
        """Static flexibility of the modes left out, at the wheel and at the probe.

        Parameters
        ----------
        n, n_p : sparse matrix
            Interpolation rows (``fe.interpolation``) of the wheel positions and of the
            probe point.

        Returns
        -------
        r, r_p : ndarray
            ``r[k] = N_k (K^-1 - Phi Omega^-2 Phi^T) N_k^T`` [m/N], the displacement
            under the wheel per unit force there, and ``r_p[k]`` the same from the
            wheel to the probe: the exact quasi-static response of the truncated modes
            (modal acceleration method).
        """
        nk = np.asarray(
            n @ self.flexibility()
        )  # (nx, dof): displacement field per unit wheel force
        phi_x = np.asarray(n @ self.shapes)  # (nx, m)
        phi_p = np.asarray(n_p @ self.shapes)[0]
        inv_w2 = 1.0 / self.omega**2
        r = np.asarray(n.multiply(nk).sum(axis=1)).ravel() - (phi_x**2) @ inv_w2
        r_p = np.asarray(n_p @ nk.T).ravel() - phi_x @ (inv_w2 * phi_p)
        return r, r_p

    def describe(self) -> dict:
        """JSON-serialisable description (FE model, modes, damping)."""
        out = {
            **self.fe.describe(),
            "damping_ratio": self.damping_ratio,
            "modes": int(self.omega.size),
        }
        if self.rayleigh_given:
            out["rayleigh"] = list(self.rayleigh)
        return out


def modal_bridge(
    fe: BridgeFE,
    *,
    damping_ratio: float = DAMPING_RATIO,
    modes: int | None = None,
    rayleigh: tuple[float, float] | None = None,
) -> ModalBridge:
    """Eigen-analysis of ``fe`` and Rayleigh damping fitted on modes 1 and 2.

    Parameters
    ----------
    fe : BridgeFE
        Assembled FE model.
    damping_ratio : float, optional
        Damping ratio of modes 1 and 2 (default 0.03, *unverified*: the paper does not
        state it); 0 gives an undamped bridge.
    modes : int, optional
        Number of modes to keep; default all (exact). Fewer modes trade accuracy for
        speed in the per-pass cost (see the README for the measured effect).
    rayleigh : (float, float), optional
        Rayleigh coefficients (alpha [s-1], beta [s]) to use instead of the fit, e.g.
        the healthy bridge's ``rayleigh`` for a damaged one (:data:`DAMAGED_DAMPING`
        ``"healthy"``); ``damping_ratio`` is then only recorded. Modal damping is
        ``zeta_n = alpha / (2 omega_n) + beta omega_n / 2`` either way.
    """
    damping_ratio = _checks.in_range("damping_ratio", damping_ratio, 0.0, 1.0)
    n = fe.stiffness.shape[0]
    if modes is not None:
        modes = _checks.positive_int("modes", modes)
        if modes > n:
            raise ValueError(
                f"modes must be <= the number of free DOFs ({n}), got {modes}"
            )
    lam, phi = lowest_modes(fe.stiffness, fe.mass, n if modes is None else modes)
    return modal_from(fe, lam, phi, damping_ratio=damping_ratio, rayleigh=rayleigh)


def lowest_modes(
    stiffness: np.ndarray, mass: np.ndarray, modes: int
) -> tuple[np.ndarray, np.ndarray]:
    """The ``modes`` lowest eigenpairs of ``K phi = lam M phi`` by a dense solver.

    Returns ``lam`` [rad2 s-2] ascending and the mass-normalised shapes (columns).
    Raises ValueError for a rigid-body mode (K not positive definite).
    """
    n = stiffness.shape[0]
    # The flexibility form M phi = mu K phi, mu = 1 / omega^2: the low modes are its
    # largest eigenvalues, which a dense solver gets to high relative precision (for
    # the 100-element beam ~3e-10 on mode 1, the Cholesky factor of K being common
    # to every driver: its shape's Rayleigh quotient summed as EI kappa^2 over the
    # Gauss points differs by that); the stiffness form K phi = lam M phi gets its
    # smallest ones only to ~cond(K) eps (~1e-8 relative for the 100-element beam,
    # changing with the BLAS threads).
    subset = None if modes == n else (n - modes, n - 1)
    try:
        mu, psi = scipy.linalg.eigh(
            mass,
            stiffness,
            subset_by_index=subset,
            check_finite=False,
            driver="gvd" if subset is None else "gvx",
        )
    except np.linalg.LinAlgError:
        mu = np.zeros(1)
    if mu[0] <= 0:
        raise ValueError("the bridge model has a rigid-body mode: check its supports")
    mu, psi = mu[::-1], psi[:, ::-1]  # lowest frequency first
    return 1.0 / mu, psi / np.sqrt(mu)  # mass-normalised: phi' M phi = I


def modal_from(
    fe: BridgeFE,
    lam: np.ndarray,
    phi: np.ndarray,
    *,
    damping_ratio: float,
    rayleigh: tuple[float, float] | None = None,
    stiffness_inverse: np.ndarray | None = None,
) -> ModalBridge:
    """The :class:`ModalBridge` of ``fe`` with eigenvalues ``lam`` [rad2 s-2]
    (ascending) and mass-normalised shapes ``phi``: Rayleigh damping as
    :func:`modal_bridge` (fitted on modes 1 and 2 unless ``rayleigh`` is given);
    ``stiffness_inverse`` as :class:`ModalBridge`."""
    omega = np.sqrt(lam)
    if rayleigh is not None:
        alpha, beta = (
            _checks.non_negative(name, v)
            for name, v in zip(
                ("rayleigh alpha", "rayleigh beta"), rayleigh, strict=True
            )
        )
    elif omega.size >= 2:
        alpha, beta = rayleigh_coefficients(omega[0], omega[1], damping_ratio)
    else:
        alpha, beta = 2 * damping_ratio * omega[0], 0.0
    zeta = alpha / (2 * omega) + beta * omega / 2
    return ModalBridge(
        fe=fe,
        omega=omega,
        shapes=phi,
        damping_ratio=damping_ratio,
        zeta=zeta,
        rayleigh=(float(alpha), float(beta)),
        rayleigh_given=rayleigh is not None,
        stiffness_inverse=stiffness_inverse,
    )


FAMILY_ANCHORS = (0.578125, 0.875, 0.984375, 0.999875)
"""Losses ``s`` at which :func:`stiffness_family` solves the damaged bridge exactly
for its reduced basis (those of Sinha cracks 0.25, 0.5, 0.75 and 0.95 deep)."""
FAMILY_STEP_TOLERANCE = 3e-5
"""Largest change (mass norm) of a mode by one Rayleigh-quotient step for which the
step is taken as converged: the error after the step is ~ change^3 lam / gap (<= 1e-12
at this tolerance); the reduced basis's start changes by <= 1e-5 (measured), else
the step is repeated."""


@dataclass(frozen=True, eq=False)
class StiffnessFamily:
    """The bridges of stiffness ``K(s) = K0 - s T`` and mass ``M`` (``0 <= s < 1``):
    every depth of one crack (``s`` its loss, :attr:`bdpd.damage.SinhaCrack.loss`).

    Made by :func:`stiffness_family` from what does not depend on ``s``; its
    :meth:`solve` gives the modes of one ``s`` exactly (to round-off) at a fraction
    of a dense eigen-analysis. Everything here is a deterministic function of the
    healthy bridge and the crack's shape, so the modes of one ``s`` do not depend on
    which other ``s`` were solved before.

    ``basis`` (n, r) is the mass-orthonormal reduced basis, ``basis_stiffness`` and
    ``basis_change`` ``K0`` and ``T`` in it; ``bands`` ``K0``, ``T``, ``M`` in LAPACK
    band storage (half bandwidth ``bandwidth``); ``mass_rows``, ``stiffness_rows``
    ``M`` and ``K0`` as sparse matrices; ``crack_dofs`` the DOFs ``T`` touches and
    ``crack_change`` ``T`` on them.
    """

    stiffness: np.ndarray = field(repr=False)
    change: np.ndarray = field(repr=False)
    mass: np.ndarray = field(repr=False)
    modes: int
    bandwidth: int
    basis: np.ndarray = field(repr=False)
    basis_stiffness: np.ndarray = field(repr=False)
    basis_change: np.ndarray = field(repr=False)
    bands: tuple = field(repr=False)
    mass_rows: scipy.sparse.csr_matrix = field(repr=False)
    stiffness_rows: scipy.sparse.csr_matrix = field(repr=False)
    crack_dofs: np.ndarray = field(repr=False)
    crack_change: np.ndarray = field(repr=False)

    def stiffness_at(self, s: float) -> np.ndarray:
        """``K0 - s T`` (dense, free DOFs)."""
        return self.stiffness - s * self.change

    def solve(self, s: float) -> tuple[np.ndarray, np.ndarray]:
        """The :attr:`modes` lowest eigenpairs of ``(K0 - s T) phi = lam M phi``.

        Rayleigh-Ritz in the reduced basis (the exact modes at ``s = 0`` and at
        :data:`FAMILY_ANCHORS`, mass-orthonormalised and truncated to its leading
        ``2 modes`` directions) gives every mode to ~1e-5; one step of Rayleigh
        quotient iteration per mode (the shifted systems solved together as one
        banded system) and a Rayleigh-Ritz on the refined vectors make the error
        cubic in that, i.e. round-off. A step that changes a mode by more than
        :data:`FAMILY_STEP_TOLERANCE` is repeated (at most twice), then the dense
        solver (:func:`lowest_modes`) is used.

        Returns ``lam`` [rad2 s-2] ascending and the mass-normalised shapes, as
        :func:`lowest_modes`.
        """
        s = float(s)
        lam, y = scipy.linalg.eigh(
            self.basis_stiffness - s * self.basis_change,
            check_finite=False,
            driver="evd",
        )
        lam, x = lam[: self.modes], self.basis @ y[:, : self.modes]
        mx = self.mass_rows @ x
        for _ in range(3):
            step = self._refine(s, lam, mx)
            if step is None:
                break
            lam1, x1, mx1 = step
            sign = np.where(np.einsum("ij,ij->j", x1, mx) < 0, -1.0, 1.0)
            x1, mx1 = x1 * sign, mx1 * sign
            change = np.sqrt(np.max(np.einsum("ij,ij->j", x1 - x, mx1 - mx)))
            lam, x, mx = lam1, x1, mx1
            if change <= FAMILY_STEP_TOLERANCE:
                return lam, x
        return lowest_modes(self.stiffness_at(s), self.mass, self.modes)

    def _refine(self, s, lam, mx):
        """One Rayleigh-quotient step for every mode (shifts ``lam``, vectors with
        ``M x = mx``), then Rayleigh-Ritz on them: (lam, x, M x), or None if the
        step failed (a singular shifted system, a non-positive Ritz value)."""
        kb, tb, mb = self.bands
        n, m, bw = self.stiffness.shape[0], self.modes, self.bandwidth
        # the m shifted systems as one block-diagonal band matrix (LAPACK storage,
        # column-major: block i holds columns i n .. (i + 1) n - 1)
        ab = np.empty((3 * bw + 1, n, m), order="F")
        ab[bw:] = (kb - s * tb)[:, :, None] - mb[:, :, None] * lam[None, None, :]
        _, _, y, info = scipy.linalg.lapack.dgbsv(
            bw,
            bw,
            ab.reshape((3 * bw + 1, n * m), order="F"),
            mx.ravel(order="F"),
            overwrite_ab=1,
            overwrite_b=1,
        )
        y = y.reshape((n, m), order="F")
        if info != 0 or not np.all(np.isfinite(y)):  # a shift on an eigenvalue
            return None
        my = self.mass_rows @ y
        scale = 1.0 / np.sqrt(np.einsum("ij,ij->j", y, my))
        y, my = y * scale, my * scale
        yc = y[self.crack_dofs]
        kr = y.T @ (self.stiffness_rows @ y) - s * (yc.T @ (self.crack_change @ yc))
        mr = y.T @ my
        mu, z = scipy.linalg.eigh(
            0.5 * (mr + mr.T), 0.5 * (kr + kr.T), check_finite=False
        )
        if mu[0] <= 0:
            return None
        mu, z = mu[::-1], z[:, ::-1] / np.sqrt(mu[::-1])  # flexibility form
        return 1.0 / mu, y @ z, my @ z


def _bandwidth(*matrices: np.ndarray) -> int:
    """Largest ``|i - j|`` of a nonzero entry of any of the square ``matrices``."""
    i, j = np.nonzero(np.any([a != 0 for a in matrices], axis=0))
    return int(np.max(np.abs(i - j))) if i.size else 0


def _band(a: np.ndarray, bw: int) -> np.ndarray:
    """The diagonals ``-bw .. bw`` of ``a`` in LAPACK general band storage
    (``ab[bw + i - j, j] = a[i, j]``), shape (2 bw + 1, n)."""
    n = a.shape[0]
    ab = np.zeros((2 * bw + 1, n))
    for k in range(-bw, bw + 1):
        if k >= 0:
            ab[bw - k, k:] = np.diagonal(a, k)
        else:
            ab[bw - k, : n + k] = np.diagonal(a, k)
    return ab


def stiffness_family(
    stiffness: np.ndarray,
    change: np.ndarray,
    mass: np.ndarray,
    *,
    modes: int,
    healthy: tuple[np.ndarray, np.ndarray] | None = None,
) -> StiffnessFamily:
    """Prepare the eigen-analysis of the bridges ``K0 - s T`` (:class:`StiffnessFamily`).

    Parameters
    ----------
    stiffness, change, mass : ndarray (n, n)
        ``K0`` (the healthy bridge), ``T`` (:func:`bdpd.beam.stiffness_change` of the
        crack's taper) and ``M``, dense over the free DOFs.
    modes : int
        Modes to solve for, ``modes <= n``.
    healthy : (lam, phi), optional
        The healthy bridge's lowest ``modes`` eigenpairs, if already known
        (:func:`lowest_modes` of ``K0``, ``M``).

    The reduced basis is made of the exact modes (:func:`lowest_modes`) at ``s = 0``
    and at :data:`FAMILY_ANCHORS`: a few dense eigen-analyses, once per crack shape.
    """
    n = stiffness.shape[0]
    modes = _checks.positive_int("modes", modes)
    if modes > n:
        raise ValueError(f"modes must be <= the number of free DOFs ({n}), got {modes}")
    snaps = [(healthy or lowest_modes(stiffness, mass, modes))[1]]
    snaps += [
        lowest_modes(stiffness - s * change, mass, modes)[1] for s in FAMILY_ANCHORS
    ]
    # mass-orthonormal principal directions of the snapshots: M = L L^T, SVD of L^T V
    chol = np.linalg.cholesky(mass)
    u, _, _ = np.linalg.svd(chol.T @ np.hstack(snaps), full_matrices=False)
    r = min(2 * modes, n, u.shape[1])
    basis = scipy.linalg.solve_triangular(chol.T, u[:, :r], lower=False)
    a0 = basis.T @ stiffness @ basis
    a1 = basis.T @ change @ basis
    bw = _bandwidth(stiffness, change, mass)
    dofs = np.flatnonzero(np.any(change != 0, axis=0))
    return StiffnessFamily(
        stiffness=stiffness,
        change=change,
        mass=mass,
        modes=modes,
        bandwidth=bw,
        basis=basis,
        basis_stiffness=0.5 * (a0 + a0.T),
        basis_change=0.5 * (a1 + a1.T),
        bands=tuple(_band(a, bw) for a in (stiffness, change, mass)),
        mass_rows=scipy.sparse.csr_matrix(mass),
        stiffness_rows=scipy.sparse.csr_matrix(stiffness),
        crack_dofs=dofs,
        crack_change=change[np.ix_(dofs, dofs)],
    )
