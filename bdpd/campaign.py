"""A measurement campaign: recorded passes in, apparent profiles, BDPD and p-values out.

A campaign is a *manifest* (YAML; :func:`load_manifest`, keys in :data:`KEYS`)
naming the bridge, the vehicle, the signal conventions, the processing and the pass
files, each with a ``state`` label (``baseline``, ``2026-06``...). :func:`analyse`
then

1. reads every pass (:func:`bdpd.recording.read_recording`) and inverts it from zero
   initial conditions (Eqs. 8-9; the vehicle's state at the start of a recording is
   unknown);
2. aligns the passes (``alignment``, :func:`align`): ``method: none`` takes the
   declared positions as they are; ``approach`` registers every pass onto the
   reference pass by its AP off the span (:mod:`bdpd.registration`, issue 18);
3. removes each pass's drift against the reference pass on the approach
   (:mod:`bdpd.drift`; ``processing``);
4. interpolates the APs onto the common road grid ``x_road`` (the recorded approach
   and the span; cubic spline, :func:`bdpd.difference.on_grid`), averages them per
   state, and takes the BDPD of each state's mean AP against the reference state's
   on the span grid ``x`` (paper §5), with its indicators.

:func:`calibrate` simulates N healthy-vs-healthy campaigns with the declared bridge
and vehicle, the same passes (numbers per state, speeds, sampling, recorded
approach) and the uncertainty of the manifest's ``calibration`` section (random
ISO 8608 road, transverse wander, sensor noise, vehicle-property errors, each
pass entering the recorded stretch in its own state), runs them through the same
analysis, and gives each state a p-value ``(k + 1)/(N + 1)``, k the simulated
campaigns whose statistic is at least the observed one; the threshold at the
false-alarm rate alpha is the ``m``-th largest simulated value, ``m = floor(alpha
(N + 1))``, so that ``p <= alpha`` exactly when the statistic exceeds it.

Manifest keys (:data:`KEYS`; paths relative to the manifest)::

    name: example                    # required; [A-Za-z0-9_.-]+
    bridge: {span: 10.0}             # required span [m]; other keys: the simulator's
                                     # bridge section (used by --calibrate only)
    vehicle: vehicle.yaml            # vehicle file, or inline properties (without
                                     # model: a quarter car); default: the paper's car
    signals: {units: g, gravity_included: true, gravity: 9.80665, lowpass_hz: null}
    processing: {drift_removal: approach, degree: 2, skip_s: 1.0}
    alignment: {method: none}        # or {method: approach, max_shift: 10.0, scale: false, skip_s: 0.6}
    reference: baseline              # default: the first pass's state
    damage_at: 7.0                   # suspected damage position [m] (optional)
    calibration: {statistic: bdpd_peak, false_alarm_rate: 0.05, road_class: A,
                  road_spacing: 0.05, wander_sigma: 0.25, snr_db: 60,
                  truck_sd: 0.0, lead_in: 20.0, seed: 1}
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
import dataclasses
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from bdpd import _checks
from bdpd.difference import INDICATORS, common_grid, indicators, on_grid
from bdpd.drift import METHODS as DRIFT_METHODS
from bdpd.drift import approach_mask, remove_drift
from bdpd.recording import (
    STANDARD_GRAVITY,
    UNITS,
    RecordedProfile,
    Recording,
    check_covers,
    invert,
    positions,
    read_recording,
    sha256,
)
from bdpd.registration import MAX_SHIFT, Registration, register
from bdpd.vehicle import PROPERTY_NAMES, QuarterCar, load_vehicle, vehicle_from_dict

SPACING = 0.025
"""Spacing of the grids ``x`` and ``x_road`` [m] (as :func:`bdpd.difference.common_grid`)."""

RUN_OUT = 0.5
"""Road simulated beyond a recorded pass's last position [m] (so that it is reached)."""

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
        "lead_in": (20.0, "a number >= 0 [m]"),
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
    cal["lead_in"] = _number("calibration.lead_in", cal["lead_in"], low=0.0)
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


