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
noise, in that order, and -- only when ``measurement.chainage_error_sd`` or
``measurement.chainage_scale_sd`` is not 0 -- a fourth, spawned after them (so the
first three keep their values), for the passes' positioning errors. A study that
wants common random numbers (one road for every sample) passes its own ``carpet``.

Positioning along the road (issue 18): each pass's declared positions are
``e + (1 + k) x`` of its true positions ``x``, with ``e ~ N(0,
chainage_error_sd)`` and ``k ~ N(0, chainage_scale_sd)`` per pass. The BDPD is taken
at the declared positions, or with ``measurement.registration`` after registering the
monitoring pass onto the baseline pass (:mod:`bdpd.registration`): the baseline pass
of the pair is the reference, as the first pass of the reference state is in a
campaign (a separate noise-free, correctly placed reference would be an oracle), so
its own error ``e`` stays in the BDPD -- the whole curve moves by it along the span,
which ``bdpd_error`` (against the truth at the true positions) counts.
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
from bdpd.registration import Registration, register
from bdpd.road import Carpet, SmoothProfile, iso8608_carpet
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
    _validate_registration(s)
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


def _validate_registration(s: dict) -> None:
    """Registration needs a rough road and enough of it off the span."""
    from bdpd.registration import MIN_OVERLAP

    m, r = s["measurement"], s["road"]
    if m["registration"] == "none":
        return
    if r["class"] == "smooth":
        raise ValueError(
            f"measurement.registration = {m['registration']} needs a rough road "
            "(road.class smooth: nothing to register on)"
        )
    guard = m["registration_max_shift"]
    road = max(r["approach"] - guard, 0.0) + max(r["exit"] - guard, 0.0)
    if road - guard < MIN_OVERLAP:
        raise ValueError(
            f"measurement.registration needs at least {MIN_OVERLAP:g} m of road in "
            "common off the span widened by measurement.registration_max_shift "
            f"({guard:g} m) on both sides: lengthen road.approach "
            f"(= {r['approach']:g} m) or road.exit, or lower the max shift"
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
    chainage : tuple or None
        Drawn positioning errors ((e_baseline, e_monitoring) [m], (k_baseline,
        k_monitoring) [-]) of the passes (truth; None without chainage errors).
    registration : Registration or None
        The monitoring pass's registration onto the baseline pass (None without
        ``measurement.registration``).
    """

    x: np.ndarray
    bdpd: np.ndarray
    bdpd_true: np.ndarray
    outputs: dict
    positions: tuple[float, float]
    contact_lost: bool
    chainage: tuple | None = None
    registration: Registration | None = None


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
) -> MeasuredPass:
    """One pass of a resolved scenario: forward pass, noisy accelerations and AP.

    The ``baseline`` or ``monitoring`` pass (``which``: its transverse position) over
    the healthy or damaged bridge, on ``carpet`` (None: smooth road), with the noise of
    ``measurement.snr_db`` from ``noise_seed`` and the inversion settings of the
    scenario. ``vehicle``/``inversion_vehicle`` default to :func:`vehicles`.
    """
    if vehicle is None or inversion_vehicle is None:
        vehicle, inversion_vehicle = vehicles(s)
    y = wheel_position(s, which)
    if carpet is not None and not carpet.y[0] <= y <= carpet.y[-1]:
        raise ValueError(
            f"wander.{which}: the wheel at y = {y:g} m is off the given carpet "
            f"[{carpet.y[0]:g}, {carpet.y[-1]:g}] m"
        )
    res = cache.forward(s, damaged=damaged, y=y, carpet=carpet, vehicle=vehicle)
    return measure_pass(
        res,
        dt=s["measurement"]["dt"],
        inversion_vehicle=inversion_vehicle,
        snr_db=s["measurement"]["snr_db"],
        noise_seed=noise_seed,
        initial_conditions=s["inversion"]["initial_conditions"],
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
    pair_seed = _pair_seed(seed)
    road_seed, noise_b, noise_m = pair_seed.spawn(3)
    chainage = chainage_errors(s, seed=pair_seed)  # a 4th child, only if drawn
    if carpet is None:
        carpet = scenario_carpet(s, seed=road_seed)
    vehicle, model = vehicles(s)
    span = bridge_length(s)
    grid = np.linspace(0.0, span, GRID_POINTS)
    aps, truths, positions, lost = [], [], [], False
    for which, damaged, noise_seed in (
        ("baseline", False, noise_b),
        ("monitoring", True, noise_m),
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
        )
        res = m.forward
        aps.append((res.x, m.ap))
        truths.append((res.x, res.bridge_displacement))
        positions.append(wheel_position(s, which))
        lost = lost or bool(res.contact_lost.any())
    reg = None
    if chainage is not None:
        aps = [
            (e + (1.0 + k) * x, ap)
            for (x, ap), e, k in zip(aps, *chainage, strict=True)
        ]
    if s["measurement"]["registration"] != "none":
        reg = register_monitoring(s, aps[0], aps[1])
        aps[1] = (reg.to_reference(aps[1][0]), aps[1][1])
    try:
        diff = bdpd(*aps[0], *aps[1], grid=grid)
    except ValueError as err:
        if chainage is None:
            raise
        raise ValueError(
            f"{err} after the positioning errors (e = {chainage[0][0]:.3g}, "
            f"{chainage[0][1]:.3g} m of measurement.chainage_error_sd): lengthen "
            "road.approach or road.exit"
        ) from None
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
        chainage=chainage,
        registration=reg,
    )


def chainage_errors(s: Mapping, *, seed: np.random.SeedSequence) -> tuple | None:
    """Positioning errors of the pair's passes, or None when none are drawn.

    ``((e_baseline, e_monitoring), (k_baseline, k_monitoring))``: offsets [m] ~
    N(0, ``measurement.chainage_error_sd``) and scale errors [-] ~ N(0,
    ``measurement.chainage_scale_sd``); declared position = e + (1 + k) x. Drawn from
    the next child of the pair's ``seed`` (spawned after the road and noise streams,
    which therefore keep their values), offsets and scales from its two children.
    """
    m = s["measurement"]
    sd_e, sd_k = m["chainage_error_sd"], m["chainage_scale_sd"]
    if sd_e == 0 and sd_k == 0:
        return None
    offsets, scales = seed.spawn(1)[0].spawn(2)
    e = np.random.default_rng(offsets).normal(0.0, 1.0, 2) * sd_e
    k = np.random.default_rng(scales).normal(0.0, 1.0, 2) * sd_k
    return (float(e[0]), float(e[1])), (float(k[0]), float(k[1]))


def register_monitoring(s: Mapping, baseline, monitoring) -> Registration:
    """Registration of the monitoring pass ``(x, ap)`` onto the baseline pass, both at
    their declared positions, by ``measurement.registration`` (``approach``: shift,
    ``approach_scale``: shift and scale); an ambiguous one fails the pair."""
    m = s["measurement"]
    reg = register(
        *baseline,
        *monitoring,
        span=bridge_length(s),
        max_shift=m["registration_max_shift"],
        scale=m["registration"] == "approach_scale",
    )
    if reg.flagged:
        raise ValueError(
            f"measurement.registration = {m['registration']}: the monitoring pass's "
            f"registration is ambiguous: {reg.reason}"
        )
    return reg


__all__ = [
    "DEFAULTS",
    "OUTPUTS",
    "ModelCache",
    "PairResult",
    "chainage_errors",
    "register_monitoring",
    "resolve",
    "run_pair",
    "scenario_pass",
    "vehicles",
]
