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

import dataclasses
import functools
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bdpd import parameters
from bdpd.beam import table2_section
from bdpd.difference import INDICATORS, bdpd, indicators
from bdpd.difference import contact_bdpd as _contact_bdpd
from bdpd.inversion import apparent_profile
from bdpd.measurement import MeasuredPass, measure_pass
from bdpd.modal import BridgeFE, ModalBridge, modal_bridge
from bdpd.noise import channel_noise_of_finite
from bdpd.registration import Registration, register
from bdpd.road import Carpet, SmoothProfile, iso8608_carpet, iso8608_profile
from bdpd.simulation import beam_damage
from bdpd.vbi import AxleCrossing, Crossing, axle_crossing, crossing, simulate_pass
from bdpd.vbi.batch import (
    BatchPasses,
    ModalPath,
    modal_path,
    simulate_batch,
    static_flexibility,
    wheel_rows,
)
from bdpd.vbi.kinematics import pass_kinematics
from bdpd.vehicle import (
    PROPERTY_NAMES,
    QuarterCar,
    as_linear,
    load_vehicle,
    vehicle_file,
    vehicle_from_dict,
)
from bdpd.vehicle.scaling import SCALED_PROPERTIES, scaled_vehicle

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
    out = {section: dict(values) for section, values in DEFAULTS.items()}  # scalars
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
    _validate_vehicle(s)
    _validate_motion(s)
    _validate_wheels(s)
    _validate_registration(s)
    _validate_initial_conditions(s)


SUPPORT_RULE_KEYS = (
    "bridge.",
    "damage.span",
    "damage.bearing",
    "damage.bearing_stiffness",
    "damage.bearing_rotational_stiffness",
)
"""Keys (a trailing ``.``: a section) read by :func:`_validate_supports`."""
MOTION_RULE_KEYS = (
    "bridge.",
    "vehicle.speed",
    "vehicle.acceleration",
    "measurement.dt",
    "road.approach",
    "road.exit",
)
"""Keys read by :func:`_validate_motion`."""
VEHICLE_RULE_KEYS = (
    "vehicle.",
    "inversion.",
    "bridge.",
    "measurement.dt",
    "road.approach",
    "road.exit",
)
"""Keys read by :func:`_validate_vehicle`."""


def resolve_changes(base: Mapping, changes: Mapping) -> dict:
    """:func:`resolve` of a resolved scenario ``base`` with the dotted keys of
    ``changes`` set (e.g. a design row's factor values).

    The same result and the same errors as resolving the merged scenario, at a
    fraction of the cost: only the changed keys are checked by their spec, and the
    cross-field rules that read one of them (:data:`SUPPORT_RULE_KEYS`,
    :data:`VEHICLE_RULE_KEYS`, :data:`MOTION_RULE_KEYS`; the wheel positions, the
    registration's road and the initial-condition rules always) run again.
    """
    s = {section: dict(values) for section, values in base.items()}
    for path, value in changes.items():
        p = parameters.param(path)
        s[p.section][p.key] = parameters.check(p, value)
    supports_, vehicle_, motion_ = _rules_touched(tuple(changes))
    if supports_:
        _validate_supports(s)
    if vehicle_:
        _validate_vehicle(s)
    if motion_:
        _validate_motion(s)
    _validate_wheels(s)
    _validate_registration(s)
    _validate_initial_conditions(s)
    return s


@functools.lru_cache(maxsize=64)
def _rules_touched(paths: tuple[str, ...]) -> tuple[bool, bool, bool]:
    """Whether the changed keys ``paths`` touch the support, vehicle and motion rules
    (:func:`resolve_changes`; a study's rows all change the same keys: found once)."""

    def touched(keys: tuple[str, ...]) -> bool:
        return any(
            path.startswith(k) if k.endswith(".") else path == k
            for path in paths
            for k in keys
        )

    return (
        touched(SUPPORT_RULE_KEYS),
        touched(VEHICLE_RULE_KEYS),
        touched(MOTION_RULE_KEYS),
    )


def _validate_wheels(s: dict) -> None:
    """Both passes' wheels on the deck (plate) and on the carpet, naming the key."""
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
    positioning = m["chainage_error_sd"] > 0 or m["chainage_scale_sd"] > 0
    if (positioning or m["registration"] != "none") and axle_spacing(s) is not None:
        key = "registration" if m["registration"] != "none" else "chainage_error_sd"
        raise ValueError(
            f"measurement.{key}: positioning errors and registration are implemented "
            f"for the quarter car only, not vehicle.model {s['vehicle']['model']}"
        )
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


DRIFT_SKIP_S = 1.0
"""Seconds at the record start not used to fit the drift (``inversion.drift_removal:
approach``): the suspension's response to the unknown entry state decays there
(1.0 s as in :mod:`bdpd.campaign`)."""


def _validate_initial_conditions(s: dict) -> None:
    """Lead-in and drift removal need a constant-speed quarter-car pass and a long
    enough approach, and do not combine with positioning errors; naming the key."""
    lead, drift = s["road"]["lead_in"] > 0, s["inversion"]["drift_removal"] != "none"
    if (lead or drift) and axle_spacing(s) is not None:
        key = "road.lead_in" if lead else "inversion.drift_removal"
        raise ValueError(
            f"{key} is implemented for the quarter car only, not vehicle.model "
            f"{s['vehicle']['model']}"
        )
    m = s["measurement"]
    positioning = m["chainage_error_sd"] > 0 or m["chainage_scale_sd"] > 0
    if drift and (positioning or m["registration"] != "none"):
        raise ValueError(
            "inversion.drift_removal does not combine with measurement."
            "chainage_error_sd/chainage_scale_sd/registration in a simulated pair "
            "(a campaign, bdpd campaign, registers and then removes the drift)"
        )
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


