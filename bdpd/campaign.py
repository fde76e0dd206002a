"""A measurement campaign: recorded passes in, apparent profiles and BDPD out.

For a validated manifest (:mod:`bdpd.manifest`), :func:`analyse`

1. reads every pass (:func:`bdpd.recording.read_recording`) and inverts it from zero
   initial conditions (Eqs. 8-9; the vehicle's state at the start of a recording is
   unknown);
2. aligns the passes (``alignment``, :func:`align`): ``method: none`` takes the
   declared positions as they are; ``approach`` registers every pass onto the
   reference pass by its AP off the span (:mod:`bdpd.registration`, issue 18);
3. removes each pass's drift against the reference pass on the approach
   (:mod:`bdpd.drift`; ``processing``; :func:`drift_correct`);
4. interpolates the APs onto the common road grid ``x_road`` (the recorded approach
   and the span; cubic spline, :func:`bdpd.difference.on_grid`), averages them per
   state, and takes the BDPD of each state's mean AP against the reference state's
   on the span grid ``x`` (paper §5), with its indicators.

:mod:`bdpd.healthy_campaigns` calibrates the decision (p-values) on simulated
healthy campaigns run through the same analysis; :func:`campaign_dataset` writes
``campaign.nc``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bdpd.difference import INDICATORS, common_grid, indicators, on_grid
from bdpd.drift import approach_mask, remove_drift
from bdpd.manifest import (  # noqa: F401 (the campaign API in one place)
    KEYS,
    Manifest,
    PassEntry,
    input_files,
    load_manifest,
    manifest_from_dict,
)
from bdpd.recording import (
    RecordedProfile,
    Recording,
    check_covers,
    invert,
    positions,
    read_recording,
    sha256,
)
from bdpd.registration import Registration, register

if TYPE_CHECKING:
    from bdpd.healthy_campaigns import Calibration

SPACING = 0.025
"""Spacing of the grids ``x`` and ``x_road`` [m] (as :func:`bdpd.difference.common_grid`)."""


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
        skip_s = alignment["skip_s"]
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
        new = dataclasses.replace(prof, x=u + prof.offsets[0])
        out.append(dataclasses.replace(p, profile=new))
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
    passes, registrations = align(passes, m.alignment, ref_index=ref_index, span=m.span)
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


# -- output ----------------------------------------------------------------------


def _alignment_variables(dv: dict, attrs: dict, m: Manifest, result, cf) -> None:
    """``shift(pass)``, ``scale(pass)``, the registration's quality (NaN for the
    reference pass) and the declared APs, into the data variables ``dv``."""
    import json

    regs = result.registrations
    ref = "; NaN: the reference pass"
    for name, units, text in (
        ("shift", "m", "registration shift: x_declared = shift + scale * x_ref"),
        ("scale", "1", "registration scale: x_declared = shift + scale * x_ref"),
        (
            "registration_correlation",
            "1",
            "peak correlation of the pass's and the reference's AP slopes off the "
            "span" + ref,
        ),
        (
            "registration_sharpness",
            "1",
            "1 - second peak / peak of the registration's cross-correlation" + ref,
        ),
        (
            "registration_significance",
            "1",
            "robust z-score of the cross-correlation's peak against its other lags"
            + ref,
        ),
        ("registration_overlap", "m", "road compared by the registration" + ref),
    ):
        values = np.array(
            [getattr(r, name.removeprefix("registration_")) for r in regs], dtype=float
        )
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
        _alignment_variables(dv, attrs, m, result, cf)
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