# -- analysis --------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Pass:
    """A pass ready for analysis: its apparent profile(s) on its own samples."""

    name: str
    state: str
    profile: RecordedProfile
    recording: Recording


def read_passes(m: Manifest) -> list[Pass]:
    """Read and invert every pass of the manifest (errors name the file)."""
    out = []
    for p in m.passes:
        rec = read_recording(
            p.file,
            vehicle=m.vehicle,
            units=m.signals["units"],
            gravity_included=m.signals["gravity_included"],
            gravity=m.signals["gravity"],
            lowpass_hz=m.signals["lowpass_hz"],
        )
        bs = 0.0 if p.bridge_start is None else p.bridge_start
        try:
            x = positions(rec, bridge_start=bs, speed=p.speed)
        except ValueError as err:
            raise ValueError(f"{err} (manifest: speed of the pass)") from None
        out.append(_pass(p.file.name, p.state, rec, x, m))
    return out


def _pass(name, state, rec, x, m) -> Pass:
    prof = invert(rec, m.vehicle, x=x)
    check_covers(rec.path, prof.contact_x, m.span)
    return Pass(name, state, prof, rec)


def align(
    passes: list[Pass],
    alignment: Mapping,
    *,
    ref_index: int,
    span: float,
    skip_s: float = 0.0,
) -> tuple[list[Pass], list[Registration]]:
    """Passes aligned along the road before drift removal, and their registrations.

    ``method: none`` returns them unchanged (every registration the identity).
    ``method: approach`` registers each pass's first-contact AP onto the reference
    pass's over the road off the span (:func:`bdpd.registration.register`, with
    ``max_shift``, ``scale``, the first ``skip_s`` seconds of each record cut) and
    maps its positions onto the reference's, ``x -> (x - shift) / scale`` (the axle
    spacing is physical and kept). A flagged (ambiguous) registration is refused
    naming the pass file.
    """
    if alignment["method"] == "none":
        return passes, [Registration.identity() for _ in passes]
    ref = passes[ref_index].profile
    out, regs = [], []
    for i, p in enumerate(passes):
        if i == ref_index:
            out.append(p)
            regs.append(Registration.identity())
            continue
        prof = p.profile
        skip = max(_skip_m(ref, skip_s), _skip_m(prof, skip_s))
        try:
            reg = register(
                ref.contact_x[:, 0],
                ref.ap2d[:, 0],
                prof.contact_x[:, 0],
                prof.ap2d[:, 0],
                span=span,
                max_shift=alignment["max_shift"],
                scale=alignment["scale"],
                skip=skip,
            )
            u = reg.to_reference(prof.contact_x[:, 0], name=str(p.recording.path))
        except ValueError as err:
            raise ValueError(f"alignment: {err}") from None
        new = replace(prof, x=u + prof.offsets[0])
        out.append(replace(p, profile=new))
        regs.append(reg)
    return out, regs


def _skip_m(prof: RecordedProfile, skip_s: float) -> float:
    """Metres travelled in the first ``skip_s`` seconds of a record."""
    return float(np.interp(prof.time[0] + skip_s, prof.time, prof.x) - prof.x[0])


def _ref_at(ref: RecordedProfile, c: int, xq: np.ndarray, *, skip_s: float):
    """Reference AP of contact c at positions xq [m] and where that is valid."""
    xr = ref.contact_x[:, c]
    ok_t = ref.time >= ref.time[0] + skip_s
    lo, hi = float(xr[ok_t][0]) if ok_t.any() else np.inf, float(xr[-1])
    valid = (xq >= lo) & (xq <= hi)
    vals = np.zeros_like(xq)
    if valid.sum() >= 2:
        vals[valid] = on_grid(xr, ref.ap2d[:, c], xq[valid])
    return vals, valid


