"""A scenario and its pair of passes: the one call every study is built from.

A scenario is a nested mapping with the sections of the workflow config (``bridge``,
``vehicle``, ``road``, ``damage``, ``measurement``, ``inversion``, ``wander``,
``solver``); :data:`DEFAULTS` holds every key with its default, and :func:`resolve`
fills in defaults and validates, naming the dotted key of any bad value.

:func:`run_pair` then runs the baseline pass over the healthy bridge and the
monitoring pass over the damaged bridge, each at its own transverse position on the
road carpet, with sensor noise, a possibly wrong inversion vehicle and the chosen
initial conditions, and returns the BDPD, its indicators and the true difference of
bridge displacement. Same scenario and seed → the same result, bit for bit.

Seeds: the pair's seed (int or SeedSequence) is split with ``SeedSequence.spawn``
into independent streams for the road carpet, the baseline noise and the monitoring
noise, in that order. A study that wants common random numbers (one road for every
sample) passes its own ``carpet``.
"""

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from bdpd import parameters
from bdpd.beam import table2_section
from bdpd.difference import INDICATORS, bdpd, indicators
from bdpd.measurement import MeasuredPass, measure_pass
from bdpd.modal import modal_bridge
from bdpd.road import Carpet, SmoothProfile, iso8608_carpet, iso8608_profile
from bdpd.simulation import beam_damage
from bdpd.vbi import Crossing, crossing, simulate_pass
from bdpd.vbi.kinematics import pass_kinematics
from bdpd.vehicle import PROPERTY_NAMES, QuarterCar

DEFAULTS: dict[str, dict] = parameters.defaults()
"""Every scenario key with its default (SI units), from the config spec
(:data:`bdpd.parameters.SCENARIO`, which also gives bounds, units and descriptions).
Vehicle defaults are *unverified*."""

OUTPUTS = (*INDICATORS, "bdpd_error")
"""Scalar outputs of a pair: peak, value at the damage, rms, and max |BDPD - truth|."""

GRID_POINTS = 401
"""Points of the common BDPD grid over [0, L] (0.025 m spacing on the 10 m bridge)."""


def resolve(scenario: Mapping | None = None) -> dict:
    """Defaults filled in and every value checked; returns a new nested dict.

    Raises
    ------
    ValueError
        Naming the dotted key (e.g. ``damage.depth``) and the allowed values.
    """
    out = copy.deepcopy(DEFAULTS)
    for section, values in (scenario or {}).items():
        if section not in DEFAULTS:
            raise ValueError(
                f"unknown scenario section {section!r}; allowed: {', '.join(DEFAULTS)}"
            )
        if not isinstance(values, Mapping):
            raise ValueError(f"{section} must be a mapping of keys to values")
        for key, value in values.items():
            if key not in DEFAULTS[section]:
                raise ValueError(
                    f"unknown key {section}.{key}; allowed: {', '.join(DEFAULTS[section])}"
                )
            out[section][key] = value
    _validate(out)
    return out


def _validate(s: dict) -> None:
    """Check and normalise every key by its spec, then the cross-field rules."""
    for p in parameters.SCENARIO:
        s[p.section][p.key] = parameters.check(p, s[p.section][p.key])
    _validate_supports(s)
    _validate_motion(s)
    _validate_initial_conditions(s)
    width = deck_width(s)
    for which in ("baseline", "monitoring"):
        y = wheel_position(s, which)
        if s["bridge"]["model"] == "plate" and not 0 <= y <= width:
            raise ValueError(
                f"wander.{which}: the wheel at y = {y:g} m is off the deck [0, {width:g}] m"
            )
        if s["road"]["class"] != "smooth" and not 0 <= y <= s["road"]["lane_width"]:
            raise ValueError(
                f"wander.{which}: the wheel at y = {y:g} m is off the carpet "
                f"[0, road.lane_width = {s['road']['lane_width']:g}] m"
            )


