"""Euler-Bernoulli beam bridge: Hermite-cubic finite elements, simply supported.

Two DOFs per node (vertical displacement w [m], rotation theta = dw/dx [rad]), both
positive up / anticlockwise; consistent mass; stiffness ``k_e = integral EI(x) N''^T N''
dx`` with EI(x) evaluated at Gauss points, so a damage taper that does not line up with
the mesh is integrated, not rounded to whole elements (paper §2 and §5). Pinned at
x = 0 and x = L (w = 0, rotation free). Self weight is not included: the model gives
the response to the vehicle only.

Presets are the three bridges of paper Table 2 (E = 35 GPa, rho = 2400 kg m-3).
"""

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.sparse

from bdpd import _checks
from bdpd.damage import SampledStiffness, SinhaCrack, StiffnessFactor, healthy
from bdpd.supports import (
    Support,
    check_supports,
    damaged_bearing,
    distribute_elements,
    simple_supports,
    spans_of,
)

YOUNGS_MODULUS = 35e9
"""E [Pa] of the paper's bridges (parameters.md, reproduces Table 2 f1)."""
DENSITY = 2400.0
"""rho [kg m-3] of the paper's bridges."""
DEFAULT_SPAN = 10.0
"""Span [m] of the default bridge (the shortest of Table 2)."""
ELEMENTS = 100
"""Beam elements along the span (paper §5)."""


@dataclass(frozen=True)
class Section:
    """A Table 2 bridge section.

    Attributes
    ----------
    width, depth : float
        Deck width B and depth H [m].
    second_moment : float
        I [m4] about the horizontal axis.
    area : float
        Cross-section area A [m2].
    frequency : float
        First natural frequency [Hz] as printed in Table 2 (rounded to 0.01 Hz).
    """

    width: float
    depth: float
    second_moment: float
    area: float
    frequency: float


TABLE2 = {
    10.0: Section(
        width=4.04, depth=0.51, second_moment=0.0434, area=2.04, frequency=8.75
    ),
    20.0: Section(
        width=2.75, depth=0.87, second_moment=0.1518, area=2.40, frequency=3.77
    ),
    30.0: Section(
        width=2.23, depth=1.24, second_moment=0.3534, area=2.76, frequency=2.39
    ),
}
"""Paper Table 2: span L [m] -> section properties."""

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)
_GAUSS_X = 0.5 * (_GAUSS_X + 1.0)  # on [0, 1]
_GAUSS_W = 0.5 * _GAUSS_W


def table2_section(span: float) -> Section:
    """Section of the Table 2 bridge of this span, or a ValueError listing the spans."""
    span = _checks.positive("span", span)
    for key, section in TABLE2.items():
        if abs(key - span) < 1e-9:
            return section
    raise ValueError(
        f"span {span:g} m is not a Table 2 bridge ({', '.join(f'{k:g}' for k in TABLE2)}"
        " m); give second_moment, area and section_depth for any other span"
    )


def hermite_shapes(xi: np.ndarray, h: float) -> np.ndarray:
    """Hermite cubic shape functions on an element of length ``h`` [m].

    Parameters
    ----------
    xi : ndarray
        Local coordinates in [0, 1].
    h : float
        Element length [m].

    Returns
    -------
    ndarray, shape (len(xi), 4)
        N for the DOFs (w_1, theta_1, w_2, theta_2).
    """
    xi = np.asarray(xi, dtype=float)
    return np.stack(
        [
            1 - 3 * xi**2 + 2 * xi**3,
            h * (xi - 2 * xi**2 + xi**3),
            3 * xi**2 - 2 * xi**3,
            h * (-(xi**2) + xi**3),
        ],
        axis=-1,
    )


def _curvature_shapes(xi: np.ndarray, h: float) -> np.ndarray:
    """d2N/dx2 of :func:`hermite_shapes` [m-2 for w DOFs, m-1 for rotations]."""
    xi = np.asarray(xi, dtype=float)
    return np.stack(
        [
            (-6 + 12 * xi) / h**2,
            (-4 + 6 * xi) / h,
            (6 - 12 * xi) / h**2,
            (-2 + 6 * xi) / h,
        ],
        axis=-1,
    )