def drift_correct(passes: list[Pass], ref_index: int, processing: Mapping):
    """(corrected AP, drift) of every pass, (N, contacts) each (:mod:`bdpd.drift`).

    The reference pass is first levelled: a polynomial of the same degree in its
    time, fitted to its own AP over its approach (after ``skip_s``), is removed, so
    that the APs do not carry the reference's own drift (metres over a long record
    with a bias of a few mg). The road's longest wavelengths cannot be told from
    drift and go with it; the BDPD does not change (every pass, fitted to the
    levelled reference, moves by the same polynomial). Every other pass is then
    fitted to the levelled reference on its approach, never on the span.
    """
    if processing["drift_removal"] == "none":
        return [(p.profile.ap2d, np.zeros_like(p.profile.ap2d)) for p in passes]
    skip, degree = processing["skip_s"], processing["degree"]

    def fitted(p, reference_values, fit):
        try:
            return remove_drift(
                p.profile.time, p.profile.ap2d, reference_values, fit=fit, degree=degree
            )
        except ValueError as err:
            raise ValueError(f"{p.recording.path}: {err}") from None

    r = passes[ref_index]
    ref_fit = approach_mask(r.profile.time, r.profile.contact_x, skip_s=skip)
    ref_ap, ref_drift = fitted(r, np.zeros_like(r.profile.ap2d), ref_fit)
    ref = dataclasses.replace(r.profile, ap=ref_ap)
    out = []
    for i, p in enumerate(passes):
        if i == ref_index:
            out.append((ref_ap, ref_drift))
            continue
        xc = p.profile.contact_x
        refv = np.zeros_like(p.profile.ap2d)
        fit = approach_mask(p.profile.time, xc, skip_s=skip)
        for c in range(refv.shape[1]):
            refv[:, c], valid = _ref_at(ref, c, xc[:, c], skip_s=skip)
            fit[:, c] &= valid
        out.append(fitted(p, refv, fit))
    return out


@dataclass(frozen=True, eq=False)
class CampaignResult:
    """What :func:`analyse` computes (the arrays of ``campaign.nc``)."""

    x: np.ndarray
    x_road: np.ndarray
    passes: tuple
    pass_states: tuple
    states: tuple
    contacts: tuple
    apparent_profile: np.ndarray  # (pass, x_road, contact)
    drift: np.ndarray  # (pass, x_road, contact)
    mean_apparent_profile: np.ndarray  # (state, x_road, contact)
    bdpd_contact: np.ndarray  # (state, contact, x)
    bdpd: np.ndarray  # (state, x), contact-averaged
    indicators: dict  # name -> (state,)
    registrations: tuple = ()  # Registration of each pass (alignment)
    declared_profile: np.ndarray | None = None  # (pass, x_road): first contact's
    # AP at the declared positions, before alignment and drift removal


def analyse_passes(passes: list[Pass], m: Manifest) -> CampaignResult:
    """Steps 2-4 of the module docstring for passes already read and inverted."""
    states = tuple(dict.fromkeys([m.reference] + [p.state for p in passes]))
    ref_index = next(i for i, p in enumerate(passes) if p.state == m.reference)
    declared = [p.profile for p in passes]
    passes, registrations = align(
        passes,
        m.alignment,
        ref_index=ref_index,
        span=m.span,
        skip_s=m.alignment["skip_s"],
    )
    corrected = drift_correct(passes, ref_index, m.processing)
    x = common_grid(m.span, spacing=SPACING)
    h = x[1] - x[0]
    start = max(float(p.profile.contact_x[0].max()) for p in passes)
    k = int(math.floor(-start / h + 1e-9))
    x_road = np.concatenate([-h * np.arange(k, 0, -1), x])
    nc = passes[0].profile.ap2d.shape[1]
    if any(p.profile.ap2d.shape[1] != nc for p in passes):
        raise ValueError("all passes must have the same vehicle (number of contacts)")
    ap = np.empty((len(passes), x_road.size, nc))
    dr = np.empty_like(ap)
    for i, (p, (a, d)) in enumerate(zip(passes, corrected, strict=True)):
        for c in range(nc):
            xc = p.profile.contact_x[:, c]
            ap[i, :, c] = on_grid(xc, a[:, c], x_road)
            dr[i, :, c] = on_grid(xc, d[:, c], x_road)
    st = np.array([p.state for p in passes])
    mean = np.stack([ap[st == s].mean(axis=0) for s in states])
    span_part = mean[:, k:, :]  # (state, x, contact)
    bc = np.transpose(span_part - span_part[0], (0, 2, 1))
    b = bc.mean(axis=1)
    ind = {name: np.empty(len(states)) for name in INDICATORS}
    for j in range(len(states)):
        vals = indicators(x, b[j], damage_at=m.damage_at)
        for name in INDICATORS:
            ind[name][j] = vals[name]
    return CampaignResult(
        x=x,
        x_road=x_road,
        passes=tuple(p.name for p in passes),
        pass_states=tuple(p.state for p in passes),
        states=states,
        contacts=passes[0].profile.names,
        apparent_profile=ap,
        drift=dr,
        mean_apparent_profile=mean,
        bdpd_contact=bc,
        bdpd=b,
        indicators=ind,
        registrations=tuple(registrations),
        declared_profile=_road_profiles(declared, x_road),
    )