def _validate_supports(s: dict) -> None:
    """Cross-field rules of supports and bearing damage, naming the key."""
    from bdpd.beam import check_supports

    b, d = s["bridge"], s["damage"]
    beam_only = [
        f"bridge.{k}"
        for k in ("supports", "support_stiffness", "support_rotational_stiffness")
        + SECTION_KEYS
        if b[k] is not None
    ] + ["damage.bearing"] * (d["bearing"] is not None)
    if b["model"] != "beam":
        if beam_only:
            raise ValueError(
                f"{beam_only[0]} applies to beam bridges only (the plate is simply "
                "supported on its two transverse edges)"
            )
        if d["span"] != 1:
            raise ValueError("damage.span applies to beam bridges only")
        return
    n = 2 if b["supports"] is None else len(b["supports"])
    given = [k for k in SECTION_KEYS if b[k] is not None]
    if given and len(given) < len(SECTION_KEYS):
        raise ValueError(
            "bridge.second_moment, bridge.area and bridge.section_depth go together "
            f"(given: {', '.join('bridge.' + k for k in given)})"
        )
    for key in given:
        if len(b[key]) not in (1, n - 1):
            raise ValueError(
                f"bridge.{key} must have one value or one per span ({n - 1}), "
                f"got {len(b[key])}"
            )
    for key in ("support_stiffness", "support_rotational_stiffness"):
        if b[key] is not None and len(b[key]) != n:
            raise ValueError(
                f"bridge.{key} must have one value per support ({n}), got {len(b[key])}"
            )
    try:
        check_supports(supports(s, simple=True))
    except ValueError as err:
        raise ValueError(f"bridge.{err}") from None
    if d["span"] > n - 1:
        raise ValueError(
            f"damage.span must be in 1..{n - 1} (the spans), got {d['span']}"
        )
    if d["bearing"] is not None and d["bearing"] > n:
        raise ValueError(
            f"damage.bearing must be in 1..{n} (the supports), got {d['bearing']}"
        )
    if d["bearing"] is None and (
        d["bearing_stiffness"] is not None
        or d["bearing_rotational_stiffness"] is not None
    ):
        raise ValueError(
            "damage.bearing_stiffness and damage.bearing_rotational_stiffness need "
            "damage.bearing (which support)"
        )


DRIFT_SKIP_S = 1.0
"""Seconds at the record start not used to fit the drift (``inversion.drift_removal:
approach``): the suspension's response to the unknown entry state decays there
(1.0 s as in :mod:`bdpd.campaign`)."""


def _validate_initial_conditions(s: dict) -> None:
    """Lead-in and drift removal need a constant-speed pass and a long enough
    approach, naming the key."""
    if s["road"]["lead_in"] > 0 and s["vehicle"]["acceleration"] != 0:
        raise ValueError(
            "road.lead_in needs a constant-speed pass (vehicle.acceleration = 0)"
        )
    if s["inversion"]["drift_removal"] == "approach":
        t = s["road"]["approach"] / s["vehicle"]["speed"]
        if t <= DRIFT_SKIP_S + 10 * s["measurement"]["dt"]:
            raise ValueError(
                f"inversion.drift_removal: approach needs road.approach longer than "
                f"{DRIFT_SKIP_S:g} s of driving plus 10 samples to fit the drift on, "
                f"got {s['road']['approach']:g} m ({t:.3g} s)"
            )


def _validate_motion(s: dict) -> None:
    """An accelerating or braking pass: it must not stop, and it must be sampled up to
    the bridge end (a run-out of at least one step), naming the key."""
    v, a = s["vehicle"]["speed"], s["vehicle"]["acceleration"]
    if a == 0:
        return
    dt, length = s["measurement"]["dt"], bridge_length(s)
    try:
        pass_kinematics(
            length,
            speed=v,
            approach=s["road"]["approach"],
            dt=dt,
            acceleration=a,
            exit=s["road"]["exit"],
        )
    except ValueError as err:
        raise ValueError(f"vehicle.{err}") from None
    step = math.sqrt(max(v * v, v * v + 2 * a * length)) * dt
    if s["road"]["exit"] < step:
        raise ValueError(
            f"road.exit must be at least one step ({step:.3g} m) for an accelerating "
            f"pass (vehicle.acceleration = {a:g}) to be sampled up to the bridge end"
        )


