"""Damage detection under uncertainty: campaigns, blind detectors, localisation.

The paper (§7.4) leaves open how damage can be detected when every pass takes its own
transverse position; this module answers it statistically. A *campaign* observes the
healthy (baseline) and the current (monitoring) state of the bridge with ``N`` passes
each; every pass draws its own transverse position (Blab–Litzka), its own sensor noise,
and the campaign uses one (possibly wrong) inversion truck. The apparent profiles of
each state are averaged and their difference, the campaign's BDPD on the common grid
(:func:`campaign_bdpd`), is scored by *detectors*:

``bdpd_peak`` (blind)
    max |BDPD| over the span [m].
``scan`` (blind)
    a matched-filter scan over candidate damage positions: the BDPD's amplitude
    ``a_k = <BDPD, t_k> / <t_k, t_k>`` on each template ``t_k`` of a bank
    (:func:`template_bank`: the noise-free BDPD of a reference crack at ``x_k`` on the
    *nominal* bridge, smooth road, nominal truck), standardised by its healthy mean and
    standard deviation, ``z_k = (a_k - mu_k) / sigma_k``; the statistic is ``max_k z_k``
    (a generalised-likelihood scan with unknown position; the look-elsewhere effect is
    in the threshold, calibrated on the maximum). Its argmax is the estimated position,
    and ``a_k`` through the nominal amplitude-vs-depth curve the estimated depth
    (:func:`size_crack`).
``mahalanobis`` (blind)
    the squared Mahalanobis distance of the BDPD from the healthy-vs-healthy
    distribution (Worden, Manson & Fieller 2000, outlier analysis), with a Ledoit–Wolf
    shrunk correlation matrix (:func:`fit_healthy`): the BDPD has ~400 correlated
    points and fewer healthy campaigns.
``oracle_matched`` (ORACLE)
    the matched-filter amplitude on the noise-free BDPD of a crack at the *true*
    position on the *true* bridge: knowledge nobody has in the field, kept only as an
    upper reference.

The blind detectors use only the campaigns' BDPDs, the nominal models and healthy
campaigns (:mod:`bdpd.study.analysis.detection` keeps the healthy sets used for
fitting, for the threshold and for the false-alarm rate apart).

Multi-pass averaging is exact and cheap on a beam: the whole chain (VBI, inversion) is
affine in the road profile and linear in the noise, and a carpet track at ``y`` is the
linear interpolation of its two neighbouring grid lines, so a pass at ``y`` is the same
interpolation of the passes along those grid lines (computed once and cached), and the
average of N apparent profiles is the inversion of the averaged accelerations.

Positioning along the road (issue 18; ``measurement.chainage_error_sd``,
``chainage_scale_sd``, ``registration``): a pass's signals do not depend on where it
is *declared* to be, only its AP's x axis does, so each pass is inverted on its own
and its AP placed at its declared positions ``e + (1 + k) x``; with registration each
pass is registered onto the campaign's reference pass (the first healthy pass, as in
``bdpd campaign``) from the APs and declared positions alone, an ambiguous one left
out of its state's average (:func:`campaign`).
"""

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from bdpd.inversion import apparent_profile
from bdpd.noise import noise_std
from bdpd.road import Carpet, SampledProfile
from bdpd.scenario import (
    GRID_POINTS,
    ModelCache,
    deck_width,
    resolve,
    run_pair,
    run_pairs,
)
from bdpd.transverse import DEFAULT_COVERAGE, laplace_scale
from bdpd.truck_errors import sample_multipliers
from bdpd.vbi import AxlePassResult, Crossing, simulate_pass
from bdpd.vehicle import PROPERTY_NAMES, QuarterCar, as_linear
from bdpd.vehicle.scaling import scaled_vehicle

BLIND_DETECTORS = ("bdpd_peak", "scan", "mahalanobis")
"""Detectors that see only the measured BDPDs, the nominal models and healthy data."""
ORACLE_DETECTORS = ("oracle_matched",)
"""Detectors that use the simulation's truth (reference only)."""
DETECTORS = (*BLIND_DETECTORS, *ORACLE_DETECTORS)
SIGNATURE_BLOCK = 64
"""Crack signatures run as one batch by :func:`nominal_bdpds`."""
LEAD_IN_ROADS = 64
"""Independent lead-in roads of a detection study (``road.lead_in > 0``): each pass
of a campaign draws one of them (a bank keeps every pass a sum of cached responses)."""
SIGMA_FLOOR = 1e-9
"""Smallest standard deviation of a scan amplitude (in reference-crack units) and,
times the largest template value, of a BDPD point [m]: healthy campaigns without any
uncertainty are identical, and their spread would otherwise be 0."""


# --------------------------------------------------------------------------- campaigns