def consistent_mass(mass_per_length: float, h: float) -> np.ndarray:
    """Consistent element mass matrix (4 x 4) of a uniform beam element [kg, kg m, kg m2]."""
    return (
        mass_per_length
        * h
        / 420.0
        * np.array(
            [
                [156, 22 * h, 54, -13 * h],
                [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                [54, 13 * h, 156, -22 * h],
                [-13 * h, -3 * h**2, -22 * h, 4 * h**2],
            ]
        )
    )


def element_stiffness(ei_at_gauss: np.ndarray, h: float) -> np.ndarray:
    """Element stiffness matrices for EI sampled at the 4 Gauss points of each element.

    Parameters
    ----------
    ei_at_gauss : ndarray, shape (n_elements, 4)
        Flexural rigidity EI [N m2] at the Gauss points (:data:`_GAUSS_X`).
    h : float
        Element length [m].

    Returns
    -------
    ndarray, shape (n_elements, 4, 4)
    """
    b = _curvature_shapes(_GAUSS_X, h)  # (4 gauss, 4 dof)
    outer = np.einsum("gi,gj->gij", b, b) * (_GAUSS_W * h)[:, None, None]
    return np.einsum("eg,gij->eij", ei_at_gauss, outer)


@dataclass(frozen=True, eq=False)
class BeamModel:
    """Assembled, supported FE model of a beam bridge on its supports.

    Create with :func:`beam_model`. ``stiffness`` and ``mass`` are dense matrices over
    the free DOFs (rigid support translations and clamped rotations removed; elastic
    bearings add their stiffness). ``length`` is the whole beam, from the first to the
    last support; ``nodes`` the node positions [m] (each support on a node);
    ``element_groups`` the runs of equal elements as (first node x [m], elements,
    element length [m], I [m4]).
    """

    length: float
    elements: int
    youngs_modulus: float
    density: float
    second_moment: float | tuple[float, ...]
    area: float | tuple[float, ...]
    section_depth: float | tuple[float, ...]
    width: float | None
    damage: StiffnessFactor
    stiffness: np.ndarray = field(repr=False)
    mass: np.ndarray = field(repr=False)
    free_dofs: np.ndarray = field(repr=False)
    supports: tuple[Support, ...] = ()
    nodes: np.ndarray = field(default=None, repr=False)
    uniform: bool = True
    stiffness_full: np.ndarray = field(default=None, repr=False)
    support_nodes: np.ndarray = field(default=None, repr=False)
    element_groups: tuple = field(default=(), repr=False)

    @property
    def spans(self) -> np.ndarray:
        """Lengths of the spans [m]."""
        return spans_of(self.supports)

    @property
    def flexural_rigidity(self) -> float | np.ndarray:
        """Undamaged EI0 [N m2] (one per span if the spans' sections differ)."""
        return self.youngs_modulus * np.asarray(self.second_moment)[()]

    @property
    def mass_per_length(self) -> float:
        """rho A [kg m-1]."""
        return self.density * np.asarray(self.area)[()]

    def interpolation(
        self, x: np.ndarray, y: float | None = None
    ) -> scipy.sparse.csr_matrix:
        """Matrix mapping free DOFs to the displacement at positions ``x`` (paper Eq. 7).

        Row i, transposed, also distributes a unit vertical force at ``x[i]`` to the
        nodal DOFs (paper Eq. 6). Rows for positions off the bridge are zero.

        Parameters
        ----------
        x : array_like
            Positions [m] from the bridge start.
        y : None
            Transverse position; a beam has none, so only None is accepted.
        """
        if y is not None:
            raise ValueError(
                "a beam bridge has no transverse position: leave track unset"
            )
        rows, dofs, vals, size = self._shape_rows(x)
        # map full DOF numbers to free DOF numbers (-1 for supported ones)
        full_to_free = -np.ones(2 * (self.elements + 1), dtype=int)
        full_to_free[self.free_dofs] = np.arange(self.free_dofs.size)
        cols = full_to_free[dofs]
        keep = cols >= 0
        return scipy.sparse.csr_matrix(
            (vals[keep], (rows[keep], cols[keep])), shape=(size, self.free_dofs.size)
        )

    def _shape_rows(self, x) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """(row, full DOF, value) triplets of the Hermite shapes at ``x``, and len(x)."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        n = self.elements
        tol = 1e-9 * self.length
        on = (x >= -tol) & (x <= self.length + tol)
        xs = np.clip(x[on], 0.0, self.length)
        if self.uniform:
            h = self.length / n
            e = np.minimum((xs / h).astype(int), n - 1)
            xi = xs / h - e
        else:
            e = np.clip(np.searchsorted(self.nodes, xs, side="right") - 1, 0, n - 1)
            h = np.diff(self.nodes)[e]
            xi = (xs - self.nodes[e]) / h
        vals = hermite_shapes(xi, h)  # (k, 4)
        dofs = 2 * e[:, None] + np.arange(4)[None, :]
        rows = np.broadcast_to(np.flatnonzero(on)[:, None], dofs.shape)
        return rows, dofs, vals, x.size

    def static_response(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Static influence lines of a unit downward load at positions ``x`` [m].

        Returns
        -------
        u : ndarray, shape (free DOFs, len(x))
            Free nodal displacements [m per N] (positive up: mostly negative).
        reactions : ndarray, shape (supports, len(x))
            Vertical support reactions on the beam [N per N], positive up; for each
            load position they sum to 1.
        """
        rows, dofs, vals, size = self._shape_rows(x)
        f_full = np.zeros((2 * (self.elements + 1), size))
        np.add.at(f_full, (dofs, rows), -vals)  # unit load, downward
        u_free = scipy.linalg.solve(
            self.stiffness, f_full[self.free_dofs], assume_a="pos"
        )
        u_full = np.zeros_like(f_full)
        u_full[self.free_dofs] = u_free
        k_full = self.stiffness_full
        out = np.zeros((len(self.supports), size))
        for i, (sup, node) in enumerate(
            zip(self.supports, self.support_nodes, strict=True)
        ):
            dof = 2 * node
            if math.isinf(sup.vertical):  # reaction = what the constraint holds
                out[i] = k_full[dof] @ u_full - f_full[dof]
            else:  # the bearing's spring force on the beam
                out[i] = -sup.vertical * u_full[dof]
        return u_free, out

    def describe(self) -> dict:
        """JSON-serialisable description of all inputs (SI units)."""
        return {
            "model": "beam",
            "span": self.length,
            "supports": [sup.describe() for sup in self.supports],
            "elements": self.elements,
            "youngs_modulus": self.youngs_modulus,
            "density": self.density,
            "second_moment": self.second_moment,
            "area": self.area,
            "section_depth": self.section_depth,
            "width": self.width,
            "damage": describe_damage(self.damage),
        }


def describe_damage(damage: StiffnessFactor) -> dict:
    """JSON-serialisable description of a stiffness-factor field."""
    if damage is healthy:
        return {"kind": "none"}
    if isinstance(damage, SinhaCrack):
        return {
            "kind": "sinha_crack",
            "depth": damage.depth,
            "position": damage.position,
            "half_length": damage.half_length,
        }
    if isinstance(damage, SampledStiffness):
        return {
            "kind": "sampled",
            "x": damage.x.tolist(),
            "factor": damage.factor.tolist(),
        }
    if hasattr(damage, "describe"):
        return damage.describe()
    return {"kind": "callable", "repr": repr(damage)}


def beam_model(
    *,
    span: float = DEFAULT_SPAN,
    elements: int = ELEMENTS,
    damage: StiffnessFactor | None = None,
    supports=None,
    youngs_modulus: float = YOUNGS_MODULUS,
    density: float = DENSITY,
    second_moment: float | Sequence[float] | None = None,
    area: float | Sequence[float] | None = None,
    section_depth: float | Sequence[float] | None = None,
) -> BeamModel:
    """Assemble an Euler-Bernoulli beam bridge on its supports.

    Parameters
    ----------
    span : float
        L [m]: the span of a simply supported beam, and the Table 2 bridge (10, 20,
        30 m) whose section is used unless ``second_moment``, ``area`` and
        ``section_depth`` are given.
    elements : int
        Number of elements of the whole beam (paper: 100), distributed over the spans
        in proportion to their lengths (:func:`distribute_elements`); equal within a
        span.
    damage : callable, optional
        Stiffness factor EI(x)/EI0 along the whole beam, e.g.
        :func:`bdpd.damage.sinha_crack`; evaluated at 4 Gauss points per element.
        Default: healthy.
    supports : sequence of Support, optional
        Bearings from the beam start (the first at 0 m) to its end, each rigid or
        elastic vertically and pinned, elastic or clamped in rotation; a continuous
        beam has several spans. Default: pinned at 0 and ``span``
        (:func:`simple_supports`).
    youngs_modulus, density : float
        E [Pa] and rho [kg m-3]; defaults 35 GPa and 2400 kg m-3 (Table 2).
    second_moment, area, section_depth : float or sequence of float, optional
        I [m4], A [m2] and H [m] of the whole beam, or one value per span (a
        continuous beam of different sections); required for spans not in Table 2.

    Raises
    ------
    ValueError
        For bad supports (fewer than two, not increasing, the first not at 0, negative
        stiffness) and for supports that leave the beam a mechanism.
    """
    span = _checks.positive("span", span)
    elements = _checks.positive_int("elements", elements)
    youngs_modulus = _checks.positive("youngs_modulus", youngs_modulus)
    density = _checks.positive("density", density)
    supports = check_supports(simple_supports(span) if supports is None else supports)
    spans = spans_of(supports)
    length = float(supports[-1].position)
    width = None
    if second_moment is None or area is None or section_depth is None:
        preset = table2_section(span)
        second_moment = preset.second_moment if second_moment is None else second_moment
        area = preset.area if area is None else area
        section_depth = preset.depth if section_depth is None else section_depth
        width = preset.width
    n_spans = spans.size
    second_moment = _per_span("second_moment", second_moment, n_spans)
    area = _per_span("area", area, n_spans)
    section_depth = _per_span("section_depth", section_depth, n_spans)
    damage = healthy if damage is None else damage
    if isinstance(damage, SinhaCrack) and not 0 <= damage.position <= length:
        raise ValueError(
            f"damage position {damage.position:g} m is outside the beam [0, {length:g}] m"
        )

    counts = distribute_elements(elements, spans)
    one_section = isinstance(second_moment, float) and isinstance(area, float)
    uniform = one_section and bool(
        np.allclose(spans / counts, length / elements, rtol=1e-12, atol=0)
    )
    if uniform:  # equal elements and one section over the whole beam
        groups = [(0.0, elements, length / elements, second_moment, area)]
        nodes = np.arange(elements + 1) * (length / elements)
    else:  # span by span: its own element length and section
        starts = np.array([s.position for s in supports[:-1]])
        groups = list(
            zip(
                starts,
                counts,
                spans / counts,
                np.broadcast_to(second_moment, (n_spans,)),
                np.broadcast_to(area, (n_spans,)),
                strict=True,
            )
        )
        nodes = np.concatenate(
            [x0 + np.arange(n) * h for x0, n, h, _, _ in groups] + [[length]]
        )
    ke, me = [], []
    for x0, n, h, inertia, section_area in groups:
        x_gauss = x0 + (np.arange(n)[:, None] + _GAUSS_X[None, :]) * h
        factor = np.asarray(damage(x_gauss), dtype=float)
        if (
            factor.shape != x_gauss.shape
            or not np.all(np.isfinite(factor))
            or np.any(factor <= 0)
        ):
            raise ValueError(
                "the stiffness factor must be finite and > 0 along the span"
            )
        ke.append(element_stiffness(youngs_modulus * inertia * factor, h))
        me.append(
            np.broadcast_to(consistent_mass(density * section_area, h), (n, 4, 4))
        )
    k, m = _assemble(np.concatenate(ke)), _assemble(np.concatenate(me))
    support_nodes = np.concatenate([[0], np.cumsum(counts)])
    fixed = []
    for sup, node in zip(supports, support_nodes, strict=True):
        for dof, stiffness in (
            (2 * node, sup.vertical),
            (2 * node + 1, sup.rotational),
        ):
            if math.isinf(stiffness):
                fixed.append(dof)
            elif stiffness > 0:
                k[dof, dof] += stiffness
    free = np.setdiff1d(np.arange(k.shape[0]), fixed)
    k_free = k[np.ix_(free, free)]
    return BeamModel(
        length=length,
        elements=elements,
        youngs_modulus=youngs_modulus,
        density=density,
        second_moment=second_moment,
        area=area,
        section_depth=section_depth,
        width=width,
        damage=damage,
        stiffness=k_free,
        mass=m[np.ix_(free, free)],
        free_dofs=free,
        supports=supports,
        nodes=nodes,
        uniform=uniform,
        stiffness_full=k,
        support_nodes=support_nodes,
        element_groups=tuple(
            (float(x0), int(n), float(h), float(inertia))
            for x0, n, h, inertia, _ in groups
        ),
    )


def _assemble(element_matrices: np.ndarray) -> np.ndarray:
    """Dense matrix over all DOFs of a beam's (n_elements, 4, 4) element matrices."""
    elements = element_matrices.shape[0]
    ndof = 2 * (elements + 1)
    out = np.zeros((ndof, ndof))
    idx = 2 * np.arange(elements)[:, None] + np.arange(4)[None, :]
    rows = np.repeat(idx, 4, axis=1)
    cols = np.tile(idx, (1, 4))
    np.add.at(
        out,
        (rows.ravel(), cols.ravel()),
        element_matrices.reshape(elements, 16).ravel(),
    )
    return out


def stiffness_change(fe: BeamModel, taper) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness of the flexural rigidity ``EI0(x) taper(x)`` of the beam ``fe``.

    A crack whose stiffness factor is ``1 - loss * taper(x)``
    (:class:`bdpd.damage.SinhaCrack`) gives the stiffness ``K0 - loss * T`` with
    ``T`` this matrix: linear in the loss, so every depth of one crack is the same
    ``K0`` and ``T`` (element stiffnesses integrated at the same Gauss points as
    :func:`beam_model`; support springs are not in ``T``).

    Parameters
    ----------
    fe : BeamModel
        The healthy beam (its elements, sections and supports).
    taper : callable
        ``taper(x)`` at positions [m], >= 0.

    Returns
    -------
    t, t_full : ndarray
        ``T`` over the free DOFs and over all DOFs [N m-1, N, N m].
    """
    ke = []
    for x0, n, h, inertia in fe.element_groups:
        x_gauss = x0 + (np.arange(n)[:, None] + _GAUSS_X[None, :]) * h
        factor = np.asarray(taper(x_gauss), dtype=float)
        if factor.shape != x_gauss.shape or not np.all(np.isfinite(factor)):
            raise ValueError("the taper must be finite along the span")
        ke.append(element_stiffness(fe.youngs_modulus * inertia * factor, h))
    t_full = _assemble(np.concatenate(ke))
    return t_full[np.ix_(fe.free_dofs, fe.free_dofs)], t_full


def _per_span(name: str, value, n_spans: int) -> float | tuple[float, ...]:
    """A section property for the whole beam (a float) or one per span (a tuple; all
    equal collapses to the float)."""
    if np.ndim(value) == 0:
        return _checks.positive(name, value)
    values = [_checks.positive(f"{name}[{i}]", v) for i, v in enumerate(value)]
    if len(values) != n_spans:
        raise ValueError(f"{name}: one value per span ({n_spans}), got {len(values)}")
    return values[0] if len(set(values)) == 1 else tuple(values)


def closed_form_frequencies(
    span: float, flexural_rigidity: float, mass_per_length: float, modes: int = 3
) -> np.ndarray:
    """Natural frequencies of a simply supported Euler-Bernoulli beam [Hz].

    ``f_n = (n^2 pi / (2 L^2)) sqrt(EI / (rho A))``.
    """
    n = np.arange(1, modes + 1)
    return n**2 * np.pi / (2 * span**2) * np.sqrt(flexural_rigidity / mass_per_length)


__all__ = [
    "BeamModel",
    "Section",
    "Support",
    "TABLE2",
    "beam_model",
    "check_supports",
    "closed_form_frequencies",
    "damaged_bearing",
    "distribute_elements",
    "simple_supports",
    "spans_of",
    "stiffness_change",
    "table2_section",
]