def deck_width(s: Mapping) -> float:
    """Deck width B [m] of the scenario's bridge (Table 2 preset)."""
    return table2_section(s["bridge"]["span"]).width


def wheel_position(s: Mapping, which: str) -> float:
    """Transverse wheel position y [m] of the ``baseline`` or ``monitoring`` pass.

    ``y = road.track * B + wander.<which>``, measured from the deck (and carpet) edge.
    """
    return s["road"]["track"] * deck_width(s) + s["wander"][which]


@dataclass(eq=False)
class ModelCache:
    """Bridge crossings reused between pairs that share a bridge, damage and run.

    Keys are the parts of the scenario that define a crossing; ``max_size`` bounds
    memory (least recently used entries are dropped).
    """

    max_size: int = 8
    _store: dict = field(default_factory=dict)
    _passes: dict = field(default_factory=dict)

    def forward(
        self, s: Mapping, *, damaged: bool, y: float, carpet, vehicle: QuarterCar
    ):
        """The forward pass of the true vehicle at transverse position ``y``, cached.

        Pairs that differ only in what happens after the forward simulation (noise,
        inversion truck, initial conditions) share it; the pass is computed exactly as
        without the cache, so results do not depend on what was cached before.
        """
        plate = s["bridge"]["model"] == "plate"
        key = (
            _crossing_key(s, damaged=damaged, track=y if plate else None),
            y,
            carpet,  # the object itself: held by the key, so never confused with another
            tuple(sorted(vehicle.describe().items())),
            s["solver"]["method"],
            s["solver"]["tol"],
        )
        if key in self._passes:
            res = self._passes.pop(key)
        else:
            cross = self.crossing(s, damaged=damaged, track=y if plate else None)
            road = SmoothProfile() if carpet is None else carpet.track(y)
            res = simulate_pass(
                cross,
                vehicle,
                road,
                solver=s["solver"]["method"],
                tol=s["solver"]["tol"],
            )
        self._passes[key] = res
        while len(self._passes) > 4 * self.max_size:
            self._passes.pop(next(iter(self._passes)))
        return res

    def crossing(self, s: Mapping, *, damaged: bool, track: float | None) -> Crossing:
        key = _crossing_key(s, damaged=damaged, track=track)
        if key in self._store:
            value = self._store.pop(key)
        else:
            value = build_crossing(s, damaged=damaged, track=track)
        self._store[key] = value
        while len(self._store) > self.max_size:
            self._store.pop(next(iter(self._store)))
        return value


CROSSING_KEYS = (
    "bridge.",
    "damage.",
    "vehicle.speed",
    "vehicle.acceleration",
    "road.approach",
    "road.exit",
    "measurement.dt",
)
"""Scenario keys (a trailing ``.``: a whole section) that define a bridge crossing:
pairs that differ in one of them cannot share a crossing (:class:`ModelCache`)."""

PLATE_TRACK_KEYS = ("road.track", "wander.")
"""Keys that move the wheel across a plate deck: a plate's crossing depends on them."""


def _crossing_key(s: Mapping, *, damaged: bool, track: float | None) -> tuple:
    """Hashable key of the crossing: the values of :data:`CROSSING_KEYS` (the damage
    only for a damaged bridge with a crack) and the plate track."""
    key = []
    for path in CROSSING_KEYS:
        section, _, name = path.partition(".")
        if section == "damage" and not (damaged and is_damaged(s)):
            key.append(None)
        elif name:
            key.append(s[section][name])
        else:
            key.append(tuple(sorted((k, str(v)) for k, v in s[section].items())))
    return (*key, track)


def supports(s: Mapping, *, simple: bool = False):
    """The beam's (healthy) supports: None for the simply supported default, unless
    ``simple`` (then the two pinned supports themselves)."""
    from bdpd.beam import Support, simple_supports

    b = s["bridge"]
    keys = ("supports", "support_stiffness", "support_rotational_stiffness")
    if all(b[k] is None for k in keys):
        return simple_supports(b["span"]) if simple else None
    positions = [0.0, b["span"]] if b["supports"] is None else b["supports"]
    n = len(positions)
    vertical = (
        [math.inf] * n if b["support_stiffness"] is None else b["support_stiffness"]
    )
    rotational = (
        [0.0] * n
        if b["support_rotational_stiffness"] is None
        else b["support_rotational_stiffness"]
    )
    return tuple(
        Support(p, kv, kr)
        for p, kv, kr in zip(positions, vertical, rotational, strict=True)
    )