def _validate_vehicle(s: dict) -> None:
    """The vehicle keys: a model that can be built, inversion multipliers it has, and
    a record that reaches the bridge end with its last axle; naming the key."""
    v = s["vehicle"]
    model = v["model"]
    if model != "quarter_car":
        changed = [
            k for k in PROPERTY_NAMES if v[k] != parameters.defaults()["vehicle"][k]
        ]
        if changed:
            raise ValueError(
                f"vehicle.{changed[0]} is a property of the quarter car, but "
                f"vehicle.model is {model}: give it as vehicle.properties."
                f"{changed[0]} (or in vehicle.file)"
            )
    elif v["properties"] is not None:
        raise ValueError(
            "vehicle.properties applies to vehicle.model half_car, articulated_5axle "
            "or a vehicle.file; the quarter car's properties are vehicle.body_mass, "
            "vehicle.axle_mass, ..."
        )
    if model == "linear" and v["file"] is None:
        raise ValueError(
            "vehicle.model linear (a user-defined vehicle) needs vehicle.file: a "
            "vehicle file with its matrices"
        )
    if v["file"] is not None and v["properties"] is not None:
        raise ValueError(
            "vehicle.file and vehicle.properties are either/or: put the properties in "
            "the file"
        )
    vehicle, _ = vehicles(s)  # raises naming the key
    spacing = axle_spacing(s)
    if spacing is None:
        return
    length, dt = bridge_length(s), s["measurement"]["dt"]
    try:
        _, x1, _ = pass_kinematics(
            length,
            speed=v["speed"],
            approach=s["road"]["approach"],
            dt=dt,
            acceleration=v["acceleration"],
            exit=s["road"]["exit"],
            wheelbase=spacing[-1],
        )
    except ValueError as err:
        raise ValueError(f"vehicle.{err}") from None
    reach = float(x1[-1]) - spacing[-1]
    if reach < length - 1e-6 * max(1.0, length):
        raise ValueError(
            f"road.exit must be at least one step ({v['speed'] * dt:.3g} m) for "
            f"vehicle.model {model}: with road.exit = {s['road']['exit']:g} m its last "
            f"axle's record ends at x = {reach:.4g} m, before the bridge end "
            f"{length:g} m"
        )


@functools.lru_cache(maxsize=32)
def _built_vehicle(model: str, file: str | None, stamp: tuple, props: str, qc: tuple):
    """The true vehicle (cached: a study builds the same one for every row); ``qc``
    the quarter car's values of :data:`PROPERTY_NAMES`."""
    if model == "quarter_car" and file is None:
        return QuarterCar(**dict(zip(PROPERTY_NAMES, qc, strict=True)))
    if file is not None:
        try:
            vehicle = load_vehicle(file)
        except OSError as err:
            raise ValueError(f"vehicle.file: cannot read {file} ({err})") from None
        except ValueError as err:
            raise ValueError(f"vehicle.file: {err}") from None
        found = as_linear(vehicle).model
        if found != model:
            raise ValueError(
                f"vehicle.file {file} defines a {found} vehicle but vehicle.model is "
                f"{model}: set vehicle.model: {found}"
            )
        return vehicle
    import yaml

    from bdpd.vehicle.files import _yaml_loader

    d = yaml.load(vehicle_file(model).read_text(), Loader=_yaml_loader())  # noqa: S506
    d.update(json.loads(props) if props else {})
    try:
        return vehicle_from_dict(d)
    except ValueError as err:
        raise ValueError(f"vehicle.properties ({model}): {err}") from None


def true_vehicle(s: Mapping):
    """The true vehicle of a resolved scenario (:data:`vehicle.model` and its
    properties, file or inline)."""
    v = s["vehicle"]
    file = v["file"]
    stamp = ()
    if file is not None:
        path = Path(file)
        if not path.is_file():
            raise ValueError(f"vehicle.file: no such file {file}")
        st = path.stat()
        stamp = (st.st_mtime_ns, st.st_size)
    return _built_vehicle(
        v["model"],
        file,
        stamp,
        json.dumps(v["properties"], sort_keys=True) if v["properties"] else "",
        tuple(v[k] for k in PROPERTY_NAMES),
    )


def axle_spacing(s: Mapping) -> tuple[float, ...] | None:
    """Axle positions [m] behind the first of a multi-axle vehicle (None: the quarter
    car, one contact)."""
    vehicle = true_vehicle(s)
    if isinstance(vehicle, QuarterCar):
        return None
    return tuple(float(x) for x in as_linear(vehicle).axle_spacing)


def wheelbase(s: Mapping) -> float:
    """First to last axle [m] (0 for the quarter car)."""
    spacing = axle_spacing(s)
    return 0.0 if spacing is None else spacing[-1]


def deck_width(s: Mapping) -> float:
    """Deck width B [m] of the scenario's bridge (Table 2 preset)."""
    return table2_section(s["bridge"]["span"]).width


def wheel_position(s: Mapping, which: str) -> float:
    """Transverse wheel position y [m] of the ``baseline`` or ``monitoring`` pass.

    ``y = road.track * B + wander.<which>``, measured from the deck (and carpet) edge.
    """
    return s["road"]["track"] * deck_width(s) + s["wander"][which]


_UNSET = object()
"""A cache entry not computed yet."""