@dataclass(eq=False)
class TrackResponses:
    """Forward passes along the carpet's grid lines, cached, interpolated to any y.

    Exact for beam bridges, whose response does not depend on the transverse position:
    every output of a pass is affine in the road profile, and ``carpet.track(y)`` is
    the affine combination of the two neighbouring grid lines.
    """

    cross: Crossing
    vehicle: QuarterCar
    carpet: Carpet | None
    solver: str
    tol: float
    lead: "LeadInBank | None" = None
    _lines: dict = field(default_factory=dict)

    def _line(self, j: int):
        if j not in self._lines:
            from bdpd.road import SmoothProfile

            road = SmoothProfile() if self.carpet is None else _GridLine(self.carpet, j)
            if self.carpet is not None and not isinstance(self.vehicle, QuarterCar):
                # a sampled profile: the exact segment slopes of carpet.track(y), which
                # tyre damping reads (dr/dt = v dr/dx), not a central difference
                road = SampledProfile(self.carpet.x, self.carpet.z[j])
            res = simulate_pass(
                self.cross, self.vehicle, road, solver=self.solver, tol=self.tol
            )
            if isinstance(res, AxlePassResult):  # every sensor, the vehicle's order
                st = res.initial_state
                self._lines[j] = (
                    np.stack(list(res.sensor_accelerations().values())),
                    np.concatenate([st.displacement, st.velocity, st.contact_rate]),
                )
            else:
                self._lines[j] = (
                    np.stack([res.body_acceleration, res.axle_acceleration]),
                    np.array(res.initial_state),
                )
        return self._lines[j]

    def at(self, y: float, lead: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(accelerations (2, steps), initial state (4,)) of a pass at position ``y``,
        entering the record after lead-in road ``lead`` of :attr:`lead` (if any)."""
        acc, st = self._at(y)
        if lead is None or self.lead is None:
            return acc, st
        da, ds = self.lead.delta(lead)
        return acc + da, st + ds

    def _at(self, y: float) -> tuple[np.ndarray, np.ndarray]:
        if self.carpet is None:
            return self._line(0)
        ys = self.carpet.y
        if not ys[0] - 1e-9 <= y <= ys[-1] + 1e-9:
            raise ValueError(
                f"the wheel at y = {y:g} m is off the carpet [{ys[0]:g}, {ys[-1]:g}] m"
            )
        j = int(np.clip(np.searchsorted(ys, y, side="right") - 1, 0, ys.size - 2))
        w = (y - ys[j]) / (ys[j + 1] - ys[j])
        a0, s0 = self._line(j)
        if w == 0:
            return a0, s0
        a1, s1 = self._line(j + 1)
        return (1 - w) * a0 + w * a1, (1 - w) * s0 + w * s1


@dataclass(eq=False)
class LeadInBank:
    """What independent lead-in roads add to a recorded pass (exact by linearity).

    The chain is affine in the road, and a vehicle on a flat lead-in at the record's
    start elevation arrives at rest, exactly as a pass that starts there; so a pass
    with lead-in road ``j`` is the cached pass plus the response to the lead-in's
    deviation from that flat road (zero on the record), minus the response to no
    road, both on the crossing ``long_cross`` that starts ``lead_in`` earlier.

    Attributes
    ----------
    long_cross : Crossing
        The crossing with ``approach + lead_in``.
    vehicle : QuarterCar
    roads : list of profiles
        The lead-in roads (each :func:`bdpd.scenario.lead_in_road`).
    x_join : float
        Start of the record, ``-approach`` [m].
    record_x : ndarray
        Positions of the recorded samples (the short crossing's ``x``).
    """

    long_cross: Crossing
    vehicle: QuarterCar
    solver: str
    tol: float
    roads: list
    x_join: float
    record_x: np.ndarray
    _deltas: dict = field(default_factory=dict)

    def _record(self, res) -> tuple[np.ndarray, np.ndarray]:
        acc = np.stack([res.body_acceleration, res.axle_acceleration])
        st = np.stack(
            [
                res.body_displacement,
                res.axle_displacement,
                res.body_velocity,
                res.axle_velocity,
            ]
        )
        x = res.x
        out_a = np.array([np.interp(self.record_x, x, c) for c in acc])
        out_s = np.array([np.interp(self.record_x[0], x, c) for c in st])
        return out_a, out_s

    def delta(self, j: int) -> tuple[np.ndarray, np.ndarray]:
        """(accelerations, entry state) added by lead-in road ``j``."""
        if "zero" not in self._deltas:
            from bdpd.road import SmoothProfile

            self._deltas["zero"] = self._record(
                simulate_pass(
                    self.long_cross,
                    self.vehicle,
                    SmoothProfile(),
                    solver=self.solver,
                    tol=self.tol,
                )
            )
        if j not in self._deltas:
            road = _Deviation(self.roads[j], self.x_join)
            a, st = self._record(
                simulate_pass(
                    self.long_cross,
                    self.vehicle,
                    road,
                    solver=self.solver,
                    tol=self.tol,
                )
            )
            a0, s0 = self._deltas["zero"]
            self._deltas[j] = (a - a0, st - s0)
        return self._deltas[j]


class _Deviation:
    """A lead-in road minus its value at the join, and zero from the join on."""

    def __init__(self, lead, x_join: float) -> None:
        self.lead, self.x_join = lead, x_join
        self.level = float(lead.elevation(np.array([x_join]))[0])

    def elevation(self, x):
        x = np.asarray(x, dtype=float)
        out = np.zeros_like(x)
        before = x < self.x_join
        out[before] = self.lead.elevation(x[before]) - self.level
        return out

    def describe(self) -> dict:
        return {"kind": "lead-in deviation"}


class _GridLine:
    """Road profile of one grid line of a carpet (exact samples, no interpolation in y)."""

    def __init__(self, carpet: Carpet, j: int) -> None:
        self.x, self.z = carpet.x, carpet.z[j]

    def elevation(self, x):
        return np.interp(x, self.x, self.z)

    def describe(self) -> dict:
        return {"kind": "carpet grid line"}


def signature_scenario(scenario: Mapping, *, at: float, depth: float) -> dict:
    """The resolved scenario of a crack's signature: ``scenario``'s bridge with a
    crack at ``at`` (fraction of the span) of ``depth``, a smooth road, the exact
    truck, true initial conditions, no noise, no wander and exact positions."""
    return resolve(
        {
            **{k: dict(v) for k, v in scenario.items()},
            "road": {**scenario.get("road", {}), "class": "smooth"},
            "damage": {**scenario.get("damage", {}), "depth": depth, "at": at},
            "measurement": {
                **scenario.get("measurement", {}),
                "snr_db": None,
                "chainage_error_sd": 0.0,
                "chainage_scale_sd": 0.0,
                "registration": "none",
            },
            "inversion": {k: 1.0 for k in PROPERTY_NAMES}
            | {"initial_conditions": "true"},
            "wander": {"baseline": 0.0, "monitoring": 0.0},
        }
    )


def nominal_bdpds(
    scenario: Mapping, cracks: Sequence[tuple[float, float]], *, cache: ModelCache
) -> np.ndarray:
    """Noise-free BDPDs [m] on the grid of cracks ``(at, depth)`` on ``scenario``'s
    bridge (:func:`signature_scenario`), shape (cracks, G): the signatures a perfect
    measurement gives, their pairs run as one batch (:func:`bdpd.scenario.run_pairs`).
    """
    out = []
    for b0 in range(0, len(cracks), SIGNATURE_BLOCK):  # memory: a block at a time
        block = cracks[b0 : b0 + SIGNATURE_BLOCK]
        pairs = run_pairs(
            [signature_scenario(scenario, at=at, depth=d) for at, d in block],
            seeds=[0] * len(block),
            cache=cache,
            resolved=True,
        )
        out += [res.bdpd_true for res in pairs]
    return np.array(out).reshape(len(cracks), -1)


def nominal_bdpd(
    scenario: Mapping, *, at: float, depth: float, cache: ModelCache
) -> tuple[np.ndarray, np.ndarray]:
    """Noise-free BDPD [m] of a crack at ``at`` (fraction of the span) and ``depth``
    (:func:`signature_scenario`). Returns the grid [m] and the BDPD on it."""
    res = run_pair(
        signature_scenario(scenario, at=at, depth=depth),
        seed=0,
        cache=cache,
        resolved=True,
    )
    return res.x, res.bdpd_true


@dataclass(frozen=True)
class TemplateBank:
    """Crack signatures at candidate positions and their variation with depth.

    Attributes
    ----------
    positions : ndarray, shape (K,)
        Candidate crack positions, fractions of the span.
    templates : ndarray, shape (K, G)
        BDPD [m] of a crack of ``depth`` at each position (:func:`nominal_bdpd`).
    depth : float
        Crack depth of the templates (fraction of H).
    sizing_depths : ndarray, shape (D,)
        Depths of the sizing curves, increasing from 0.
    sizing_curves : ndarray, shape (K, D, G)
        BDPD [m] of a crack at position k of each sizing depth (0 for depth 0): the
        nominal model's BDPD-vs-depth curves (:func:`size_crack`).
    """

    positions: np.ndarray
    templates: np.ndarray
    depth: float
    sizing_depths: np.ndarray
    sizing_curves: np.ndarray


def template_bank(
    scenario: Mapping,
    positions: Sequence[float],
    *,
    depth: float,
    sizing_depths: Sequence[float] = (),
    cache: ModelCache | None = None,
) -> TemplateBank:
    """Template bank of ``scenario``'s bridge at ``positions`` (fractions of the span).

    Pass the *nominal* model for a blind detector. ``sizing_depths`` (increasing,
    without 0) add the BDPD-vs-depth curves used by :func:`size_crack`.
    """
    cache = ModelCache(max_size=4) if cache is None else cache
    positions = np.asarray(positions, dtype=float)
    depths = np.asarray(sizing_depths, dtype=float)
    wanted = list(depths) if depth in depths else [*depths, depth]
    found = nominal_bdpds(
        scenario, [(p, d) for p in positions for d in wanted], cache=cache
    ).reshape(positions.size, len(wanted), -1)
    curves = np.zeros((positions.size, depths.size + 1, found.shape[2]))
    curves[:, 1:] = found[:, : depths.size]
    templates = found[:, wanted.index(depth)]
    return TemplateBank(
        positions=positions,
        templates=templates,
        depth=float(depth),
        sizing_depths=np.concatenate([[0.0], depths]),
        sizing_curves=curves,
    )


@dataclass(frozen=True)
class HealthyModel:
    """What the blind detectors learn from healthy-vs-healthy campaigns.

    Attributes
    ----------
    mean : ndarray (G,)
        Mean healthy BDPD [m].
    scale : ndarray (G,)
        Per-point standard deviation [m] (floored at :data:`SIGMA_FLOOR` x the
        largest template value).
    precision : ndarray (G, G)
        Inverse of the Ledoit–Wolf shrunk correlation matrix of the standardised BDPD.
    shrinkage : float
        Ledoit–Wolf shrinkage intensity towards the identity, in [0, 1].
    filters : ndarray (K, G)
        Whitened templates ``P u_k / (u_k^T P u_k)`` acting on the standardised
        BDPD (``u_k`` = template / scale): the generalised least-squares amplitude.
    amplitude_sd : ndarray (K,)
        Standard deviation of that amplitude under the healthy model,
        ``(u_k^T P u_k)^-1/2``.
    sizing : ndarray (K, D)
        Amplitude of each sizing curve of the bank on its own position's filter.
    """

    mean: np.ndarray
    scale: np.ndarray
    precision: np.ndarray
    shrinkage: float
    filters: np.ndarray
    amplitude_sd: np.ndarray
    sizing: np.ndarray


def ledoit_wolf(x: np.ndarray) -> tuple[np.ndarray, float]:
    """Ledoit–Wolf (2004) shrunk covariance of rows ``x`` (n, p), target ``m I``.

    ``sigma = s m I + (1 - s) S`` with ``S`` the (biased) sample covariance,
    ``m = tr S / p`` and the intensity ``s = min(b^2, d^2) / d^2`` of Ledoit & Wolf,
    "A well-conditioned estimator for large-dimensional covariance matrices",
    J. Multivariate Anal. 88 (2004), Lemma 3.2/3.3 (Frobenius norms divided by p).
    Returns (covariance, intensity); the identity if the rows are all equal.
    """
    x = np.asarray(x, dtype=float)
    n, p = x.shape
    xc = x - x.mean(axis=0)
    s = xc.T @ xc / n
    m = np.trace(s) / p
    d2 = np.sum((s - m * np.eye(p)) ** 2) / p
    if d2 <= 0:
        return (m if m > 0 else 1.0) * np.eye(p), 1.0
    b2_bar = (np.sum(np.sum(xc * xc, axis=1) ** 2) - n * np.sum(s * s)) / (n * n * p)
    shrink = float(min(max(b2_bar, 0.0), d2) / d2)
    return shrink * m * np.eye(p) + (1 - shrink) * s, shrink


def fit_healthy(curves: np.ndarray, bank: TemplateBank) -> HealthyModel:
    """Fit the blind detectors on healthy-vs-healthy BDPDs ``curves`` (n, G)."""
    x = np.asarray(curves, dtype=float)
    if x.ndim != 2 or x.shape[0] < 2:
        raise ValueError("fitting the detectors needs at least 2 healthy campaigns")
    floor = SIGMA_FLOOR * float(np.max(np.abs(bank.templates)))
    mean = x.mean(axis=0)
    scale = np.maximum(x.std(axis=0), floor)
    cov, shrink = ledoit_wolf((x - mean) / scale)
    precision = np.linalg.inv(cov)
    u = bank.templates / scale
    pu = u @ precision  # (K, G); precision is symmetric
    q = np.einsum("kg,kg->k", pu, u)
    filters = pu / q[:, None]
    sizing = np.einsum("kdg,kg->kd", bank.sizing_curves / scale, filters)
    return HealthyModel(
        mean=mean,
        scale=scale,
        precision=precision,
        shrinkage=shrink,
        filters=filters,
        amplitude_sd=1.0 / np.sqrt(q),
        sizing=sizing,
    )


@dataclass(frozen=True)
class ScanResult:
    """Scan statistic and its estimates for campaigns (arrays of length n)."""

    statistic: np.ndarray
    position: np.ndarray
    amplitude: np.ndarray
    depth: np.ndarray


def size_crack(
    healthy: HealthyModel, bank: TemplateBank, k: np.ndarray, amplitude: np.ndarray
) -> np.ndarray:
    """Crack depth from amplitudes on filters ``k`` (the nominal depth curves).

    Linear between the curves' depths, clipped to their range (0 to the deepest).
    """
    out = np.empty(len(k))
    for i, (kk, a) in enumerate(zip(k, amplitude, strict=True)):
        curve = np.maximum.accumulate(healthy.sizing[kk])  # monotonic for interp
        out[i] = np.interp(a, curve, bank.sizing_depths)
    return out


def scan(curves: np.ndarray, bank: TemplateBank, healthy: HealthyModel) -> ScanResult:
    """The scan detector, its estimated crack position (fraction of L) and depth.

    For each candidate position the generalised least-squares amplitude of the
    template in the healthy covariance, ``a_k = u_k^T P z / (u_k^T P u_k)`` with
    ``z`` the standardised BDPD, and its signal-to-noise ratio ``a_k / sd_k``; the
    statistic is the largest ratio (a crack softens the bridge: one-sided), its
    position the estimate, its amplitude sized by :func:`size_crack`.
    """
    z = (np.asarray(curves) - healthy.mean) / healthy.scale
    amp = z @ healthy.filters.T
    snr = amp / healthy.amplitude_sd
    k = np.argmax(snr, axis=1)
    rows = np.arange(len(k))
    a = amp[rows, k]
    return ScanResult(
        statistic=snr[rows, k],
        position=bank.positions[k],
        amplitude=a,
        depth=size_crack(healthy, bank, k, a),
    )


def mahalanobis(curves: np.ndarray, healthy: HealthyModel) -> np.ndarray:
    """Squared Mahalanobis distance [-] of BDPDs (n, G) from the healthy model."""
    z = (np.asarray(curves) - healthy.mean) / healthy.scale
    return np.einsum("ng,gh,nh->n", z, healthy.precision, z)


def bdpd_peak(curves: np.ndarray) -> np.ndarray:
    """max |BDPD| [m] of each campaign."""
    return np.max(np.abs(np.asarray(curves)), axis=1)


@dataclass(frozen=True)
class Multiplier:
    """Normal multiplier of a true bridge property relative to the nominal model.

    ``per``: ``campaign`` (one draw for both states) or ``state`` (drawn anew for the
    healthy and the current state: the environmental variation between visits).
    """

    mean: float = 1.0
    sd: float = 0.0
    per: str = "campaign"


@dataclass(frozen=True)
class Uncertainty:
    """Random draws of one campaign.

    Attributes
    ----------
    truck_sd : float
        sigma of the N(1, sd^2) multipliers of the five inversion-truck properties
        (paper §7.3: 0.1); 0 = the exact model.
    wander_sigma : float or None
        Blab–Litzka sigma [m] of each pass's transverse offset; None = every pass on
        the nominal track.
    coverage : float
        Central probability the offsets are drawn from (paper: 0.987).
    bridge_stiffness, bridge_mass : Multiplier or None
        The true bridge's EI and mass over the nominal model's (None: exact).
    """

    truck_sd: float = 0.1
    wander_sigma: float | None = 0.25
    coverage: float = DEFAULT_COVERAGE
    bridge_stiffness: Multiplier | None = None
    bridge_mass: Multiplier | None = None


BRIDGE_NODE_SPREAD = 2.0
"""Interpolation nodes of an uncertain bridge multiplier: mean and mean +- this many
sd (a quadratic in the multiplier through three forward models)."""


def multiplier_nodes(m: Multiplier | None) -> tuple[float, ...]:
    """Multipliers the forward model is computed at: 1 (exact), the mean (sd 0), or
    the mean and mean +- :data:`BRIDGE_NODE_SPREAD` sd."""
    if m is None:
        return (1.0,)
    if m.sd == 0:
        return (m.mean,)
    h = BRIDGE_NODE_SPREAD * m.sd
    return (m.mean - h, m.mean, m.mean + h)


def lagrange_weights(nodes: Sequence[float], value: float) -> np.ndarray:
    """Weights of the Lagrange polynomial through ``nodes`` evaluated at ``value``."""
    x = np.asarray(nodes, dtype=float)
    w = np.ones(x.size)
    for i in range(x.size):
        for j in range(x.size):
            if i != j:
                w[i] *= (value - x[j]) / (x[i] - x[j])
    return w


def bridge_draws(uncertainty: Uncertainty, seed: np.random.SeedSequence) -> np.ndarray:
    """True-bridge multipliers (state, [stiffness, mass]) of one campaign.

    ``per: campaign`` gives both states the same draw; ``per: state`` draws the
    current state anew (the healthy state keeps the first draw).
    """
    z = np.random.default_rng(seed).standard_normal((2, 2))  # (state, property)
    out = np.ones((2, 2))
    for j, m in enumerate((uncertainty.bridge_stiffness, uncertainty.bridge_mass)):
        if m is None:
            continue
        zj = z[:, j] if m.per == "state" else np.full(2, z[0, j])
        out[:, j] = m.mean + m.sd * zj
    return out


@dataclass(frozen=True, eq=False)
class BridgeMixture:
    """Passes over a bridge with uncertain stiffness and mass: the weighted sum of
    forward models at interpolation nodes (:func:`lagrange_weights`), exact at the
    nodes and quadratic in each multiplier between them."""

    responses: tuple[TrackResponses, ...]
    weights: np.ndarray

    @property
    def cross(self) -> Crossing:
        return self.responses[0].cross

    @property
    def vehicle(self) -> QuarterCar:
        return self.responses[0].vehicle

    def at(self, y: float, lead: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(accelerations (2, steps), initial state (4,)) of a pass at ``y``."""
        if len(self.responses) == 1:
            return self.responses[0].at(y, lead)
        acc, st = 0.0, 0.0
        for r, w in zip(self.responses, self.weights, strict=True):
            a, s0 = r.at(y, lead)
            acc, st = acc + w * a, st + w * s0
        return acc, st


@dataclass(frozen=True)
class Campaign:
    """One simulated campaign: its BDPD and, with positioning errors, the passes'
    positions.

    Attributes
    ----------
    bdpd : ndarray (G,)
        BDPD [m] on the common grid (0 to L).
    chainage : ndarray (2, state, pass) or None
        TRUE positioning errors (offset e [m], scale error k [-]) of every pass:
        declared position = e + (1 + k) x (None without positioning errors).
    registrations : tuple of tuple of Registration, or None
        Registration of every pass (state, pass) onto the reference pass (the first
        healthy pass, whose own is the identity); None without
        ``measurement.registration``.
    """

    bdpd: np.ndarray
    chainage: np.ndarray | None = None
    registrations: tuple | None = None

    def dropped(self) -> np.ndarray:
        """Passes of each state left out of its average because their registration
        was ambiguous (flagged), shape (2,)."""
        if self.registrations is None:
            return np.zeros(2, dtype=int)
        return np.array([sum(r.flagged for r in regs) for regs in self.registrations])


def positioning(s: Mapping) -> bool:
    """Whether scenario ``s`` draws positioning errors along the road or registers
    the passes (``measurement.chainage_error_sd``/``chainage_scale_sd`` > 0 or
    ``measurement.registration`` not ``none``)."""
    m = s["measurement"]
    return (
        m["chainage_error_sd"] > 0
        or m["chainage_scale_sd"] > 0
        or m["registration"] != "none"
    )


CHAINAGE_CHILD = 5
"""Child of a campaign's seed its positioning errors are drawn from (0-2: wander,
truck, noise; 3: the true bridge; 4: the lead-in roads): the last, so that every
other stream keeps its values."""


def campaign_chainage_errors(
    s: Mapping, passes: int, *, seed: np.random.SeedSequence
) -> np.ndarray:
    """Positioning errors of a campaign's passes, (2, state, pass).

    ``[0]``: offsets e [m] ~ N(0, ``measurement.chainage_error_sd``), ``[1]``: scale
    errors k [-] ~ N(0, ``measurement.chainage_scale_sd``) of the declared positions
    ``e + (1 + k) x``, one per pass of each state; from the two children of child
    :data:`CHAINAGE_CHILD` of the campaign's ``seed`` (stateless: independent of how
    many children were spawned before).
    """
    m = s["measurement"]
    ss = np.random.SeedSequence(
        seed.entropy, spawn_key=(*seed.spawn_key, CHAINAGE_CHILD)
    )
    out = np.zeros((2, 2, passes))
    for j, (child, sd) in enumerate(
        zip(ss.spawn(2), (m["chainage_error_sd"], m["chainage_scale_sd"]), strict=True)
    ):
        if sd > 0:
            out[j] = sd * np.random.default_rng(child).standard_normal((2, passes))
    return out


def campaign_bdpd(
    s: Mapping,
    *,
    healthy: "TrackResponses | BridgeMixture",
    current: "TrackResponses | BridgeMixture",
    passes: int,
    uncertainty: Uncertainty,
    seed: np.random.SeedSequence,
    lead_roads: int = 0,
) -> np.ndarray:
    """BDPD [m] on the common grid of one campaign (:func:`campaign`'s ``bdpd``)."""
    return campaign(
        s,
        healthy=healthy,
        current=current,
        passes=passes,
        uncertainty=uncertainty,
        seed=seed,
        lead_roads=lead_roads,
    ).bdpd


def campaign(
    s: Mapping,
    *,
    healthy: "TrackResponses | BridgeMixture",
    current: "TrackResponses | BridgeMixture",
    passes: int,
    uncertainty: Uncertainty,
    seed: np.random.SeedSequence,
    lead_roads: int = 0,
) -> Campaign:
    """One campaign of ``passes`` passes per state: its BDPD [m] on the common grid.

    ``s`` is the resolved scenario (its ``measurement.snr_db``, ``road.track``,
    inversion initial conditions and errors, drift removal and positioning keys are
    used); ``healthy`` and ``current`` give the passes of the baseline and monitoring
    states. With ``lead_roads`` > 0 every pass draws one of that many lead-in roads
    (:class:`LeadInBank`) and enters the record in its own state.

    Without positioning errors (:func:`positioning`) the accelerations of each state
    are averaged and inverted once. With them every pass is inverted on its own, its
    AP placed at its declared positions ``e + (1 + k) x``
    (:func:`campaign_chainage_errors`) and, with ``measurement.registration``,
    registered onto the reference pass -- the first pass of the healthy state, at its
    own declared positions, as in ``bdpd campaign`` (:func:`register_campaign`); the
    APs of each state are then averaged on the grid (:func:`_positioned_campaign`).
    """
    from bdpd.drift import approach_mask, remove_drift
    from bdpd.scenario import DRIFT_SKIP_S, inversion_initial_conditions

    lead_seed = np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, 4))
    pos_seed, truck_seed, noise_seed = seed.spawn(3)
    rng = np.random.default_rng(pos_seed)
    y0 = s["road"]["track"] * deck_width(s)
    if uncertainty.wander_sigma is None:
        offsets = np.zeros((2, passes))
    else:
        b = laplace_scale(uncertainty.wander_sigma)
        p = (1 - uncertainty.coverage) / 2 + uncertainty.coverage * rng.random(
            (2, passes)
        )
        offsets = np.where(p < 0.5, b * np.log(2 * p), -b * np.log(2 * (1 - p)))
    if uncertainty.truck_sd > 0:
        mult = sample_multipliers(1, sd=uncertainty.truck_sd, seed=truck_seed)[0]
    else:
        mult = np.ones(len(PROPERTY_NAMES))
    model = scaled_vehicle(
        healthy.vehicle, dict(zip(PROPERTY_NAMES, mult, strict=True))
    )
    multi = not isinstance(healthy.vehicle, QuarterCar)
    snr = s["measurement"]["snr_db"]
    noise_rng = np.random.default_rng(noise_seed)
    leads = (
        np.random.default_rng(lead_seed).integers(0, lead_roads, (2, passes))
        if lead_roads
        else None
    )
    positioned = positioning(s)
    if positioned:
        chainage = campaign_chainage_errors(s, passes, seed=seed)
        recorded = ([], [])
    aps = []
    for state, responses in enumerate((healthy, current)):
        acc_sum = 0.0
        state_sum = 0.0
        for k in range(passes):
            lead = None if leads is None else int(leads[state, k])
            acc, st = responses.at(y0 + offsets[state, k], lead)
            if snr is not None:  # each channel its own sigma from its own rms
                sigma = np.array([noise_std(a, snr_db=snr) for a in acc])
                acc = acc + sigma[:, None] * noise_rng.standard_normal(acc.shape)
            if positioned:  # each pass inverted on its own (the chain is linear)
                recorded[state].append((acc, st))
                continue
            acc_sum = acc_sum + acc
            state_sum = state_sum + st
        if positioned:
            continue
        acc_mean, st_mean = acc_sum / passes, state_sum / passes
        if multi:
            aps.append(
                _axle_profiles(
                    s, model, healthy.vehicle, acc_mean, st_mean, responses, state
                )
            )
            continue
        ap = apparent_profile(
            acc_mean[0],
            acc_mean[1],
            vehicle=model,
            dt=responses.cross.dt,
            initial_conditions=inversion_initial_conditions(
                s, ("baseline", "monitoring")[state]
            ),
            true_state=tuple(st_mean),
        )
        aps.append(ap)
    if positioned:
        return _positioned_campaign(s, model, healthy.cross, recorded, chainage)
    cross = healthy.cross
    if multi:  # the axle-averaged BDPD: each AP on the same bridge positions
        grid = np.linspace(0.0, cross.bridge.length, GRID_POINTS)
        x1 = cross.x[:, 0]
        offsets = aps[0].offsets
        return Campaign(
            np.mean(
                [
                    np.interp(grid, x1 - off, aps[1].profiles[:, c])
                    - np.interp(grid, x1 - off, aps[0].profiles[:, c])
                    for c, off in enumerate(offsets)
                ],
                axis=0,
            )
        )
    x = cross.x
    if s["inversion"]["drift_removal"] == "approach":
        t = cross.dt * np.arange(x.size)
        fit = approach_mask(t, x, skip_s=DRIFT_SKIP_S, bridge_start=0.0)
        aps[1], _ = remove_drift(t, aps[1], aps[0], fit=fit)
    grid = np.linspace(0.0, cross.bridge.length, GRID_POINTS)
    return Campaign(np.interp(grid, x, aps[1]) - np.interp(grid, x, aps[0]))