def _road_profiles(profiles: list[RecordedProfile], x_road: np.ndarray) -> np.ndarray:
    """(pass, x_road) first-contact AP on ``x_road``, NaN where a pass has no sample
    (linear: for the alignment figure only)."""
    out = np.full((len(profiles), x_road.size), np.nan)
    for i, prof in enumerate(profiles):
        xc, ap = prof.contact_x[:, 0], prof.ap2d[:, 0]
        inside = (x_road >= xc[0]) & (x_road <= xc[-1])
        out[i, inside] = np.interp(x_road[inside], xc, ap)
    return out


def analyse(m: Manifest) -> CampaignResult:
    """Read, invert, align, drift-correct, average and difference a campaign."""
    return analyse_passes(read_passes(m), m)


# -- calibration -----------------------------------------------------------------


@dataclass(frozen=True)
class PassPlan:
    """What a simulated pass copies from a recorded one."""

    state: str
    speed: float  # mean speed over the record [m/s]
    dt: float  # [s]
    start: float  # first sample's position from the bridge start [m] (< 0)
    end: float  # last sample's position [m] (>= span)


def plan_of(passes: list[Pass]) -> list[PassPlan]:
    """The recorded passes' states, speeds, sampling and extent (what is simulated)."""
    out = []
    for p in passes:
        x, t = p.profile.x, p.profile.time
        out.append(
            PassPlan(
                p.state,
                float((x[-1] - x[0]) / (t[-1] - t[0])),
                p.recording.dt,
                float(x[0]),
                float(x[-1]),
            )
        )
    return out


def simulated_scenario(m: Manifest, plan: PassPlan, *, lead_in: float) -> dict:
    """The scenario (:func:`bdpd.scenario.resolve`) of one simulated pass."""
    from bdpd import scenario

    if not isinstance(m.vehicle, QuarterCar):
        raise ValueError(
            "--calibrate supports the quarter car only (the simulated campaigns of a "
            "multi-axle vehicle are not implemented)"
        )
    cal = m.calibration
    bridge = {k: v for k, v in m.bridge.items()}
    return scenario.resolve(
        {
            "bridge": bridge,
            "vehicle": {
                **{k: getattr(m.vehicle, k) for k in PROPERTY_NAMES},
                "speed": plan.speed,
            },
            "road": {
                "class": cal["road_class"],
                "spacing": cal["road_spacing"],
                "approach": -plan.start + lead_in,
                "exit": max(0.0, plan.end - m.span) + RUN_OUT,
            },
            "measurement": {"dt": plan.dt, "snr_db": cal["snr_db"]},
            "inversion": {"initial_conditions": "zero"},
        }
    )