@dataclass(eq=False)
class ModelCache:
    """Bridge crossings reused between pairs that share a bridge, damage and run.

    Keys are the parts of the scenario that define a crossing; ``max_size`` bounds
    memory (least recently used entries are dropped).
    """

    max_size: int = 8
    _store: dict = field(default_factory=dict)
    _passes: dict = field(default_factory=dict)
    _bridges: dict = field(default_factory=dict)
    _paths: dict = field(default_factory=dict)
    _families: dict = field(default_factory=dict)
    _wheels: dict = field(default_factory=dict)

    def forward(
        self, s: Mapping, *, damaged: bool, y: float, carpet, vehicle: QuarterCar
    ):
        """The forward pass of the true vehicle at transverse position ``y``, cached.

        Pairs that differ only in what happens after the forward simulation (noise,
        inversion truck, initial conditions) share it; the pass is computed exactly as
        without the cache, so results do not depend on what was cached before.
        """
        plate = s["bridge"]["model"] == "plate"
        spacing = _spacing_of(vehicle)
        key = (
            _crossing_key(s, damaged=damaged, track=y if plate else None),
            spacing,
            y,
            carpet,  # the object itself: held by the key, so never confused with another
            _vehicle_key(vehicle),
            s["solver"]["method"],
            s["solver"]["tol"],
        )
        if key in self._passes:
            res = self._passes.pop(key)
        else:
            cross = self.crossing(
                s, damaged=damaged, track=y if plate else None, axle_spacing=spacing
            )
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

    def path(self, s: Mapping, *, damaged: bool, y: float) -> ModalPath:
        """The wheel path of the batched kernel at transverse position ``y``, cached.

        The bridge (FE model, modes, static flexibility) is built once per bridge and
        damage; a plate's path at a new ``y`` only samples its modes along the track.
        """
        plate = s["bridge"]["model"] == "plate"
        key = _crossing_key(s, damaged=damaged, track=y if plate else None)
        if key in self._paths:
            value = self._paths.pop(key)
        elif damaged and cracked_family(s):
            value = self._cracked_path(s)
        else:
            bridge, flex = self.bridge(s, damaged=damaged)
            value = modal_path(
                bridge,
                **_path_keywords(s),
                track=y if plate else None,
                flexibility=flex,
            )
        self._paths[key] = value
        while len(self._paths) > 16 * self.max_size:
            self._paths.pop(next(iter(self._paths)))
        return value

    def _cracked_path(self, s: Mapping) -> ModalPath:
        """The wheel path over the cracked beam of ``s``: its bridge from the crack's
        family (:meth:`bridge`), the kinematics and interpolation rows of the healthy
        bridge's (the same mesh)."""
        key = (_crossing_key(s, damaged=False, track=None), _family_key(s))
        if key in self._wheels:
            wheel = self._wheels.pop(key)
        else:
            wheel = wheel_rows(self.cracked(s).healthy, **_path_keywords(s))
        self._wheels[key] = wheel
        while len(self._wheels) > self.max_size:
            self._wheels.pop(next(iter(self._wheels)))
        bridge, flex = self.bridge(s, damaged=True)
        return modal_path(bridge, **_path_keywords(s), wheel=wheel, flexibility=flex)

    def cracked(self, s: Mapping):
        """The :class:`bdpd.cracked_bridge.CrackedBridges` of the scenario's crack
        (every depth), cached by the bridge and the crack's shape."""
        from bdpd.cracked_bridge import cracked_bridges

        key = _family_key(s)
        if key in self._families:
            value = self._families.pop(key)
        else:
            healthy, _ = self.bridge(s, damaged=False, flexibility=False)
            value = cracked_bridges(
                healthy,
                _crack(s, depth=0.5),
                damaged_damping=s["bridge"]["damaged_damping"],
            )
        self._families[key] = value
        while len(self._families) > self.max_size:
            self._families.pop(next(iter(self._families)))
        return value

    def bridge(self, s: Mapping, *, damaged: bool, flexibility: bool = True):
        """(ModalBridge, its static flexibility or None) of the scenario, cached; the
        flexibility (:func:`bdpd.vbi.batch.static_flexibility`) only if asked for
        (then cached too).

        A cracked beam's comes from its crack's family (:meth:`cracked`, equal to
        :func:`build_bridge` to round-off at a fraction of its cost), so the batched
        and the per-pass paths of a pair see the same bridge."""
        key = _crossing_key(s, damaged=damaged, track=None)
        if key in self._bridges:
            value = self._bridges.pop(key)
        elif damaged and cracked_family(s):
            value = [self.cracked(s).bridge(s["damage"]["depth"]), _UNSET]
        else:
            value = [build_bridge(s, damaged=damaged), _UNSET]
        if flexibility and value[1] is _UNSET:
            value[1] = static_flexibility(value[0])
        self._bridges[key] = value
        while len(self._bridges) > self.max_size:
            self._bridges.pop(next(iter(self._bridges)))
        return value[0], (None if value[1] is _UNSET else value[1])

    def crossing(
        self,
        s: Mapping,
        *,
        damaged: bool,
        track: float | None,
        axle_spacing: tuple | None = None,
    ) -> Crossing | AxleCrossing:
        """The (cached) crossing of :func:`build_crossing`."""
        key = (_crossing_key(s, damaged=damaged, track=track), axle_spacing)
        if key in self._store:
            value = self._store.pop(key)
        else:
            value = build_crossing(
                s,
                damaged=damaged,
                track=track,
                axle_spacing=axle_spacing,
                bridge=self.bridge(s, damaged=damaged, flexibility=False)[0],
            )
        self._store[key] = value
        while len(self._store) > self.max_size:
            self._store.pop(next(iter(self._store)))
        return value


