"""A campaign manifest: its keys, their validation, and the files it names.

A campaign is a *manifest* (YAML; :func:`load_manifest`, keys in :data:`KEYS`)
naming the bridge, the vehicle, the signal conventions, the processing and the pass
files, each with a ``state`` label (``baseline``, ``2026-06``...); :mod:`bdpd.campaign`
analyses it.


Manifest keys (:data:`KEYS`; paths relative to the manifest)::

    name: example                    # required; [A-Za-z0-9_.-]+
    bridge: {span: 10.0}             # required span [m]; other keys: the simulator's
                                     # bridge section (used by --calibrate only)
    vehicle: vehicle.yaml            # vehicle file, or inline properties (without
                                     # model: a quarter car); default: the paper's car
    signals: {units: g, gravity_included: true, gravity: 9.80665, lowpass_hz: null}
    processing: {drift_removal: approach, degree: 2, skip_s: 1.0}
    alignment: {method: none}        # or {method: approach, max_shift: 10.0,
                                     #     scale: false, skip_s: 0.6}: bdpd.registration
    reference: baseline              # default: the first pass's state
    damage_at: 7.0                   # suspected damage position [m] (optional)
    calibration: {statistic: bdpd_peak, false_alarm_rate: 0.05, road_class: A,
                  road_spacing: 0.05, wander_sigma: 0.25, snr_db: 60,
                  truck_sd: 0.0, lead_in: null, seed: 1}
    passes:
      - {file: p01.csv, state: baseline, bridge_start: 100.0}
      - {file: p02.csv, state: 2026-12, bridge_start: 98.7, speed: 24.6}

``bridge_start`` is the position (``position_m``; without that column: metres
travelled since the first sample) where the first axle reaches the bridge; required
for CSV, default 0 for netCDF passes (their ``x`` is from the bridge start).
``processing.skip_s`` defaults to 1.0 s (issue 13 suggested 0.5 s): the paper's
quarter car's suspension transient decays with tau = 1/(zeta omega) = 0.13 s, and
a pass entering the record 0.4 s after starting from rest left 31.8 um (10 % of a
20 % crack's 313 um peak) after a 0.5 s skip, 0.56 um (0.18 %) after 1.0 s
(tests/test_campaign.py). Record at least ~2 s of approach.
``speed`` [m/s] only where the file has neither ``position_m`` nor ``speed_mps``.
States are always strings (YAML would read 2026-06-01 as a date).
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from bdpd.difference import INDICATORS
from bdpd.drift import METHODS as DRIFT_METHODS
from bdpd.recording import STANDARD_GRAVITY, UNITS
from bdpd.registration import MAX_SHIFT
from bdpd.vehicle import QuarterCar, load_vehicle, vehicle_from_dict

ALIGNMENT_METHODS = ("none", "approach")
"""``alignment.method``: none (declared positions), or approach: register every pass
onto the reference pass by its apparent profile off the span (:mod:`bdpd.registration`,
issue 18)."""

ALIGNMENT_SKIP_S = 0.6
"""``alignment.skip_s``: seconds at the start of each record the registration does
not use [s] (the transient of the inversion from zero initial conditions). Shorter
than ``processing.skip_s``: the registration fits an offset and a quadratic drift
itself. On the example campaign (60 m approach, 500 Hz; two realisations of it) the
shifts of correctly declared passes are within 0.8 mm with 0.6 s, 0.7 mm with 1 s,
1.9 mm with 0.3 s and 7.7 mm with 0."""

STATISTICS = INDICATORS
"""``calibration.statistic``: the indicator the p-value is computed from."""

_SECTIONS = {
    "signals": {
        "units": (None, "one of m/s2, g"),
        "gravity_included": (None, "true or false"),
        "gravity": (STANDARD_GRAVITY, "a number > 0 [m/s2]"),
        "lowpass_hz": (None, "null or a number > 0 [Hz]"),
    },
    "processing": {
        "drift_removal": ("approach", "one of approach, none"),
        "degree": (2, "a whole number 0-4"),
        "skip_s": (1.0, "a number >= 0 [s]"),
    },
    "alignment": {
        "method": ("none", "one of none, approach"),
        "max_shift": (MAX_SHIFT, "a number > 0 [m]"),
        "scale": (False, "true or false"),
        "skip_s": (ALIGNMENT_SKIP_S, "a number >= 0 [s]"),
    },
    "calibration": {
        "statistic": ("bdpd_peak", "one of " + ", ".join(STATISTICS)),
        "false_alarm_rate": (0.05, "a number in (0, 1)"),
        "road_class": ("A", "an ISO 8608 class A-H"),
        "road_spacing": (0.05, "a number > 0 [m]"),
        "wander_sigma": (0.25, "a number >= 0 [m]"),
        "snr_db": (60.0, "null or a number [dB]"),
        "truck_sd": (0.0, "a number >= 0"),
        "lead_in": (None, "null (auto) or a number >= 0 [m]"),
        "seed": (1, "a whole number >= 0"),
    },
}
KEYS = {
    "name": "required; letters, digits, _ . -",
    "bridge": "required mapping with span [m] (and simulator bridge keys)",
    "vehicle": "vehicle file (path) or mapping of properties; default the paper's car",
    "reference": "state label; default the first pass's state",
    "damage_at": "null or suspected damage position [m] on the span",
    "passes": "required list of {file, state, bridge_start, speed}",
    **{s: "mapping: " + ", ".join(v) for s, v in _SECTIONS.items()},
}
"""Top-level manifest keys and what they hold."""

PASS_KEYS = ("file", "state", "bridge_start", "speed")


@dataclass(frozen=True)
class PassEntry:
    """One pass of the manifest."""

    file: Path
    state: str
    bridge_start: float | None
    speed: float | None


@dataclass(frozen=True, eq=False)
class Manifest:
    """A validated campaign manifest (:func:`manifest_from_dict`)."""

    name: str
    span: float
    bridge: dict
    vehicle: object
    vehicle_file: Path | None
    signals: dict
    processing: dict
    alignment: dict
    reference: str
    damage_at: float | None
    calibration: dict
    passes: tuple
    path: Path | None = None
    raw: dict = field(default_factory=dict)

    @property
    def states(self) -> tuple[str, ...]:
        """State labels in order of first appearance, the reference first."""
        seen = [self.reference]
        for p in self.passes:
            if p.state not in seen:
                seen.append(p.state)
        return tuple(seen)


def _section(where: str, value, spec: dict) -> dict:
    if value is None:
        value = {}
    if not isinstance(value, Mapping):
        raise ValueError(f"manifest: {where} must be a mapping, got {value!r}")
    unknown = sorted(set(value) - set(spec))
    if unknown:
        raise ValueError(
            f"manifest: unknown key {where}.{unknown[0]}; allowed: {', '.join(spec)}"
        )
    return {k: value.get(k, default) for k, (default, _) in spec.items()}


def _bad(key: str, value, allowed: str) -> ValueError:
    return ValueError(f"manifest: {key} must be {allowed}, got {value!r}")


def _number(key, value, *, low=None, low_open=False, high=None, none=False):
    if value is None and none:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _bad(key, value, "a number")
    v = float(value)
    if not math.isfinite(v):
        raise _bad(key, value, "finite")
    if low is not None and (v < low or (low_open and v == low)):
        raise _bad(key, value, f"{'>' if low_open else '>='} {low:g}")
    if high is not None and v >= high:
        raise _bad(key, value, f"< {high:g}")
    return v


def manifest_from_dict(d: Mapping, *, base: Path | None = None) -> Manifest:
    """Validate a manifest mapping (see the module docstring); paths from ``base``.

    Raises
    ------
    ValueError
        Naming the key (``passes[3].state``, ``signals.units``...) and what is
        allowed: unknown keys, wrong types, unknown reference state, no passes.
    """
    if not isinstance(d, Mapping):
        raise ValueError("manifest: must be a mapping of keys")
    unknown = sorted(set(d) - set(KEYS))
    if unknown:
        raise ValueError(
            f"manifest: unknown key {unknown[0]}; allowed: {', '.join(KEYS)}"
        )
    base = Path(".") if base is None else Path(base)
    name = d.get("name")
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        raise _bad("name", name, "a name of letters, digits, _ . -")
    bridge = d.get("bridge")
    if not isinstance(bridge, Mapping) or "span" not in bridge:
        raise _bad("bridge", bridge, "a mapping with span [m]")
    span = _number("bridge.span", bridge["span"], low=0.0, low_open=True)
    bridge = dict(bridge)
    # the simulator's bridge keys: checked by the scenario (only span without calibration)
    from bdpd import scenario

    try:
        scenario.resolve({"bridge": bridge})
    except ValueError as err:
        raise ValueError(f"manifest: bridge: {err}") from None
    vfile, vehicle = None, QuarterCar()
    v = d.get("vehicle")
    if isinstance(v, str):
        vfile = (base / v).resolve()
        if not vfile.is_file():
            raise ValueError(f"manifest: vehicle: {vfile}: no such vehicle file")
        vehicle = load_vehicle(vfile)
    elif isinstance(v, Mapping):
        vd = dict(v) if "model" in v else {"model": "quarter_car", **v}
        try:
            vehicle = vehicle_from_dict(vd)
        except ValueError as err:
            raise ValueError(f"manifest: vehicle: {err}") from None
    elif v is not None:
        raise _bad("vehicle", v, "a vehicle file path or a mapping of properties")
    sig = _section("signals", d.get("signals"), _SECTIONS["signals"])
    if sig["units"] is not None and sig["units"] not in UNITS:
        raise _bad("signals.units", sig["units"], "one of " + ", ".join(UNITS))
    if sig["gravity_included"] is not None and not isinstance(
        sig["gravity_included"], bool
    ):
        raise _bad("signals.gravity_included", sig["gravity_included"], "true or false")
    sig["gravity"] = _number("signals.gravity", sig["gravity"], low=0.0, low_open=True)
    sig["lowpass_hz"] = _number(
        "signals.lowpass_hz", sig["lowpass_hz"], low=0.0, low_open=True, none=True
    )
    proc = _section("processing", d.get("processing"), _SECTIONS["processing"])
    if proc["drift_removal"] not in DRIFT_METHODS:
        raise _bad(
            "processing.drift_removal", proc["drift_removal"], "approach or none"
        )
    deg = proc["degree"]
    if isinstance(deg, bool) or not isinstance(deg, int) or not 0 <= deg <= 4:
        raise _bad("processing.degree", deg, "a whole number 0-4")
    proc["skip_s"] = _number("processing.skip_s", proc["skip_s"], low=0.0)
    ali = _section("alignment", d.get("alignment"), _SECTIONS["alignment"])
    if ali["method"] not in ALIGNMENT_METHODS:
        raise _bad(
            "alignment.method", ali["method"], "one of " + ", ".join(ALIGNMENT_METHODS)
        )
    ali["max_shift"] = _number(
        "alignment.max_shift", ali["max_shift"], low=0.0, low_open=True
    )
    if not isinstance(ali["scale"], bool):
        raise _bad("alignment.scale", ali["scale"], "true or false")
    ali["skip_s"] = _number("alignment.skip_s", ali["skip_s"], low=0.0)
    cal = _section("calibration", d.get("calibration"), _SECTIONS["calibration"])
    if cal["statistic"] not in STATISTICS:
        raise _bad(
            "calibration.statistic", cal["statistic"], "one of " + ", ".join(STATISTICS)
        )
    cal["false_alarm_rate"] = _number(
        "calibration.false_alarm_rate",
        cal["false_alarm_rate"],
        low=0.0,
        low_open=True,
        high=1.0,
    )
    from bdpd.road import ISO_CLASSES

    if cal["road_class"] not in ISO_CLASSES:
        raise _bad(
            "calibration.road_class",
            cal["road_class"],
            "one of " + ", ".join(ISO_CLASSES),
        )
    cal["road_spacing"] = _number(
        "calibration.road_spacing", cal["road_spacing"], low=0.0, low_open=True
    )
    cal["wander_sigma"] = _number(
        "calibration.wander_sigma", cal["wander_sigma"], low=0.0
    )
    cal["snr_db"] = _number("calibration.snr_db", cal["snr_db"], none=True)
    cal["truck_sd"] = _number("calibration.truck_sd", cal["truck_sd"], low=0.0)
    cal["lead_in"] = _number("calibration.lead_in", cal["lead_in"], low=0.0, none=True)
    seed = cal["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise _bad("calibration.seed", seed, "a whole number >= 0")
    damage_at = _number("damage_at", d.get("damage_at"), low=0.0, none=True)
    if damage_at is not None and damage_at > span:
        raise _bad("damage_at", damage_at, f"on the span [0, {span:g}] m")
    raw_passes = d.get("passes")
    if not isinstance(raw_passes, list) or not raw_passes:
        raise _bad("passes", raw_passes, "a non-empty list of {file, state, ...}")
    passes = []
    for i, p in enumerate(raw_passes):
        where = f"passes[{i}]"
        if not isinstance(p, Mapping):
            raise _bad(where, p, "a mapping {file, state, bridge_start, speed}")
        bad = sorted(set(p) - set(PASS_KEYS))
        if bad:
            raise ValueError(
                f"manifest: unknown key {where}.{bad[0]}; allowed: {', '.join(PASS_KEYS)}"
            )
        for key in ("file", "state"):
            if key not in p:
                raise ValueError(f"manifest: {where}.{key} is required")
        if not isinstance(p["file"], str):
            raise _bad(f"{where}.file", p["file"], "a path")
        state = p["state"]
        if (
            isinstance(state, bool)
            or state is None
            or isinstance(state, Mapping | list)
        ):
            raise _bad(f"{where}.state", state, "a label")
        f = (base / p["file"]).resolve()
        bs = _number(f"{where}.bridge_start", p.get("bridge_start"), none=True)
        if bs is None and f.suffix != ".nc":
            raise ValueError(
                f"manifest: {where}.bridge_start is required for a CSV pass ({p['file']})"
            )
        sp = _number(
            f"{where}.speed", p.get("speed"), low=0.0, low_open=True, none=True
        )
        passes.append(PassEntry(f, str(state), bs, sp))
    states = [p.state for p in passes]
    ref = d.get("reference", states[0])
    if ref is None or isinstance(ref, bool | Mapping | list):
        raise _bad("reference", ref, "a state label")
    ref = str(ref)
    if ref not in states:
        raise ValueError(
            f"manifest: reference {ref!r} is not the state of any pass; states: "
            f"{', '.join(dict.fromkeys(states))}"
        )
    return Manifest(
        name=name,
        span=span,
        bridge=bridge,
        vehicle=vehicle,
        vehicle_file=vfile,
        signals=sig,
        processing=proc,
        alignment=ali,
        reference=ref,
        damage_at=damage_at,
        calibration=cal,
        passes=tuple(passes),
        raw=copy.deepcopy(dict(d)),
    )


def load_manifest(path: str | Path) -> Manifest:
    """Read and validate a YAML manifest; states and dates are read as strings."""
    import yaml

    from bdpd.vehicle.files import _yaml_loader

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such manifest")
    loader = _yaml_loader()
    # dates stay strings: drop the timestamp resolver
    loader.yaml_implicit_resolvers = {
        k: [r for r in v if r[0] != "tag:yaml.org,2002:timestamp"]
        for k, v in loader.yaml_implicit_resolvers.items()
    }
    try:
        d = yaml.load(path.read_text(), Loader=loader)  # noqa: S506 (safe loader)
    except yaml.YAMLError as err:
        raise ValueError(f"{path}: not valid YAML ({err})") from None
    try:
        m = manifest_from_dict(d, base=path.parent)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None
    return Manifest(**{**m.__dict__, "path": path.resolve()})


def input_files(m: Manifest) -> list[Path]:
    """The manifest, the vehicle file and every pass file (workflow inputs)."""
    files = [m.path] if m.path else []
    if m.vehicle_file:
        files.append(m.vehicle_file)
    return files + [p.file for p in m.passes]