def simulate_campaign(
    m: Manifest,
    plans: list[PassPlan],
    *,
    seed,
    cache=None,
    damage: Mapping | None = None,
    damaged_states: tuple = (),
    bias=0.0,
    lead_ins=None,
) -> list[Pass]:
    """One simulated campaign of the manifest's bridge and vehicle, as passes.

    One random ISO 8608 road (``calibration.road_class``) for the whole campaign;
    each pass at its plan's speed and sampling, at its own transverse wander
    N(0, ``wander_sigma``), with its own sensor noise (``snr_db``), starting from
    rest ``lead_in`` metres before the recorded stretch (so it enters it in its own
    state), cropped to the recorded stretch and inverted from zero; the true vehicle
    is the declared one with properties multiplied by N(1, ``truck_sd``) factors
    (one draw per campaign), the inversion uses the declared one. ``bias`` [m s-2]
    is added to every accelerometer (the analysis never knows it); ``lead_ins``
    [m], one per pass, replace ``calibration.lead_in``. States in
    ``damaged_states`` cross the bridge with ``damage`` (scenario damage keys).

    Seeds: ``seed`` is spawned into road, truck, then one stream per pass (wander,
    noise).
    """
    from bdpd import scenario
    from bdpd.noise import add_channel_noise
    from bdpd.truck_errors import multiplier_dicts, sample_multipliers

    cal = m.calibration
    cache = scenario.ModelCache(max_size=len(plans) + 2) if cache is None else cache
    ss = (
        np.random.SeedSequence(seed)
        if not isinstance(seed, np.random.SeedSequence)
        else seed
    )
    road_ss, truck_ss, *pass_ss = ss.spawn(2 + len(plans))
    s0 = simulated_scenario(m, plans[0], lead_in=cal["lead_in"])
    longest = max(plans, key=lambda p: -p.start + p.end)
    s_road = copy.deepcopy(s0)
    lead = [cal["lead_in"]] * len(plans) if lead_ins is None else list(lead_ins)
    if len(lead) != len(plans):
        raise ValueError("lead_ins must give one lead-in per pass")
    s_road["road"]["approach"] = max(
        -p.start + li for p, li in zip(plans, lead, strict=True)
    )
    s_road["road"]["exit"] = max(0.0, longest.end - m.span) + RUN_OUT
    carpet, y_nominal = _carpet(s_road, cal["wander_sigma"], seed=road_ss)
    q = sample_multipliers(1, sd=cal["truck_sd"], seed=truck_ss)
    truth = m.vehicle.scaled(**multiplier_dicts(q)[0])
    out = []
    for i, (plan, pss) in enumerate(zip(plans, pass_ss, strict=True)):
        s = simulated_scenario(m, plan, lead_in=lead[i])
        damaged = plan.state in damaged_states
        if damaged:
            s = scenario.resolve({**s, "damage": {**s["damage"], **dict(damage or {})}})
        wander_ss, noise_ss = pss.spawn(2)
        wander = (
            cal["wander_sigma"] * np.random.default_rng(wander_ss).standard_normal()
        )
        s["measurement"]["snr_db"] = None
        if y_nominal is None:  # a plate: the wheel's place on the deck matters
            s["wander"]["baseline"] = float(wander)
            y = scenario.wheel_position(s, "baseline")
        else:
            y = float(np.clip(y_nominal + wander, carpet.y[0], carpet.y[-1]))
        res = cache.forward(s, damaged=damaged, y=y, carpet=carpet, vehicle=truth)
        keep = (res.x >= plan.start - 1e-9) & (res.x <= max(plan.end, m.span) + 1e-9)
        b = np.broadcast_to(np.asarray(bias, dtype=float), (len(plans), 2))[i]
        acc = (
            add_channel_noise(
                np.stack([res.body_acceleration[keep], res.axle_acceleration[keep]]),
                snr_db=cal["snr_db"],
                seed=noise_ss,
            )
            + b[:, None]
        )
        rec = Recording(
            path=f"simulated pass {i + 1}",
            time=res.time[keep] - res.time[keep][0],
            dt=plan.dt,
            sensors={"body_acceleration": acc[0], "axle_acceleration": acc[1]},
            position=res.x[keep],
            speed=None,
            kind="simulated",
        )
        out.append(_pass(f"sim{i + 1}", plan.state, rec, res.x[keep], m))
    return out


STRIP_SIGMAS = 6.0
"""Half-width of the simulated road strip in wander standard deviations."""