def register_campaign(
    s: Mapping, passes: Sequence[Sequence[tuple[np.ndarray, np.ndarray]]]
) -> tuple[tuple, ...]:
    """Registration of every pass ``(x declared, AP)`` of every state onto the
    reference pass, ``passes[0][0]`` (its own registration: the identity).

    :func:`bdpd.scenario.registration_of` (:func:`bdpd.registration.register` with
    ``measurement.registration_max_shift`` and, for ``approach_scale``, the scale):
    the registration sees only the APs and the declared positions.
    """
    from bdpd.registration import Registration
    from bdpd.scenario import registration_of

    ref = passes[0][0]
    return tuple(
        tuple(
            Registration.identity()
            if (state, k) == (0, 0)
            else registration_of(s, ref, p)
            for k, p in enumerate(state_passes)
        )
        for state, state_passes in enumerate(passes)
    )


def _positioned_campaign(
    s: Mapping, model, cross: Crossing, recorded: tuple, chainage: np.ndarray
) -> Campaign:
    """The campaign of passes ``recorded`` ((accelerations, entry state) per pass of
    each state) at the declared positions given by ``chainage`` (2, state, pass).

    Each pass is inverted on its own and its AP placed at ``e + (1 + k) x``; with
    ``measurement.registration`` the positions are mapped onto the reference pass's
    (:meth:`bdpd.registration.Registration.to_reference`) and a pass whose
    registration is ambiguous is left out of its state's average (as a field
    engineer drops a pass ``bdpd campaign`` refuses); the APs of each state are
    averaged on the grid (cubic spline, :func:`bdpd.difference.on_grid`).
    """
    from bdpd.difference import on_grid
    from bdpd.scenario import inversion_initial_conditions

    grid = np.linspace(0.0, cross.bridge.length, GRID_POINTS)
    declared = []
    for state, passes in enumerate(recorded):
        ic = inversion_initial_conditions(s, ("baseline", "monitoring")[state])
        declared.append(
            [
                (
                    chainage[0, state, k] + (1.0 + chainage[1, state, k]) * cross.x,
                    apparent_profile(
                        acc[0],
                        acc[1],
                        vehicle=model,
                        dt=cross.dt,
                        initial_conditions=ic,
                        true_state=tuple(st),
                    ),
                )
                for k, (acc, st) in enumerate(passes)
            ]
        )
    regs = None
    placed = declared
    if s["measurement"]["registration"] != "none":
        regs = register_campaign(s, declared)
        placed = [
            [
                (r.to_reference(x), ap)
                for (x, ap), r in zip(d, rs, strict=True)
                if not r.flagged
            ]
            for d, rs in zip(declared, regs, strict=True)
        ]
    means = []
    for state, passes in enumerate(placed):
        if not passes:
            raise ValueError(
                f"measurement.registration: every pass of the "
                f"{('healthy', 'current')[state]} state is ambiguous "
                f"({regs[state][-1].reason}): no pass left to average"
            )
        try:
            means.append(np.mean([on_grid(x, ap, grid) for x, ap in passes], axis=0))
        except ValueError as err:
            raise ValueError(
                f"{err} after the positioning errors (measurement.chainage_error_sd "
                f"= {s['measurement']['chainage_error_sd']:g} m): lengthen "
                "road.approach or road.exit"
            ) from None
    return Campaign(means[1] - means[0], chainage=chainage, registrations=regs)