SECTION_KEYS = ("second_moment", "area", "section_depth")


def explicit_section(s: Mapping) -> dict:
    """The beam's explicit section (``bridge.second_moment`` ...): {} for the Table 2
    section of ``bridge.span``; a one-value list is the whole beam's value."""
    b = s["bridge"]
    return {
        k: b[k][0] if len(b[k]) == 1 else list(b[k])
        for k in SECTION_KEYS
        if b[k] is not None
    }


def _material(s: Mapping) -> dict:
    """Young's modulus and density of the scenario's bridge."""
    return {k: s["bridge"][k] for k in ("youngs_modulus", "density")}


def bridge_length(s: Mapping) -> float:
    """Length [m] of the scenario's bridge: the span, or the last support's position."""
    b = s["bridge"]
    return float(b["span"] if b["supports"] is None else b["supports"][-1])


def damage_position(s: Mapping) -> float:
    """Position [m] of the crack from the bridge start: ``damage.at`` of span
    ``damage.span``."""
    d = s["damage"]
    if s["bridge"]["supports"] is None:
        return d["at"] * s["bridge"]["span"]
    edges = s["bridge"]["supports"]
    x0, x1 = edges[d["span"] - 1], edges[d["span"]]
    return x0 + d["at"] * (x1 - x0)


def is_damaged(s: Mapping) -> bool:
    """Whether the monitoring bridge differs from the healthy one."""
    return s["damage"]["depth"] > 0 or s["damage"]["bearing"] is not None


def build_crossing(s: Mapping, *, damaged: bool, track: float | None) -> Crossing:
    """Healthy or damaged bridge of the scenario, prepared for its passes."""
    b, d = s["bridge"], s["damage"]
    depth = d["depth"] if damaged else 0.0
    if b["model"] == "beam":
        from bdpd.beam import beam_model, damaged_bearing

        if str(d["width"]) != "full":
            raise ValueError(
                "damage.width must be 'full' for a beam bridge (use a plate)"
            )
        sup = supports(s)
        explicit = explicit_section(s)
        h = explicit.get("section_depth", table2_section(b["span"]).depth)
        damage = beam_damage(  # on a simple span: the paper's crack at damage.at L
            span=b["span"],
            depth=depth,
            at=d["at"],
            supports=sup,
            damage_span=d["span"],
            section_depth=h[d["span"] - 1] if isinstance(h, list) else h,
        )
        if damaged and d["bearing"] is not None:
            sup = damaged_bearing(
                supports(s, simple=True),
                d["bearing"],
                vertical=d["bearing_stiffness"],
                rotational=d["bearing_rotational_stiffness"],
            )
        fe = beam_model(
            span=b["span"],
            elements=b["elements"],
            damage=damage,
            supports=sup,
            **explicit,
            **_material(s),
        )
    else:
        from bdpd.plate import plate_damage, plate_model

        damage = (
            plate_damage(depth, span=b["span"], at=d["at"], band=d["width"])
            if depth > 0
            else None
        )
        fe = plate_model(
            span=b["span"],
            elements_x=b["elements"],
            elements_y=b["elements_y"],
            poisson=b["poisson"],
            damage=damage,
            **_material(s),
        )
    bridge = modal_bridge(fe, damping_ratio=b["damping_ratio"], modes=b["modes"])
    return crossing(
        bridge,
        speed=s["vehicle"]["speed"],
        approach=s["road"]["approach"],
        dt=s["measurement"]["dt"],
        track=track,
        acceleration=s["vehicle"]["acceleration"],
        exit=s["road"]["exit"],
    )