def _carpet(s: Mapping, wander_sigma: float, *, seed):
    """(road carpet, nominal wheel position y) of a simulated campaign.

    On a beam only the road under the wheel matters, and an isotropic random road is
    homogeneous across the lane: the carpet is drawn over a strip of +-
    :data:`STRIP_SIGMAS` wander sigmas (at least 0.1 m) around the wheel path, with
    the same joint law of its tracks as the full lane's, at a fraction of the cost
    (the carpet's per-frequency Cholesky factor grows with the cube of its tracks).
    A plate deck gets the whole lane and the scenario's wheel position (y None).
    """
    from bdpd import scenario
    from bdpd.road import iso8608_carpet

    if s["bridge"]["model"] == "plate":
        return scenario.scenario_carpet(s, seed=seed), None
    r = s["road"]
    half = max(0.1, STRIP_SIGMAS * wander_sigma)
    width = 2 * r["spacing"] * math.ceil(half / r["spacing"])
    carpet = iso8608_carpet(
        -r["approach"] - 1.0,
        scenario.bridge_length(s) + r["exit"] + 1.0,
        lane_width=width,
        road_class=r["class"],
        gd_n0=r["gd_n0"],
        spacing=r["spacing"],
        coherence=r["carpet"],
        seed=seed,
    )
    return carpet, 0.5 * width


@dataclass(frozen=True, eq=False)
class Calibration:
    """Simulated healthy campaigns and what they say about the observed one."""

    statistic: str
    false_alarm_rate: float
    simulated: np.ndarray  # (N, state) the statistic of each simulated campaign
    band: np.ndarray  # (2, state, x) pointwise alpha/2 and 1 - alpha/2 BDPD quantiles
    threshold: np.ndarray  # (state,) NaN for the reference
    p_value: np.ndarray  # (state,) NaN for the reference
    seed: int


def threshold_of(simulated: np.ndarray, alpha: float) -> float:
    """The m-th largest simulated value, m = floor(alpha (N + 1)).

    An observed statistic exceeds it exactly when its p-value ``(k + 1)/(N + 1)`` is
    at most alpha.
    """
    n = simulated.size
    mth = int(math.floor(alpha * (n + 1) + 1e-12))
    if mth < 1:
        raise ValueError(
            f"--calibrate {n} is too few simulated campaigns for false_alarm_rate "
            f"{alpha:g}: need at least {math.ceil(1 / alpha - 1)}"
        )
    return float(np.sort(simulated)[::-1][mth - 1])


def p_value(observed: float, simulated: np.ndarray) -> float:
    """(k + 1)/(N + 1), k the simulated values >= ``observed``."""
    return float((np.sum(simulated >= observed) + 1) / (simulated.size + 1))


def check_calibration(m: Manifest, n: int) -> int:
    """Refuse, before any work, a calibration that cannot be run; returns ``n``."""
    n = _checks.positive_int("--calibrate", n)
    if not isinstance(m.vehicle, QuarterCar):
        raise ValueError(
            "--calibrate supports the quarter car only (the simulated campaigns of a "
            "multi-axle vehicle are not implemented)"
        )
    threshold_of(np.zeros(n), m.calibration["false_alarm_rate"])
    return n