def _path_keywords(s: Mapping) -> dict:
    """The kinematics keywords of a scenario's passes (:func:`bdpd.vbi.crossing`,
    :func:`bdpd.vbi.axle_crossing`, :func:`bdpd.vbi.batch.modal_path`)."""
    return {
        "speed": s["vehicle"]["speed"],
        "approach": s["road"]["approach"],
        "dt": s["measurement"]["dt"],
        "acceleration": s["vehicle"]["acceleration"],
        "exit": s["road"]["exit"],
    }


def cracked_family(s: Mapping) -> bool:
    """Whether the scenario's damaged bridge comes from its crack's family
    (:meth:`ModelCache.cracked`): a crack (no bearing damage) in a beam whose
    reduced basis (twice the kept modes) is smaller than half its DOFs; otherwise
    :func:`build_bridge` (as cheap then)."""
    b, d = s["bridge"], s["damage"]
    if b["model"] != "beam" or d["depth"] <= 0 or d["bearing"] is not None:
        return False
    return b["modes"] is not None and 4 * b["modes"] < 2 * (b["elements"] + 1)


def _family_key(s: Mapping) -> tuple:
    """Hashable key of a crack's family: the bridge and the damage but its depth."""
    return (
        tuple(sorted((k, str(v)) for k, v in s["bridge"].items())),
        tuple(sorted((k, str(v)) for k, v in s["damage"].items() if k != "depth")),
    )


def _vehicle_key(vehicle) -> tuple:
    """Hashable key of a vehicle's properties (a quarter car's fields without the
    deep copy of ``describe``)."""
    if type(vehicle) is QuarterCar:
        return tuple((f, getattr(vehicle, f)) for f in QUARTER_CAR_FIELDS)
    return (type(vehicle).__name__, json.dumps(vehicle.describe(), sort_keys=True))


QUARTER_CAR_FIELDS = tuple(f.name for f in dataclasses.fields(QuarterCar))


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


def _spacing_of(vehicle) -> tuple | None:
    """Axle spacing of a vehicle as a hashable tuple (None: the quarter car)."""
    if isinstance(vehicle, QuarterCar):
        return None
    return tuple(float(x) for x in as_linear(vehicle).axle_spacing)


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


def build_bridge(s: Mapping, *, damaged: bool) -> ModalBridge:
    """Healthy or damaged bridge of the scenario in modal coordinates.

    The damaged bridge's Rayleigh damping follows ``bridge.damaged_damping``
    (:data:`bdpd.modal.DAMAGED_DAMPING`): ``"refit"`` fits alpha, beta on its own
    modes 1 and 2, ``"healthy"`` keeps the healthy bridge's.
    """
    b = s["bridge"]
    rayleigh = None
    if damaged and b["damaged_damping"] == "healthy":
        healthy = modal_bridge(
            bridge_fe(s, damaged=False),
            damping_ratio=b["damping_ratio"],
            modes=b["modes"],
        )
        rayleigh = healthy.rayleigh
    return modal_bridge(
        bridge_fe(s, damaged=damaged),
        damping_ratio=b["damping_ratio"],
        modes=b["modes"],
        rayleigh=rayleigh,
    )


def bridge_fe(s: Mapping, *, damaged: bool) -> BridgeFE:
    """FE model (beam or plate) of the scenario's healthy or damaged bridge."""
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
        damage = _crack(s, depth=depth)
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
    return fe


def _crack(s: Mapping, *, depth: float):
    """The beam's crack ``depth`` deep (None for 0): on a simple span the paper's crack
    at ``damage.at`` L, on a continuous beam in span ``damage.span``."""
    b, d = s["bridge"], s["damage"]
    h = explicit_section(s).get("section_depth", table2_section(b["span"]).depth)
    return beam_damage(
        span=b["span"],
        depth=depth,
        at=d["at"],
        supports=supports(s),
        damage_span=d["span"],
        section_depth=h[d["span"] - 1] if isinstance(h, list) else h,
    )


def build_crossing(
    s: Mapping,
    *,
    damaged: bool,
    track: float | None,
    axle_spacing: tuple | None = None,
    bridge: ModalBridge | None = None,
) -> Crossing | AxleCrossing:
    """Healthy or damaged bridge of the scenario, prepared for its passes.

    ``axle_spacing`` [m behind the first axle]: the crossing of a multi-axle vehicle
    (:func:`bdpd.vbi.axle_crossing`); None: the quarter car's
    (:func:`bdpd.vbi.crossing`). ``bridge``: the scenario's bridge if already built
    (:meth:`ModelCache.bridge`), else :func:`build_bridge`.
    """
    if bridge is None:
        bridge = build_bridge(s, damaged=damaged)
    if axle_spacing is not None:
        return axle_crossing(bridge, axle_spacing, **_path_keywords(s), track=track)
    return crossing(bridge, **_path_keywords(s), track=track)