def _axle_profiles(s, model, vehicle, acc, st, responses, state: int):
    """The apparent profiles (:func:`bdpd.inversion.apparent_profiles`) of a
    multi-axle campaign state's averaged sensor readings ``acc`` (sensors x steps)
    and initial state ``st`` (displacements, velocities, contact rates)."""
    from bdpd.inversion import apparent_profiles
    from bdpd.scenario import inversion_initial_conditions
    from bdpd.vbi import VehicleState

    lin = as_linear(vehicle)
    n = lin.dofs
    return apparent_profiles(
        dict(zip(lin.sensors, acc, strict=True)),
        vehicle=model,
        dt=responses.cross.dt,
        initial_conditions=inversion_initial_conditions(
            s, ("baseline", "monitoring")[state]
        ),
        true_state=VehicleState(
            displacement=st[:n], velocity=st[n : 2 * n], contact_rate=st[2 * n :]
        ),
    )


__all__ = [
    "BLIND_DETECTORS",
    "BridgeMixture",
    "CHAINAGE_CHILD",
    "Campaign",
    "bridge_draws",
    "campaign",
    "campaign_chainage_errors",
    "positioning",
    "register_campaign",
    "lagrange_weights",
    "multiplier_nodes",
    "DETECTORS",
    "ORACLE_DETECTORS",
    "HealthyModel",
    "LEAD_IN_ROADS",
    "LeadInBank",
    "Multiplier",
    "ScanResult",
    "TemplateBank",
    "TrackResponses",
    "Uncertainty",
    "bdpd_peak",
    "campaign_bdpd",
    "fit_healthy",
    "ledoit_wolf",
    "mahalanobis",
    "nominal_bdpd",
    "nominal_bdpds",
    "signature_scenario",
    "scan",
    "size_crack",
    "template_bank",
]