def calibrate(
    m: Manifest, result: CampaignResult, passes: list[Pass], n: int, *, log=None
) -> Calibration:
    """N simulated healthy campaigns like the observed one; thresholds and p-values.

    The simulated campaigns copy the observed passes' states, speeds, sampling and
    recorded extent (:func:`plan_of`) -- what the recordings show, never a truth --
    and draw the road, wander, noise and vehicle errors of the ``calibration``
    section (:func:`simulate_campaign`); seeds ``SeedSequence(calibration.seed)
    .spawn(n)``, one per campaign, so results do not depend on how they are run.
    """
    from bdpd import scenario

    n = check_calibration(m, n)
    cal = m.calibration
    alpha = cal["false_alarm_rate"]
    threshold_of(np.zeros(n), alpha)  # refuse too few campaigns before any work
    plans = plan_of(passes)
    cache = scenario.ModelCache(max_size=len(plans) + 2)
    stat = cal["statistic"]
    sims, curves = [], []
    for j, ss in enumerate(np.random.SeedSequence(cal["seed"]).spawn(n)):
        sim = analyse_passes(simulate_campaign(m, plans, seed=ss, cache=cache), m)
        sims.append(sim.indicators[stat])
        curves.append(sim.bdpd)
        if log is not None and (j + 1) % 20 == 0:
            log(f"calibration: {j + 1}/{n} simulated campaigns")
    sims, curves = np.array(sims), np.array(curves)
    thr = np.full(len(result.states), np.nan)
    pv = np.full(len(result.states), np.nan)
    for j in range(1, len(result.states)):
        thr[j] = threshold_of(sims[:, j], alpha)
        pv[j] = p_value(float(result.indicators[stat][j]), sims[:, j])
    band = np.quantile(curves, [alpha / 2, 1 - alpha / 2], axis=0)
    return Calibration(stat, alpha, sims, band, thr, pv, cal["seed"])


# -- output ----------------------------------------------------------------------


