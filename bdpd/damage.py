"""Bridge damage as a flexural-stiffness factor field EI(x)/EI0.

The paper (Elhattab, Uddin & OBrien 2016, §5) follows Sinha, Friswell & Edwards (2002,
J. Sound Vib. 251:13-38): a crack of depth fraction ``d`` at ``x_c`` reduces EI at the
crack to ``EI_c = EI0 (1 - d)^3`` (rectangular section) and the loss falls linearly to
zero over ``l_c = 1.5 H`` on each side:

    EI(x) = EI0 - (EI0 - EI_c) * max(0, 1 - |x - x_c| / l_c)

A damage model here is any callable ``factor(x) -> EI(x)/EI0`` on positions ``x`` [m]
from the bridge start; the FE models evaluate it at Gauss points inside each element,
so a taper that does not line up with the mesh is still integrated, not rounded.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bdpd import _checks

CRACK_AT = 0.7
"""Crack position as a fraction of the span (paper §5: 0.7 L)."""

StiffnessFactor = Callable[[np.ndarray], np.ndarray]
"""Callable returning EI(x)/EI0 (dimensionless, > 0) at positions x [m]."""


@dataclass(frozen=True)
class SinhaCrack:
    """Sinha crack: linear stiffness taper around a crack (paper §5, Sinha et al. 2002).

    Parameters
    ----------
    depth : float
        Crack depth as a fraction of the section depth H, ``0 <= depth < 1``
        ("x % damage" of the paper is ``depth = x/100``).
    position : float
        Crack position x_c [m] from the bridge start.
    half_length : float
        Length l_c [m] over which the loss falls to zero on each side (1.5 H).
    """

    depth: float
    position: float
    half_length: float

    def __post_init__(self) -> None:
        _checks.in_range("damage depth", self.depth, 0.0, 1.0, closed_high=False)
        _checks.finite("damage position", self.position)
        _checks.positive("crack half length", self.half_length)

    @property
    def loss(self) -> float:
        """``1 - EI_c/EI0 = 1 - (1 - depth)^3``: the fraction of EI lost at the crack."""
        return 1.0 - (1.0 - self.depth) ** 3

    def taper(self, x: np.ndarray) -> np.ndarray:
        """``max(0, 1 - |x - x_c| / l_c)`` at positions ``x`` [m]: the shape of the
        loss, independent of the depth (so ``EI/EI0 = 1 - loss * taper``, linear in
        :attr:`loss`: the stiffness of every depth is ``K0 - loss * K_taper``)."""
        x = np.asarray(x, dtype=float)
        return np.maximum(0.0, 1.0 - np.abs(x - self.position) / self.half_length)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """EI(x)/EI0 at positions ``x`` [m]."""
        return 1.0 - self.loss * self.taper(x)


def sinha_crack(
    depth: float, *, span: float, section_depth: float, at: float = CRACK_AT
) -> SinhaCrack:
    """Sinha crack of ``depth`` (fraction of H) at ``at`` (fraction of the span).

    Parameters
    ----------
    depth : float
        Crack depth fraction, ``0 <= depth < 1``.
    span : float
        Bridge span L [m].
    section_depth : float
        Section depth H [m]; the taper extends 1.5 H on each side of the crack.
    at : float, optional
        Crack position as a fraction of the span, ``0 <= at <= 1`` (paper: 0.7).
    """
    _checks.positive("span", span)
    _checks.positive("section depth", section_depth)
    _checks.in_range("damage position (fraction of span)", at, 0.0, 1.0)
    return SinhaCrack(
        depth=float(depth), position=float(at) * span, half_length=1.5 * section_depth
    )


@dataclass(frozen=True, eq=False)
class SampledStiffness:
    """Stiffness-factor field EI(x)/EI0 given as samples, linearly interpolated.

    Outside the sampled range the end values are held. Every factor must be > 0.

    Parameters
    ----------
    x : array_like
        Strictly increasing positions [m] from the bridge start.
    factor : array_like
        EI(x)/EI0 at ``x`` (dimensionless, > 0).
    """

    x: np.ndarray
    factor: np.ndarray

    def __post_init__(self) -> None:
        x = _checks.increasing(
            "stiffness x", _checks.finite_array("stiffness x", self.x)
        )
        f = _checks.finite_array("stiffness factor", self.factor)
        if f.shape != x.shape:
            raise ValueError(
                f"stiffness x and factor must have the same length, "
                f"got {x.size} and {f.size}"
            )
        if np.any(f <= 0):
            raise ValueError("stiffness factor must be > 0 everywhere")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "factor", f)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """EI(x)/EI0 at positions ``x`` [m]."""
        return np.interp(np.asarray(x, dtype=float), self.x, self.factor)


def healthy(x: np.ndarray) -> np.ndarray:
    """Stiffness factor of an undamaged bridge: 1 everywhere."""
    return np.ones_like(np.asarray(x, dtype=float))