def scenario_carpet(s: Mapping, *, seed) -> Carpet | None:
    """The road carpet of a scenario (None for a smooth road), seeded."""
    r = s["road"]
    if r["class"] == "smooth":
        return None
    wb = wheelbase(s)  # the last axle starts wb behind, the first ends wb ahead
    return iso8608_carpet(
        -r["approach"] - wb - 1.0,
        bridge_length(s) + s["road"]["exit"] + wb + 1.0,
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
    contact_bdpd, contact_bdpd_true : ndarray (C, G), optional
        Multi-axle vehicle: the BDPD (and its truth) of each apparent profile (one per
        axle or rigid axle group, ``contact_names``), each on the same bridge
        positions ``x``; ``bdpd``/``bdpd_true`` are then their mean over the
        contacts (the axle-averaged BDPD), and ``outputs`` its indicators.
    contact_names : tuple of str
        ``axle<k>`` / ``group<k>-<l>`` (empty for the quarter car).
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
    contact_bdpd: np.ndarray | None = None
    contact_bdpd_true: np.ndarray | None = None
    contact_names: tuple = ()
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


def vehicles(s: Mapping) -> tuple:
    """(true vehicle, inversion's vehicle model) of a resolved scenario.

    The inversion's model is the true vehicle with each property name scaled by its
    ``inversion.<name>`` multiplier (:func:`bdpd.vehicle.scaling.scaled_vehicle`: for
    a multi-axle vehicle, every axle's, body's or tyre's value of that name).
    """
    vehicle = true_vehicle(s)
    inv = s["inversion"]
    multipliers = tuple(inv[k] for k in SCALED_PROPERTIES)
    try:
        return vehicle, _inversion_model(vehicle, multipliers)
    except TypeError:  # an unhashable value (unresolved scenario): uncached
        return vehicle, _inversion_model.__wrapped__(vehicle, multipliers)


@functools.lru_cache(maxsize=1024)
def _inversion_model(vehicle, multipliers: tuple):
    """The inversion's model of :func:`vehicles`, cached by the (immutable) true
    vehicle and the multipliers (rows that repeat a truck share it; an error is
    raised again each time, lru_cache keeps no exceptions)."""
    try:
        return scaled_vehicle(
            vehicle, dict(zip(SCALED_PROPERTIES, multipliers, strict=True))
        )
    except ValueError as err:
        raise ValueError(f"inversion: {err}") from None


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
    fm, fb = monitoring.forward, baseline.forward
    return _drift_removed(fm.time, fm.x, monitoring.ap, fb.x, baseline.ap)


def _drift_removed(
    t: np.ndarray, x: np.ndarray, ap: np.ndarray, x_ref: np.ndarray, ap_ref: np.ndarray
) -> np.ndarray:
    """The AP ``ap`` of a pass at positions ``x`` [m] and times ``t`` [s] less the
    drift of (ap - reference AP ``ap_ref`` at ``x_ref``, interpolated onto ``x``)
    fitted on the approach after :data:`DRIFT_SKIP_S` (:func:`bdpd.drift.remove_drift`);
    the one step of :func:`remove_pair_drift` and of the batched pairs."""
    from bdpd.drift import approach_mask, remove_drift

    reference = np.interp(x, x_ref, ap_ref)
    fit = approach_mask(t, x, skip_s=DRIFT_SKIP_S, bridge_start=0.0)
    corrected, _ = remove_drift(t, ap, reference, fit=fit)
    return corrected


def wheel_on_carpet(s: Mapping, which: str, carpet: Carpet | None) -> float:
    """The ``which`` pass's transverse wheel position [m] (:func:`wheel_position`),
    refused (naming ``wander.<which>``) when it is off the given carpet."""
    y = wheel_position(s, which)
    if carpet is not None and not carpet.y[0] <= y <= carpet.y[-1]:
        raise ValueError(
            f"wander.{which}: the wheel at y = {y:g} m is off the given carpet "
            f"[{carpet.y[0]:g}, {carpet.y[-1]:g}] m"
        )
    return y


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
    y = wheel_on_carpet(s, which, carpet)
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

    Notes
    -----
    With the coupled solver (the default) the pair runs as a batch of one through
    :func:`run_pairs` (the modal recurrence of :mod:`bdpd.vbi.batch`); the iterative
    solver runs :func:`scenario_pass` (:func:`bdpd.vbi.simulate_pass`) per pass.
    """
    s = scenario if resolved else resolve(scenario)
    cache = ModelCache() if cache is None else cache
    if batchable(s):  # one code path: the batched kernel with a batch of one
        (result,) = run_pairs(
            [s], seeds=[seed], carpet=carpet, cache=cache, resolved=True
        )
        return result
    return pair_by_passes(s, seed=seed, carpet=carpet, cache=cache)


def pair_by_passes(
    s: Mapping, *, seed, carpet: Carpet | None = None, cache: ModelCache | None = None
) -> PairResult:
    """:func:`run_pair` of a resolved scenario pass by pass (:func:`scenario_pass`,
    :func:`bdpd.vbi.simulate_pass` on the crossing's influence matrix): the path of
    the iterative solver, and the reference the batched kernel is tested against."""
    cache = ModelCache() if cache is None else cache
    pair_seed = _pair_seed(seed)
    road_seed, noise_b, noise_m = pair_seed.spawn(3)
    chainage = chainage_errors(s, seed=pair_seed)  # a 4th child, only if drawn
    if carpet is None:
        carpet = scenario_carpet(s, seed=road_seed)
    vehicle, model = vehicles(s)
    span = bridge_length(s)
    grid = np.linspace(0.0, span, GRID_POINTS)
    n0 = pair_seed.n_children_spawned - 3 - (chainage is not None)
    lead_seeds = _lead_in_seeds(pair_seed, n0)
    passes, positions, lost = [], [], False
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
        if which == "monitoring" and s["inversion"]["drift_removal"] == "approach":
            m = dataclasses.replace(m, ap=remove_pair_drift(s, m, passes[0]))
        passes.append(m)
        positions.append(wheel_position(s, which))
        lost = lost or bool(m.forward.contact_lost.any())
    reg = None
    if passes[0].profiles is None:
        diff, true, reg = _pass_bdpd(s, passes, grid, chainage=chainage)
        per_contact = per_true = None
        names = ()
    else:
        per_contact, per_true = contact_bdpd(passes[0], passes[1], grid=grid)
        diff, true = per_contact.mean(axis=0), per_true.mean(axis=0)
        names = tuple(passes[0].profiles.names)
    out = indicators(grid, diff, damage_at=damage_position(s))
    out["bdpd_error"] = float(np.max(np.abs(diff - true)))
    return PairResult(
        x=grid,
        bdpd=diff,
        bdpd_true=true,
        outputs=out,
        positions=(positions[0], positions[1]),
        contact_lost=lost,
        contact_bdpd=per_contact,
        contact_bdpd_true=per_true,
        contact_names=names,
        chainage=chainage,
        registration=reg,
    )


def _pass_bdpd(
    s: Mapping, passes: list, grid: np.ndarray, *, chainage: tuple | None = None
) -> tuple[np.ndarray, np.ndarray, Registration | None]:
    """BDPD and its truth of a quarter-car pair (baseline, monitoring) on ``grid``,
    and the monitoring pass's registration.

    With positioning errors (:func:`chainage_errors`) each pass's AP is placed at its
    declared positions ``e + (1 + k) x``; with ``measurement.registration`` the
    monitoring pass is then registered onto the baseline pass
    (:func:`register_monitoring`). The truth keeps the true positions.
    """
    (b, m) = (p.forward for p in passes)
    aps = [(b.x, passes[0].ap), (m.x, passes[1].ap)]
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
    true = bdpd(b.x, b.bridge_displacement, m.x, m.bridge_displacement, grid=grid)
    return diff, true, reg


def contact_bdpd(
    baseline: MeasuredPass, monitoring: MeasuredPass, *, grid: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """BDPD of each apparent profile of a multi-axle pair, all at the same bridge
    positions, and its truth.

    AP c of a pass lies at ``x_first - offsets[c]`` (:class:`MeasuredPass`), so each
    is shifted by its own offset before the difference (paper Eq. 10, per contact);
    the truth is the same difference of the weighted bridge displacement under the
    contact's tyres (``profiles.weights``).

    Returns
    -------
    bdpd, bdpd_true : ndarray (C, G)
        [m] on ``grid`` [m from the bridge start].
    """
    pb, pm = baseline.profiles, monitoring.profiles
    if pb is None or pm is None or not np.array_equal(pb.offsets, pm.offsets):
        raise ValueError(
            "contact_bdpd needs two multi-axle passes of the same vehicle (their "
            "apparent profiles at the same offsets)"
        )
    xb, xm = baseline.forward.x[:, 0], monitoring.forward.x[:, 0]
    wb = baseline.forward.bridge_displacement @ pb.weights.T
    wm = monitoring.forward.bridge_displacement @ pm.weights.T
    return (
        _contact_bdpd(xb, baseline.ap, xm, monitoring.ap, pb.offsets, grid=grid),
        _contact_bdpd(xb, wb, xm, wm, pb.offsets, grid=grid),
    )


def _lead_in_seeds(pair_seed: np.random.SeedSequence, n0: int) -> list:
    """Seeds of the two passes' lead-in roads: children 4 and 5 of the pair seed
    (0-2: road and noise, 3: the positioning errors; ``n0`` its children before
    those), so that every stream keeps its values whatever is drawn."""
    return [
        np.random.SeedSequence(
            pair_seed.entropy,
            spawn_key=(*pair_seed.spawn_key, n0 + k),
            pool_size=pair_seed.pool_size,
        )
        for k in (4, 5)
    ]


def _lead_in_pass(s: Mapping, *, damaged: bool, y: float, carpet, cache, seed):
    """(path, road elevation, first recorded sample) of a pass with a lead-in
    (:func:`lead_in_forward`'s pass for the batched kernel): the wheel path of the
    scenario with ``road.approach + road.lead_in`` of approach, the pass's lead-in
    road joined to its track at the record start, and the index of the sample at
    ``-road.approach`` (the record starts there)."""
    a, lead = s["road"]["approach"], s["road"]["lead_in"]
    longer = {k: dict(v) for k, v in s.items()}
    longer["road"]["approach"] = a + lead
    path = cache.path(longer, damaged=damaged, y=y)
    track = SmoothProfile() if carpet is None else carpet.track(y)
    lead_road = lead_in_road(s, seed=seed)
    road = track if lead_road is None else JoinedProfile(lead_road, track, x_join=-a)
    step = s["vehicle"]["speed"] * s["measurement"]["dt"]
    i0 = int(np.searchsorted(path.x, -a - 1e-6 * step))
    return path, road.elevation(path.x), i0


def _recorded(forward: tuple, i0: int, cuts: dict) -> tuple:
    """A batched pass ``(batch, row, finite, contact_lost)`` from sample ``i0`` on
    (the record of a lead-in pass): the batch's samples from ``i0`` (views, one
    object per batch and ``i0``) and the contact flag of those samples."""
    batch, row, finite, _ = forward
    key = (id(batch), i0)
    if key not in cuts:
        cuts[key] = (
            batch,  # holds the batch: its id stays
            BatchPasses(
                x=batch.x[i0:],
                road=batch.road[:, i0:],
                states=batch.states[:, :, i0:],
                weight=batch.weight,
                tyre_stiffness=batch.tyre_stiffness,
                finite=batch.finite,
                contact_lost=batch.contact_lost,
            ),
        )
    cut = cuts[key][1]
    return cut, row, finite, bool(np.any(cut.contact_force(row) > 0.0))


def batchable(s: Mapping) -> bool:
    """Whether :func:`run_pairs` batches the passes of scenario ``s`` (the coupled
    solver, without positioning errors or registration; and a quarter car; drift
    removal and lead-in roads are batched); other scenarios run
    :func:`pair_by_passes`."""
    m = s["measurement"]
    return (
        s["solver"]["method"] == "coupled"
        and m["chainage_error_sd"] == 0
        and m["chainage_scale_sd"] == 0
        and m["registration"] == "none"
    )


def run_pairs(
    scenarios: Sequence[Mapping],
    *,
    seeds: Sequence,
    carpet: Carpet | None = None,
    cache: ModelCache | None = None,
    resolved: bool = False,
    errors: tuple[type[BaseException], ...] = (),
) -> list:
    """:func:`run_pair` of many scenarios, their forward passes run as one batch.

    Three stages, each over every pass: the wheel paths (:meth:`ModelCache.path`) and
    road tracks; the forward passes, grouped by their kinematics and run by the
    batched coupled solver (:func:`bdpd.vbi.batch.simulate_batch`); then per pass the
    sensor noise and the inversion (:func:`bdpd.measurement.measure_pass`'s steps,
    same seeds), and per pair the BDPD. A pair's result does not depend on the other
    scenarios of the call, bit for bit, and equals :func:`run_pair` to round-off
    (which runs the influence-matrix solver of :func:`bdpd.vbi.simulate_pass`).

    Parameters
    ----------
    scenarios : sequence of mapping
        Scenarios as for :func:`run_pair` (validated unless ``resolved``).
    seeds : sequence
        One seed per scenario (int or SeedSequence).
    carpet, cache, resolved
        As for :func:`run_pair`.
    errors : tuple of exception types
        A pair raising one of these gets the exception in its place in the result;
        any other exception propagates.

    Returns
    -------
    list of PairResult (or exception)
        In the order of ``scenarios``.
    """
    cache = ModelCache() if cache is None else cache
    if len(seeds) != len(scenarios):
        raise ValueError("run_pairs needs one seed per scenario")
    results: list = [None] * len(scenarios)
    rows = []  # (index, scenario, inversion model, [(pass, noise seed, y, time)] x 2)
    passes = []  # [path, true vehicle, road elevation]
    tracks: dict = {}  # (carpet, positions) -> [(pass, y)]: roads formed at once
    for i, (scenario, seed) in enumerate(zip(scenarios, seeds, strict=True)):
        try:
            s = scenario if resolved else resolve(scenario)
            vehicle, model = vehicles(s)
            if not (batchable(s) and type(vehicle) is QuarterCar):
                results[i] = pair_by_passes(s, seed=seed, carpet=carpet, cache=cache)
                continue
            pair_seed = _pair_seed(seed)
            road_seed, noise_b, noise_m = pair_seed.spawn(3)
            lead_seeds = (  # made only when drawn: a SeedSequence costs ~20 us
                _lead_in_seeds(pair_seed, pair_seed.n_children_spawned - 3)
                if s["road"]["lead_in"] > 0
                else (None, None)
            )
            c = scenario_carpet(s, seed=road_seed) if carpet is None else carpet
            mine = []
            for which, damaged, noise_seed, lead_seed in (
                ("baseline", False, noise_b, lead_seeds[0]),
                ("monitoring", True, noise_m, lead_seeds[1]),
            ):
                y = wheel_on_carpet(s, which, c)
                if s["road"]["lead_in"] > 0:
                    path, road, i0 = _lead_in_pass(
                        s, damaged=damaged, y=y, carpet=c, cache=cache, seed=lead_seed
                    )
                    mine.append((len(passes), noise_seed, y, path.time[i0:], i0))
                    passes.append([path, vehicle, road])
                    continue
                path = cache.path(s, damaged=damaged, y=y)
                mine.append((len(passes), noise_seed, y, path.time, 0))
                if c is None:
                    passes.append([path, vehicle, np.zeros(path.steps)])
                else:
                    key = (id(c), id(path.x))
                    tracks.setdefault(key, (c, path.x, []))[2].append((len(passes), y))
                    passes.append([path, vehicle, None])
            rows.append((i, s, model, mine))
        except errors as err:
            results[i] = err
    failed = _road_tracks(passes, tracks, errors)
    if failed:  # a row with a pass off its carpet gets the (first) pass's error
        kept = []
        for row in rows:
            bad = [failed[k] for k, *_ in row[3] if k in failed]
            if bad:
                results[row[0]] = bad[0]
            else:
                kept.append(row)
        rows = kept
    live = sorted(k for row in rows for k, *_ in row[3])
    forward = dict(zip(live, _forward_batches([passes[k] for k in live]), strict=True))
    splines: dict = {}  # (batch, span) -> GridSpline, shared by the batch's pairs
    cuts: dict = {}  # (batch, first sample) -> the record of lead-in passes
    for i, s, model, mine in rows:
        try:
            two = [
                (forward[k] if i0 == 0 else _recorded(forward[k], i0, cuts), ns, y, tk)
                for k, ns, y, tk, i0 in mine
            ]
            results[i] = _pair_result(s, model, two, splines)
        except errors as err:
            results[i] = err
    return results


def _road_tracks(passes: list, tracks: dict, errors: tuple) -> dict:
    """Fill in the road elevations of ``passes`` (their third entry), for each
    carpet and wheel positions all tracks at once (:meth:`Carpet.track_elevations`,
    equal to ``carpet.track(y).elevation(x)`` bit for bit); returns ``{pass: error}``
    of the passes whose positions leave their carpet (an error of ``errors``; any
    other propagates)."""
    failed = {}
    for c, x, members in tracks.values():
        try:
            z = c.track_elevations([y for _, y in members], x)
        except errors as err:  # the same positions and carpet: the same error
            failed.update((k, err) for k, _ in members)
            continue
        for (k, _), zk in zip(members, z, strict=True):
            passes[k][2] = zk
    return failed


def _forward_batches(passes: list) -> list:
    """Forward passes ``(batch, row, finite, contact_lost)`` of ``(path, vehicle,
    road)``, batched by the paths' kinematics; ``finite`` and ``contact_lost`` (a
    tyre force > 0 somewhere) are each row's flags, found by the kernel."""
    groups: dict[tuple, list[int]] = {}
    for k, (path, _, _) in enumerate(passes):
        groups.setdefault(path.shape_key, []).append(k)
    out: list = [None] * len(passes)
    for members in groups.values():
        batch = simulate_batch(
            [passes[k][0] for k in members],
            [passes[k][1] for k in members],
            np.stack([passes[k][2] for k in members]),
        )
        for row, k in enumerate(members):
            out[k] = (
                batch,
                row,
                bool(batch.finite[row]),
                bool(batch.contact_lost[row]),
            )
    return out


def _grid_spline(splines: dict, batch, grid: np.ndarray):
    """The :class:`bdpd.vbi.kernels.GridSpline` of a batch's positions onto ``grid``,
    prepared once per batch and grid."""
    from bdpd.vbi.kernels import GridSpline

    key = (id(batch), grid[-1])
    if key not in splines:
        splines[key] = (batch, GridSpline(batch.x, grid))  # holds the batch: id stays
    return splines[key][1]


def _pair_result(
    s: Mapping, model: QuarterCar, two: list, splines: dict | None = None
) -> PairResult:
    """Noise, inversion and BDPD of a pair's two forward passes (the post-processing
    of :func:`run_pair`, stage by stage).

    The BDPD is :func:`bdpd.difference.bdpd` of the two APs (and of the bridge
    displacements for the truth), each interpolated onto the grid by the spline of
    :func:`bdpd.difference.on_grid`, here prepared once per batch
    (:class:`bdpd.vbi.kernels.GridSpline`). With ``inversion.drift_removal:
    approach`` the monitoring AP loses the drift fitted against the baseline AP
    (:func:`_drift_removed`, as :func:`pair_by_passes`); ``two`` holds per pass
    ``(forward, noise seed, y, time)``.
    """
    splines = {} if splines is None else splines
    grid = np.linspace(0.0, bridge_length(s), GRID_POINTS)
    on_grid, lost, baseline_ap = [], False, None
    for which, ((batch, row, finite, lost_row), noise_seed, _, t) in zip(
        ("baseline", "monitoring"), two, strict=True
    ):
        if not finite:
            raise ArithmeticError("the forward pass is not finite")
        acc = channel_noise_of_finite(  # the kernel found the pass finite
            batch.states[4:6, row],
            snr_db=s["measurement"]["snr_db"],
            seed=noise_seed,
        )
        ap = apparent_profile(
            acc[0],
            acc[1],
            vehicle=model,
            dt=s["measurement"]["dt"],
            initial_conditions=inversion_initial_conditions(s, which),
            true_state=batch.initial_state(row),
        )
        if which == "baseline":
            baseline_ap = (batch.x, ap)
        elif s["inversion"]["drift_removal"] == "approach":  # as pair_by_passes
            ap = _drift_removed(t, batch.x, ap, *baseline_ap)
        spline = _grid_spline(splines, batch, grid)
        on_grid.append(spline(np.stack([ap, batch.bridge_displacement[row]])))
        lost = lost or lost_row
    diff = on_grid[1][0] - on_grid[0][0]
    true = on_grid[1][1] - on_grid[0][1]
    out = indicators(grid, diff, damage_at=damage_position(s))
    out["bdpd_error"] = float(np.max(np.abs(diff - true)))
    return PairResult(
        x=grid,
        bdpd=diff,
        bdpd_true=true,
        outputs=out,
        positions=(two[0][2], two[1][2]),
        contact_lost=lost,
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


def registration_of(s: Mapping, reference, other) -> Registration:
    """Registration of pass ``other`` ``(x, ap)`` onto the ``reference`` pass, both at
    their declared positions, by ``measurement.registration`` (``approach``: shift,
    ``approach_scale``: shift and scale; :func:`bdpd.registration.register` with
    ``measurement.registration_max_shift``); possibly flagged (ambiguous)."""
    m = s["measurement"]
    return register(
        *reference,
        *other,
        span=bridge_length(s),
        max_shift=m["registration_max_shift"],
        scale=m["registration"] == "approach_scale",
    )


def register_monitoring(s: Mapping, baseline, monitoring) -> Registration:
    """Registration of the monitoring pass ``(x, ap)`` onto the baseline pass
    (:func:`registration_of`); an ambiguous one fails the pair."""
    m = s["measurement"]
    reg = registration_of(s, baseline, monitoring)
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
    "registration_of",
    "resolve",
    "resolve_changes",
    "pair_by_passes",
    "run_pair",
    "run_pairs",
    "scenario_pass",
    "vehicles",
]