def scenario_carpet(s: Mapping, *, seed) -> Carpet | None:
    """The road carpet of a scenario (None for a smooth road), seeded."""
    r = s["road"]
    if r["class"] == "smooth":
        return None
    return iso8608_carpet(
        -r["approach"] - 1.0,
        bridge_length(s) + s["road"]["exit"] + 1.0,
        lane_width=r["lane_width"],
        road_class=r["class"],
        gd_n0=r["gd_n0"],
        spacing=r["spacing"],
        coherence=r["carpet"],
        seed=seed,
    )


@dataclass(frozen=True, eq=False)
class PairResult:
    """BDPD of one baseline/monitoring pair.

    Attributes
    ----------
    x : ndarray
        Common grid [m] over the span (:data:`GRID_POINTS` points).
    bdpd : ndarray
        Measured BDPD = AP_monitoring - AP_baseline on ``x`` [m].
    bdpd_true : ndarray
        True difference of the bridge displacement under the wheel [m].
    outputs : dict
        :data:`OUTPUTS` (m): ``bdpd_peak``, ``bdpd_at_damage``, ``bdpd_rms``,
        ``bdpd_error`` = max |bdpd - bdpd_true|.
    positions : tuple
        Transverse wheel positions (baseline, monitoring) [m].
    contact_lost : bool
        Whether either pass lost tyre contact.
    """

    x: np.ndarray
    bdpd: np.ndarray
    bdpd_true: np.ndarray
    outputs: dict
    positions: tuple[float, float]
    contact_lost: bool


def _pair_seed(seed) -> np.random.SeedSequence:
    """The pair's seed as a SeedSequence of its own.

    A SeedSequence given by the caller is copied: spawning from it would advance it,
    and the same object would give another result on the next call. ``None`` (fresh
    OS entropy) is refused, so that every pair can be run again bit for bit.
    """
    if isinstance(seed, np.random.SeedSequence):
        return np.random.SeedSequence(
            seed.entropy,
            spawn_key=seed.spawn_key,
            pool_size=seed.pool_size,
            n_children_spawned=seed.n_children_spawned,
        )
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(
            f"seed must be an int >= 0 or a numpy.random.SeedSequence, got {seed!r}"
        )
    return np.random.SeedSequence(int(seed))


def vehicles(s: Mapping) -> tuple[QuarterCar, QuarterCar]:
    """(true vehicle, inversion's vehicle model) of a resolved scenario."""
    vehicle = QuarterCar(**{k: s["vehicle"][k] for k in PROPERTY_NAMES})
    return vehicle, vehicle.scaled(**{k: s["inversion"][k] for k in PROPERTY_NAMES})


class JoinedProfile:
    """A lead-in road joined continuously to the recorded road at ``x_join``.

    ``lead(x) + offset`` before ``x_join`` (the offset makes the two meet), the
    recorded ``road`` from there on.
    """

    def __init__(self, lead, road, *, x_join: float) -> None:
        self.lead, self.road, self.x_join = lead, road, float(x_join)
        j = np.array([self.x_join])
        self.offset = float(road.elevation(j)[0] - lead.elevation(j)[0])

    def elevation(self, x):
        x = np.asarray(x, dtype=float)
        out = np.empty_like(x)
        before = x < self.x_join
        out[before] = self.lead.elevation(x[before]) + self.offset
        out[~before] = self.road.elevation(x[~before])
        return out

    def describe(self) -> dict:
        return {
            "kind": "lead-in road joined to the recorded road",
            "x_join": self.x_join,
        }


def lead_in_road(s: Mapping, *, seed):
    """The independent lead-in road of one pass: ``road.lead_in`` metres of the road
    class before the recorded stretch (None on a smooth road)."""
    r = s["road"]
    if r["class"] == "smooth":
        return None
    a, lead = r["approach"], r["lead_in"]
    return iso8608_profile(
        -a - lead - 1.0,
        -a + 1.0,
        road_class=r["class"],
        gd_n0=r["gd_n0"],
        spacing=r["spacing"],
        seed=seed,
    )


