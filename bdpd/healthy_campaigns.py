"""Simulated healthy campaigns: thresholds and p-values of a measured campaign.

:func:`calibrate` simulates N healthy-vs-healthy campaigns with the declared bridge
and vehicle, the same passes (numbers per state, speeds, sampling, recorded
stretch) and the uncertainty of the manifest's ``calibration`` section (random
ISO 8608 road, transverse wander, sensor noise, vehicle-property errors, each
pass entering the recorded stretch in its own steady state), runs them through the
same analysis (:func:`bdpd.campaign.analyse_passes`), and gives each state a p-value
``(k + 1)/(N + 1)``, k the simulated campaigns whose statistic is at least the
observed one; the threshold at the false-alarm rate alpha is the ``m``-th largest
simulated value, ``m = floor(alpha (N + 1))``, so that ``p <= alpha`` exactly when
the statistic exceeds it. :func:`simulate_campaign` also writes the example
campaign (``examples/make_example_campaign.py``).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from bdpd import _checks
from bdpd.campaign import CampaignResult, Pass, _pass, analyse_passes
from bdpd.manifest import Manifest
from bdpd.recording import Recording
from bdpd.vehicle import PROPERTY_NAMES, QuarterCar

RUN_OUT = 0.5
"""Road simulated beyond a recorded pass's last position [m] (so that it is reached)."""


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


SETTLING = 5.0
"""Time constants of the vehicle's slowest mode in the automatic lead-in."""


def settling_time(vehicle) -> float:
    """Time constant [s] of the slowest free mode of the vehicle on rigid ground.

    ``1 / min |Re(lambda)|`` over the eigenvalues of ``M u'' + (C + T' ct T) u' +
    (K + T' kt T) u = 0`` (the tyres on the ground). The paper's quarter car: the body
    bounce, 0.71 Hz, damping ratio ~0.05, tau ~ 4.5 s.
    """
    from bdpd.vehicle import as_linear

    lin = as_linear(vehicle)
    t = lin.tyre_map
    k = lin.stiffness + t.T @ np.diag(lin.tyre_stiffness) @ t
    c = lin.damping + t.T @ np.diag(lin.tyre_damping) @ t
    n = lin.dofs
    minv = np.linalg.inv(lin.mass)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    return float(1.0 / np.min(np.abs(np.linalg.eigvals(a).real)))


def settling_distance(vehicle, speed: float) -> float:
    """Lead-in [m] after which a vehicle started from rest has forgotten it:
    :data:`SETTLING` time constants (:func:`settling_time`) at ``speed`` [m s-1].

    A truck arriving at a bridge has been driving for a long time: its state at the
    start of a recording is its steady response to the road, which a simulation
    started from rest reaches after this distance.
    """
    return SETTLING * settling_time(vehicle) * float(speed)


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
    rest ``lead_in`` metres before the recorded stretch (default
    :func:`settling_distance`: it enters the recorded stretch in its own steady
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
    s0 = simulated_scenario(m, plans[0], lead_in=0.0)
    s_road = copy.deepcopy(s0)
    if lead_ins is not None:
        lead = list(lead_ins)
    elif cal["lead_in"] is not None:
        lead = [cal["lead_in"]] * len(plans)
    else:
        lead = [settling_distance(m.vehicle, p.speed) for p in plans]
    if len(lead) != len(plans):
        raise ValueError("lead_ins must give one lead-in per pass")
    s_road["road"]["approach"] = max(
        -p.start + li for p, li in zip(plans, lead, strict=True)
    )
    # the road reaches the furthest record end (not the longest record's: with
    # declared starts metres apart the longest record need not end furthest along)
    s_road["road"]["exit"] = max(0.0, max(p.end for p in plans) - m.span) + RUN_OUT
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


def _registration_hint(wander_sigma: float) -> str:
    """Why a simulated campaign's registration fails: a limit, not a fault."""
    if wander_sigma == 0:
        return ""
    return (
        f". Its passes wander N(0, calibration.wander_sigma = {wander_sigma:g} m) "
        f"across the lane, so two of them are typically {math.sqrt(2) * wander_sigma:.2g} m "
        "apart; on the simulated (isotropic) road carpet wheel paths more than "
        "~0.3-0.4 m apart no longer register with confidence (their short "
        "wavelengths differ: a limit of registering on the road, not a fault of the "
        "campaign; docs/registration.md). The recorded passes did register, so their "
        "wheel paths are closer than that: give calibration.wander_sigma their "
        "wander, or use alignment.method none"
    )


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
        simulated = simulate_campaign(m, plans, seed=ss, cache=cache)
        try:
            sim = analyse_passes(simulated, m)
        except ValueError as err:
            if m.alignment["method"] == "none":
                raise
            raise ValueError(
                f"calibration: simulated healthy campaign {j + 1} of {n}: {err}"
                + _registration_hint(cal["wander_sigma"])
            ) from None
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
