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
    """

    fe: BridgeFE
    omega: np.ndarray = field(repr=False)
    shapes: np.ndarray = field(repr=False)
    damping_ratio: float
    zeta: np.ndarray = field(repr=False)
    rayleigh: tuple[float, float]
    rayleigh_given: bool = False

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
        kinv = scipy.linalg.inv(self.fe.stiffness, check_finite=False)
        nk = np.asarray(n @ kinv)  # (nx, dof): displacement field per unit wheel force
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
    # The flexibility form M phi = mu K phi, mu = 1 / omega^2: the low modes are its
    # largest eigenvalues, which a dense solver gets to full relative precision; the
    # stiffness form K phi = lam M phi gets its smallest ones only to ~cond(K) eps
    # (~1e-8 relative for the 100-element beam, changing with the BLAS threads).
    subset = None if modes is None or modes == n else (n - modes, n - 1)
    try:
        mu, psi = scipy.linalg.eigh(
            fe.mass,
            fe.stiffness,
            subset_by_index=subset,
            check_finite=False,
            driver="gvd" if subset is None else "gvx",
        )
    except np.linalg.LinAlgError:
        mu = np.zeros(1)
    if mu[0] <= 0:
        raise ValueError("the bridge model has a rigid-body mode: check its supports")
    mu, psi = mu[::-1], psi[:, ::-1]  # lowest frequency first
    lam = 1.0 / mu
    phi = psi / np.sqrt(mu)  # mass-normalised: phi' M phi = I (psi' K psi = I)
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
    )