def lead_in_forward(
    s: Mapping,
    *,
    damaged: bool,
    y: float,
    carpet: Carpet | None,
    vehicle: QuarterCar,
    cache: ModelCache,
    seed,
):
    """Forward pass that starts from rest ``road.lead_in`` before the record.

    The vehicle starts in static equilibrium ``approach + lead_in`` before the
    bridge, drives over its own lead-in road (:func:`lead_in_road`, joined to the
    track at the record start) and is recorded from ``-approach`` on: the returned
    pass holds only the recorded samples, and its ``initial_state`` is the state in
    which the vehicle entered the record.
    """
    from dataclasses import replace

    a, lead = s["road"]["approach"], s["road"]["lead_in"]
    longer = {k: dict(v) for k, v in s.items()}
    longer["road"]["approach"] = a + lead
    plate = s["bridge"]["model"] == "plate"
    cross = cache.crossing(longer, damaged=damaged, track=y if plate else None)
    track = SmoothProfile() if carpet is None else carpet.track(y)
    lead_road = lead_in_road(s, seed=seed)
    road = track if lead_road is None else JoinedProfile(lead_road, track, x_join=-a)
    res = simulate_pass(
        cross, vehicle, road, solver=s["solver"]["method"], tol=s["solver"]["tol"]
    )
    if not hasattr(res, "body_displacement"):
        raise ValueError("road.lead_in supports the quarter car only")
    step = s["vehicle"]["speed"] * s["measurement"]["dt"]
    i0 = int(np.searchsorted(res.x, -a - 1e-6 * step))
    n = res.x.size
    cut = {
        f.name: getattr(res, f.name)[i0:]
        for f in res.__dataclass_fields__.values()
        if isinstance(getattr(res, f.name), np.ndarray)
        and getattr(res, f.name).shape[:1] == (n,)
    }
    return replace(res, **cut, inputs={**res.inputs, "lead_in": lead})


def inversion_initial_conditions(s: Mapping, which: str):
    """The inversion's initial conditions of the ``which`` pass: ``true`` plus the
    pass's ``inversion.<which>_displacement_error`` / ``_velocity_error``, or the
    configured setting."""
    ic = s["inversion"]["initial_conditions"]
    du = s["inversion"][f"{which}_displacement_error"]
    dv = s["inversion"][f"{which}_velocity_error"]
    if isinstance(ic, str) and ic == "true" and (du != 0 or dv != 0):
        return {"displacement": du, "velocity": dv}
    return ic


def remove_pair_drift(s: Mapping, monitoring: MeasuredPass, baseline: MeasuredPass):
    """Monitoring AP with the drift of (monitoring - baseline AP) fitted on the
    approach (after :data:`DRIFT_SKIP_S`) removed (:func:`bdpd.drift.remove_drift`)."""
    from bdpd.drift import approach_mask, remove_drift

    fm, fb = monitoring.forward, baseline.forward
    t = fm.time
    reference = np.interp(fm.x, fb.x, baseline.ap)
    fit = approach_mask(t, fm.x, skip_s=DRIFT_SKIP_S, bridge_start=0.0)
    corrected, _ = remove_drift(t, monitoring.ap, reference, fit=fit)
    return corrected


def scenario_pass(
    s: Mapping,
    *,
    which: str,
    damaged: bool,
    carpet: Carpet | None,
    cache: ModelCache,
    noise_seed=0,
    vehicle: QuarterCar | None = None,
    inversion_vehicle: QuarterCar | None = None,
    lead_in_seed=None,
) -> MeasuredPass:
    """One pass of a resolved scenario: forward pass, noisy accelerations and AP.

    The ``baseline`` or ``monitoring`` pass (``which``: its transverse position) over
    the healthy or damaged bridge, on ``carpet`` (None: smooth road), with the noise of
    ``measurement.snr_db`` from ``noise_seed`` and the inversion settings of the
    scenario. ``vehicle``/``inversion_vehicle`` default to :func:`vehicles`. With
    ``road.lead_in > 0`` the pass starts from rest before the record on its own
    lead-in road drawn from ``lead_in_seed`` (:func:`lead_in_forward`).
    """
    if vehicle is None or inversion_vehicle is None:
        vehicle, inversion_vehicle = vehicles(s)
    y = wheel_position(s, which)
    if carpet is not None and not carpet.y[0] <= y <= carpet.y[-1]:
        raise ValueError(
            f"wander.{which}: the wheel at y = {y:g} m is off the given carpet "
            f"[{carpet.y[0]:g}, {carpet.y[-1]:g}] m"
        )
    if s["road"]["lead_in"] > 0:
        res = lead_in_forward(
            s,
            damaged=damaged,
            y=y,
            carpet=carpet,
            vehicle=vehicle,
            cache=cache,
            seed=0 if lead_in_seed is None else lead_in_seed,
        )
    else:
        res = cache.forward(s, damaged=damaged, y=y, carpet=carpet, vehicle=vehicle)
    return measure_pass(
        res,
        dt=s["measurement"]["dt"],
        inversion_vehicle=inversion_vehicle,
        snr_db=s["measurement"]["snr_db"],
        noise_seed=noise_seed,
        initial_conditions=inversion_initial_conditions(s, which),
    )


