"""A cracked beam bridge at any crack depth, from its healthy bridge (issue 12 item 1).

A Sinha crack (:class:`bdpd.damage.SinhaCrack`) scales EI by ``1 - loss * taper(x)``,
so the damaged stiffness is ``K0 - loss * T`` with ``T`` the stiffness of the taper
(:func:`bdpd.beam.stiffness_change`): linear in the loss, with the mass unchanged.
Everything that depends only on the healthy bridge and the crack's shape (position,
half length) is prepared once (:func:`cracked_bridges`); a new depth then costs

* its FE model: ``K0 - loss T`` (the same element stiffnesses at the same Gauss
  points as :func:`bdpd.beam.beam_model`, to round-off);
* its lowest modes: :meth:`bdpd.modal.StiffnessFamily.solve` (Rayleigh-Ritz in a
  reduced basis, one Rayleigh-quotient step, Rayleigh-Ritz: exact to round-off);
* its ``K_d^-1`` (the static correction of the truncated modes), by the block
  inverse on the crack's DOFs (the rest of the bridge is healthy: its part is
  prepared once), instead of a dense inversion per depth.

The full build (:func:`bdpd.scenario.build_bridge`) stays the reference: a bridge here
equals it to round-off (tested on the wheel path's displacement, the frequencies and the
batched path's ``diagonal``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from bdpd.beam import BeamModel, stiffness_change
from bdpd.damage import SinhaCrack
from bdpd.modal import ModalBridge, StiffnessFamily, modal_from, stiffness_family


@dataclass(frozen=True, eq=False)
class CrackedBridges:
    """Every depth of one crack in one healthy beam bridge (:func:`cracked_bridges`).

    Attributes
    ----------
    healthy : ModalBridge
        The healthy bridge (full build), its modes and Rayleigh damping.
    crack : SinhaCrack
        The crack's shape (position, half length); its depth is not used.
    damaged_damping : {"refit", "healthy"}
        :data:`bdpd.modal.DAMAGED_DAMPING`.
    family : StiffnessFamily
        ``K0 - s T`` and its eigen-analysis.
    """

    healthy: ModalBridge
    crack: SinhaCrack
    damaged_damping: str
    family: StiffnessFamily
    change_full: np.ndarray = field(repr=False)
    crack_dofs: np.ndarray = field(repr=False)
    rest_dofs: np.ndarray = field(repr=False)
    rest_inverse: np.ndarray = field(repr=False)
    rest_coupling: np.ndarray = field(repr=False)
    schur: np.ndarray = field(repr=False)
    unpermute: np.ndarray = field(repr=False)

    def fe(self, depth: float) -> BeamModel:
        """The FE model of the bridge with the crack ``depth`` deep (0 < depth < 1)."""
        crack = dataclasses.replace(self.crack, depth=float(depth))
        s = crack.loss
        fe = self.healthy.fe
        return dataclasses.replace(
            fe,
            damage=crack,
            stiffness=self.family.stiffness_at(s),
            stiffness_full=fe.stiffness_full - s * self.change_full,
        )

    def bridge(self, depth: float) -> ModalBridge:
        """The damaged bridge in modal coordinates, as
        :func:`bdpd.scenario.build_bridge` builds it (same modes, same damping)."""
        fe = self.fe(depth)
        lam, phi = self.family.solve(fe.damage.loss)
        return modal_from(
            fe,
            lam,
            phi,
            damping_ratio=self.healthy.damping_ratio,
            rayleigh=(
                self.healthy.rayleigh if self.damaged_damping == "healthy" else None
            ),
            stiffness_inverse=self.stiffness_inverse(depth),
        )

    def stiffness_inverse(self, depth: float) -> np.ndarray:
        """``K_d^-1`` [m N-1 ...] of the bridge with the crack ``depth`` deep.

        Block inverse on the crack's DOFs ``c`` and the rest ``r``, where ``K_d`` is
        the healthy ``K0``: with ``Y = K_rr^-1 K_rc`` and the Schur complement ``S =
        K_cc - K_cr Y - s T_cc`` (``s`` the loss), ``K_d^-1 = [[K_rr^-1 + Y S^-1 Y^T,
        -Y S^-1], [-S^-1 Y^T, S^-1]]``: per depth, the inverse of ``S`` (the size of
        the crack's DOFs) and products, no factorisation of ``K_d``.
        """
        s = dataclasses.replace(self.crack, depth=float(depth)).loss
        c = self.crack_dofs
        s_inv = scipy.linalg.cho_solve(
            scipy.linalg.cho_factor(self.schur - s * self.family.change[np.ix_(c, c)]),
            np.eye(c.size),
        )
        s_inv = 0.5 * (s_inv + s_inv.T)
        ys = self.rest_coupling @ s_inv
        blocks = np.block(
            [[self.rest_inverse + ys @ self.rest_coupling.T, -ys], [-ys.T, s_inv]]
        )  # in the order (r, c)
        back = self.unpermute
        return blocks[back][:, back]


def cracked_bridges(
    healthy: ModalBridge, crack: SinhaCrack, *, damaged_damping: str = "refit"
) -> CrackedBridges:
    """Prepare every depth of ``crack`` in the healthy beam bridge ``healthy``.

    Parameters
    ----------
    healthy : ModalBridge
        The healthy beam bridge (:func:`bdpd.modal.modal_bridge` of a
        :class:`bdpd.beam.BeamModel`), with the modes the damaged bridges keep.
    crack : SinhaCrack
        The crack (its depth is not used).
    damaged_damping : {"refit", "healthy"}
        The damaged bridge's Rayleigh damping (:data:`bdpd.modal.DAMAGED_DAMPING`).
    """
    fe = healthy.fe
    if not isinstance(fe, BeamModel):
        raise ValueError("cracked_bridges needs a beam bridge (bdpd.beam.BeamModel)")
    if not isinstance(crack, SinhaCrack):
        raise ValueError(f"crack must be a SinhaCrack, got {crack!r}")
    if damaged_damping not in ("refit", "healthy"):
        raise ValueError(
            f"damaged_damping must be 'refit' or 'healthy', got {damaged_damping!r}"
        )
    change, change_full = stiffness_change(fe, crack.taper)
    family = stiffness_family(
        fe.stiffness,
        change,
        fe.mass,
        modes=healthy.omega.size,
        healthy=(healthy.omega**2, healthy.shapes),
    )
    k = fe.stiffness
    c = np.flatnonzero(np.any(change != 0, axis=0))
    r = np.setdiff1d(np.arange(k.shape[0]), c)
    chol = scipy.linalg.cho_factor(k[np.ix_(r, r)])
    rest_inverse = scipy.linalg.cho_solve(chol, np.eye(r.size))
    coupling = scipy.linalg.cho_solve(chol, k[np.ix_(r, c)])
    schur = k[np.ix_(c, c)] - k[np.ix_(c, r)] @ coupling
    return CrackedBridges(
        healthy=healthy,
        crack=crack,
        damaged_damping=damaged_damping,
        family=family,
        change_full=change_full,
        crack_dofs=c,
        rest_dofs=r,
        rest_inverse=0.5 * (rest_inverse + rest_inverse.T),
        rest_coupling=coupling,
        schur=0.5 * (schur + schur.T),
        unpermute=np.argsort(np.concatenate([r, c])),
    )