def campaign_dataset(
    m: Manifest, result: CampaignResult, calibration: Calibration | None = None
):
    """``campaign.nc``: CF attributes, the manifest and file checksums as provenance."""
    import json

    import xarray as xr

    from bdpd import __version__

    multi = len(result.contacts) > 1
    cdim = ("axle",) if multi else ()

    def sq(a):
        return a if multi else a[..., 0]

    def cf(units, long_name, **extra):
        return {"units": units, "long_name": long_name, **extra}

    dv = {
        "apparent_profile": (
            ("pass", "x_road", *cdim),
            sq(result.apparent_profile),
            cf("m", "apparent profile of each pass after drift removal (paper Eq. 9)"),
        ),
        "drift": (
            ("pass", "x_road", *cdim),
            sq(result.drift),
            cf("m", "what the drift removal took out of each pass's apparent profile"),
        ),
        "mean_apparent_profile": (
            ("state", "x_road", *cdim),
            sq(result.mean_apparent_profile),
            cf("m", "mean apparent profile of the passes of each state"),
        ),
        "bdpd": (
            ("state", "x"),
            result.bdpd,
            cf(
                "m",
                "BDPD: mean AP of the state minus mean AP of the reference state"
                + (" (averaged over the axles)" if multi else ""),
            ),
        ),
    }
    if multi:
        dv["bdpd_axle"] = (
            ("state", "axle", "x"),
            result.bdpd_contact,
            cf("m", "BDPD of each axle's apparent profile"),
        )
    for name in INDICATORS:
        extra = {"allow_missing": 1} if name == "bdpd_at_damage" else {}
        dv[name] = (
            ("state",),
            result.indicators[name],
            cf("m", name.replace("_", " "), **extra),
        )
    attrs = {
        "title": f"bdpd campaign {m.name}",
        "Conventions": "CF-1.10",
        "source": f"bdpd {__version__}",
        "bdpd_version": __version__,
        "references": "Elhattab, Uddin & OBrien (2016), J. Civil Struct. Health Monit. 6:839-850, doi:10.1007/s13349-016-0203-6",
        "sign_convention": "all vertical quantities positive up",
        "campaign": m.name,
        "span": m.span,
        "reference_state": m.reference,
        "manifest": json.dumps(m.raw, default=str, sort_keys=True),
        "manifest_sha256": sha256(m.path) if m.path else "",
        "vehicle_sha256": sha256(m.vehicle_file) if m.vehicle_file else "",
        "pass_files_sha256": json.dumps(
            {p.file.name: sha256(p.file) for p in m.passes}
        ),
        "truth": "none: the analysis sees only the recorded signals and the declared models",
    }
    if m.alignment["method"] != "none":
        regs = result.registrations
        ref = "; NaN: the reference pass"
        for name, units, text in (
            ("shift", "m", "registration shift: x_declared = shift + scale * x_ref"),
            ("scale", "1", "registration scale: x_declared = shift + scale * x_ref"),
            (
                "registration_correlation",
                "1",
                "peak correlation of the pass's and the reference's AP slopes off "
                "the span" + ref,
            ),
            (
                "registration_sharpness",
                "1",
                "1 - second peak / peak of the registration's cross-correlation" + ref,
            ),
            (
                "registration_significance",
                "1",
                "robust z-score of the cross-correlation's peak against its other "
                "lags" + ref,
            ),
            ("registration_overlap", "m", "road compared by the registration" + ref),
        ):
            field_ = name.removeprefix("registration_")
            values = np.array([getattr(r, field_) for r in regs], dtype=float)
            quality = name.startswith("registration_")
            if quality:
                values[result.pass_states.index(m.reference)] = np.nan
            dv[name] = (
                ("pass",),
                values,
                cf(units, text, **({"allow_missing": 1} if quality else {})),
            )
        dv["declared_apparent_profile"] = (
            ("pass", "x_road"),
            result.declared_profile,
            cf(
                "m",
                "first contact's apparent profile at the declared positions, before "
                "alignment and drift removal (NaN: not recorded)",
                allow_missing=1,
            ),
        )
        attrs["alignment"] = json.dumps(m.alignment, sort_keys=True)
    if calibration is not None:
        c = calibration
        dv["threshold"] = (
            ("state",),
            c.threshold,
            cf(
                "m",
                f"{c.statistic} threshold at false-alarm rate {c.false_alarm_rate:g} (NaN: reference)",
                allow_missing=1,
            ),
        )
        dv["p_value"] = (
            ("state",),
            c.p_value,
            cf(
                "1",
                "p-value (k + 1)/(N + 1) against simulated healthy campaigns (NaN: reference)",
                allow_missing=1,
            ),
        )
        dv["healthy_statistic"] = (
            ("calibration", "state"),
            c.simulated,
            cf(
                "m",
                f"{c.statistic} of each simulated healthy campaign",
                allow_missing=1,
            ),
        )
        dv["healthy_band"] = (
            ("bound", "state", "x"),
            c.band,
            cf("m", "pointwise quantiles of the simulated healthy campaigns' BDPD"),
        )
        attrs.update(
            calibration_statistic=c.statistic,
            false_alarm_rate=c.false_alarm_rate,
            calibration_campaigns=int(c.simulated.shape[0]),
            calibration_seed=int(c.seed),
        )
    coords = {
        "x": ("x", result.x, cf("m", "position on the span from the bridge start")),
        "x_road": (
            "x_road",
            result.x_road,
            cf(
                "m", "position along the road from the bridge start (approach negative)"
            ),
        ),
        "pass": (
            "pass",
            np.array(result.passes, dtype=str),
            {"long_name": "pass file"},
        ),
        "pass_state": (
            "pass",
            np.array(result.pass_states, dtype=str),
            {"long_name": "state of each pass"},
        ),
        "state": (
            "state",
            np.array(result.states, dtype=str),
            {"long_name": "state label (the reference first)"},
        ),
    }
    if multi:
        coords["axle"] = (
            "axle",
            np.array(result.contacts, dtype=str),
            {"long_name": "apparent profile contact"},
        )
    if calibration is not None:
        a = calibration.false_alarm_rate
        coords["bound"] = (
            "bound",
            np.array([a / 2, 1 - a / 2]),
            {"long_name": "quantile"},
        )
    return xr.Dataset(dv, coords=coords, attrs=attrs)


def summary(
    m: Manifest, result: CampaignResult, calibration: Calibration | None = None
) -> dict:
    """The JSON summary ``bdpd campaign`` prints."""
    states = {}
    for j, s in enumerate(result.states):
        d = {
            k: (None if not np.isfinite(v[j]) else float(v[j]))
            for k, v in result.indicators.items()
        }
        d["passes"] = int(sum(ps == s for ps in result.pass_states))
        if calibration is not None and j > 0:
            d["threshold"] = float(calibration.threshold[j])
            d["p_value"] = float(calibration.p_value[j])
        states[s] = d
    return {"campaign": m.name, "reference": m.reference, "states": states}