def run_pair(
    scenario: Mapping,
    *,
    seed,
    carpet: Carpet | None = None,
    cache: ModelCache | None = None,
    resolved: bool = False,
) -> PairResult:
    """Run the baseline and monitoring passes of ``scenario`` and their BDPD.

    Parameters
    ----------
    scenario : mapping
        Scenario sections (see :data:`DEFAULTS`); validated unless ``resolved``.
    seed : int or numpy.random.SeedSequence
        Seed of this pair; spawned into road, baseline-noise and monitoring-noise
        streams.
    carpet : Carpet, optional
        Road carpet to use (common random numbers across pairs); default: drawn from
        the pair's road stream.
    cache : ModelCache, optional
        Reuse bridge crossings across calls.
    resolved : bool
        Skip :func:`resolve` (the caller already validated the scenario).
    """
    s = scenario if resolved else resolve(scenario)
    cache = ModelCache() if cache is None else cache
    road_seed, noise_b, noise_m = _pair_seed(seed).spawn(3)
    if carpet is None:
        carpet = scenario_carpet(s, seed=road_seed)
    vehicle, model = vehicles(s)
    span = bridge_length(s)
    grid = np.linspace(0.0, span, GRID_POINTS)
    # lead-in roads: children 3 and 4 of the pair seed (the first three unchanged)
    pair_ss = _pair_seed(seed)
    lead_seeds = [
        np.random.SeedSequence(pair_ss.entropy, spawn_key=(*pair_ss.spawn_key, k))
        for k in (pair_ss.n_children_spawned + 3, pair_ss.n_children_spawned + 4)
    ]
    aps, truths, positions, lost, measured = [], [], [], False, []
    for which, damaged, noise_seed, lead_seed in (
        ("baseline", False, noise_b, lead_seeds[0]),
        ("monitoring", True, noise_m, lead_seeds[1]),
    ):
        m = scenario_pass(
            s,
            which=which,
            damaged=damaged,
            carpet=carpet,
            cache=cache,
            noise_seed=noise_seed,
            vehicle=vehicle,
            inversion_vehicle=model,
            lead_in_seed=lead_seed,
        )
        res = m.forward
        measured.append(m)
        ap = m.ap
        if which == "monitoring" and s["inversion"]["drift_removal"] == "approach":
            ap = remove_pair_drift(s, m, measured[0])
        aps.append((res.x, ap))
        truths.append((res.x, res.bridge_displacement))
        positions.append(wheel_position(s, which))
        lost = lost or bool(res.contact_lost.any())
    diff = bdpd(*aps[0], *aps[1], grid=grid)
    true = bdpd(*truths[0], *truths[1], grid=grid)
    out = indicators(grid, diff, damage_at=damage_position(s))
    out["bdpd_error"] = float(np.max(np.abs(diff - true)))
    return PairResult(
        x=grid,
        bdpd=diff,
        bdpd_true=true,
        outputs=out,
        positions=(positions[0], positions[1]),
        contact_lost=lost,
    )


__all__ = [
    "DEFAULTS",
    "OUTPUTS",
    "ModelCache",
    "PairResult",
    "resolve",
    "run_pair",
    "scenario_pass",
    "vehicles",
]
