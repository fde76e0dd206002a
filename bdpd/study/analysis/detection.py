"""Detection statistics of a detection study: detectors, thresholds, POD, localisation.

Every campaign of a detection study has one role (:data:`~bdpd.study.spec.CAMPAIGN_SETS`):
three independent sets of healthy-versus-healthy campaigns (crack depth 0) and the
damaged campaigns. Per number of passes,

1. the ``fit`` set trains the blind detectors (healthy mean and covariance, the scan's
   per-position mean and spread: :func:`bdpd.detection.fit_healthy`);
2. the ``threshold`` set gives each detector's alarm threshold, its
   ``1 - false_alarm_rate`` quantile;
3. the ``false_alarm`` set, used for nothing else, measures the achieved false-alarm
   rate (with its Clopper–Pearson interval);
4. the damaged (``pod``) campaigns give the probability of detection (POD) per depth,
   and for ``scan`` the errors of the estimated crack position and depth.

Bootstrap resampling of the threshold and damaged sets gives confidence intervals of
POD, of the minimum detectable depth (POD = target) and of the passes needed. The
campaigns themselves are simulated by :mod:`bdpd.detection` (the paper's open
question of §7.4).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.stats
import xarray as xr

from bdpd import __version__, _checks, detection
from bdpd.scenario import ModelCache, resolve
from bdpd.study.cf import cf
from bdpd.study.gather import check_finite
from bdpd.study.parse import as_study, study_scenario
from bdpd.study.seeds import Stream, stream_seed
from bdpd.study.spec import CAMPAIGN_SETS, DetectionStudy, StudyLike

BOOTSTRAP_QUANTILES = (0.05, 0.95)
"""Quantiles of the bootstrap distributions reported as CI bounds."""
INTERVAL = 0.90
"""Central probability of the reported intervals (bootstrap, binomial, errors)."""
SIZING_DEPTHS = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
"""Crack depths of the nominal amplitude-vs-depth curves that size a crack (scan)."""


def threshold(healthy: np.ndarray, *, false_alarm_rate: float = 0.05) -> float:
    """Alarm threshold: the ``1 - false_alarm_rate`` quantile of healthy indices.

    An alarm is raised when an index is strictly greater than the threshold, so a
    healthy set of identical values (no uncertainty) never alarms.
    """
    far = _checks.in_range("false_alarm_rate", false_alarm_rate, 0.0, 1.0)
    h = _checks.finite_array("healthy indices", healthy)
    return float(np.quantile(h, 1.0 - far, method="higher"))


def probability_of_detection(damaged: np.ndarray, thr: float) -> float:
    """Fraction of ``damaged`` indices strictly above the threshold ``thr``."""
    d = _checks.finite_array("damaged indices", damaged)
    return float(np.mean(d > thr))


def roc_curve(
    healthy: np.ndarray, damaged: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empirical ROC: false-alarm rate and POD for every distinct threshold.

    Returns
    -------
    far, pod, thresholds : ndarray
        Ascending in ``far``; the alarm rule is ``index > threshold``. The curve runs
        from (0, POD at the largest healthy index) to (1, 1).
    """
    h = np.sort(_checks.finite_array("healthy indices", healthy))
    d = np.sort(_checks.finite_array("damaged indices", damaged))
    thr = np.unique(np.concatenate([h, d]))[::-1]
    thr = np.concatenate([[np.inf], thr, [-np.inf]])
    far = 1.0 - np.searchsorted(h, thr, side="right") / h.size
    pod = 1.0 - np.searchsorted(d, thr, side="right") / d.size
    return far, pod, thr


def pod_at_far(healthy: np.ndarray, damaged: np.ndarray, far: np.ndarray) -> np.ndarray:
    """POD at given false-alarm rates (threshold = healthy quantile, ``index > thr``)."""
    h = np.sort(np.asarray(healthy, dtype=float))
    d = np.asarray(damaged, dtype=float)
    out = []
    for f in np.atleast_1d(far):
        thr = np.quantile(h, 1.0 - f, method="higher") if f > 0 else np.inf
        out.append(np.mean(d > thr))
    return np.array(out)


def min_detectable(
    depths: np.ndarray, pod: np.ndarray, *, target: float = 0.9
) -> float:
    """Smallest depth at which POD reaches ``target``, linear between levels (NaN if never).

    ``pod`` is taken as it is; where it is not monotonic, the first crossing counts.
    """
    depths = np.asarray(depths, dtype=float)
    pod = np.asarray(pod, dtype=float)
    above = np.flatnonzero(pod >= target)
    if above.size == 0:
        return float("nan")
    i = int(above[0])
    if i == 0:
        return float(depths[0])
    d0, d1, p0, p1 = depths[i - 1], depths[i], pod[i - 1], pod[i]
    return float(d0 + (target - p0) / (p1 - p0) * (d1 - d0))


def gaussian_roc_pod(far: np.ndarray, separation: float) -> np.ndarray:
    """Closed-form POD of two unit-variance Gaussians ``separation`` apart (d')."""
    return scipy.stats.norm.sf(scipy.stats.norm.isf(np.asarray(far)) - separation)


def binomial_interval(
    k: int, n: int, *, level: float = INTERVAL
) -> tuple[float, float]:
    """Clopper–Pearson interval of a rate from ``k`` events in ``n`` trials."""
    a = (1 - level) / 2
    low = 0.0 if k == 0 else float(scipy.stats.beta.ppf(a, k, n - k + 1))
    high = 1.0 if k == n else float(scipy.stats.beta.ppf(1 - a, k + 1, n - k))
    return low, high


def detector_values(
    curves: np.ndarray,
    fit: np.ndarray,
    bank: detection.TemplateBank,
    detectors: tuple[str, ...],
    *,
    peak: np.ndarray | None = None,
    oracle: np.ndarray | None = None,
) -> tuple[dict[str, np.ndarray], detection.ScanResult | None]:
    """Detector statistics of campaigns' BDPDs ``curves`` (n, G), fitted on ``fit``.

    ``fit`` are the BDPDs of the healthy fitting set; ``oracle`` the oracle's
    signature per campaign (n, G), needed for ``oracle_matched``; ``peak`` the
    campaigns' max |BDPD| if already known.
    """
    healthy = detection.fit_healthy(fit, bank)
    out: dict[str, np.ndarray] = {}
    found = None
    for name in detectors:
        if name == "bdpd_peak":
            out[name] = detection.bdpd_peak(curves) if peak is None else peak
        elif name == "scan":
            found = detection.scan(curves, bank, healthy)
            out[name] = found.statistic
        elif name == "mahalanobis":
            out[name] = detection.mahalanobis(curves, healthy)
        elif name == "oracle_matched":
            if oracle is None:
                raise ValueError("oracle_matched needs the true signatures")
            out[name] = np.einsum("ng,ng->n", curves, oracle) / np.einsum(
                "ng,ng->n", oracle, oracle
            )
        else:
            raise ValueError(
                f"unknown detector {name!r}; allowed: {', '.join(detection.DETECTORS)}"
            )
    return out, found


def detection_statistics(
    values: Mapping[str, np.ndarray],
    depth: np.ndarray,
    passes: np.ndarray,
    sets: np.ndarray,
    *,
    roads: np.ndarray | None = None,
    false_alarm_rate: float = 0.05,
    pod_target: float = 0.9,
    bootstrap: int = 200,
    seed: np.random.SeedSequence | int = 1,
    far_grid: np.ndarray | None = None,
) -> dict:
    """Thresholds, held-out false-alarm rates, POD per depth and passes, ROC, CIs.

    Parameters
    ----------
    values : mapping
        Detector name -> statistic per campaign.
    depth, passes, sets : ndarray
        Crack depth (0 = healthy), passes per state and role (``fit``, ``threshold``,
        ``false_alarm``, ``pod``) of each campaign. Thresholds come from the
        ``threshold`` set only, false-alarm rates from ``false_alarm`` only, POD
        from ``pod`` only.
    roads : ndarray, optional
        Road carpet of each campaign: POD is also given per road (the threshold
        pooled over roads).

    Returns
    -------
    dict of arrays (see :func:`detection_dataset` for the layout).
    """
    depth, passes, sets = (np.asarray(a) for a in (depth, passes, sets))
    if not np.any((depth == 0) & (sets == "threshold")):
        raise ValueError(
            "a detection study needs depth 0 (healthy vs healthy) threshold campaigns"
        )
    if np.any((depth == 0) != (sets != "pod")):
        raise ValueError("healthy campaigns (depth 0) must not be in the pod set")
    depths = np.unique(depth[sets == "pod"])
    ns = np.unique(passes)
    road_ids = np.unique(roads) if roads is not None else np.zeros(1, dtype=int)
    roads = np.zeros(depth.size, dtype=int) if roads is None else np.asarray(roads)
    far_grid = np.linspace(0, 1, 101) if far_grid is None else far_grid
    rng = np.random.default_rng(seed)
    names = list(values)
    shape = (len(names), ns.size, depths.size)
    nan = np.nan
    out = {
        "pod": np.full(shape, nan),
        "pod_low": np.full(shape, nan),
        "pod_high": np.full(shape, nan),
        "pod_road": np.full((*shape, road_ids.size), nan),
        "false_alarm": np.full(shape[:2], nan),
        "false_alarm_low": np.full(shape[:2], nan),
        "false_alarm_high": np.full(shape[:2], nan),
        "threshold": np.full(shape[:2], nan),
        "roc": np.full((*shape, far_grid.size), nan),
        "min_detectable": np.full(shape[:2], nan),
        "min_detectable_low": np.full(shape[:2], nan),
        "min_detectable_high": np.full(shape[:2], nan),
        "count": np.zeros(shape, dtype=int),
        "healthy_count": np.zeros((ns.size, 3), dtype=int),
    }
    for a, name in enumerate(names):
        v = np.asarray(values[name], dtype=float)
        for b, n in enumerate(ns):
            cell = passes == n
            calib = v[cell & (sets == "threshold")]
            held = v[cell & (sets == "false_alarm")]
            for c, role in enumerate(("fit", "threshold", "false_alarm")):
                out["healthy_count"][b, c] = int(np.sum(cell & (sets == role)))
            thr = threshold(calib, false_alarm_rate=false_alarm_rate)
            out["threshold"][a, b] = thr
            if held.size:
                k = int(np.sum(held > thr))
                out["false_alarm"][a, b] = k / held.size
                lo, hi = binomial_interval(k, held.size)
                out["false_alarm_low"][a, b], out["false_alarm_high"][a, b] = lo, hi
            groups = [v[cell & (sets == "pod") & (depth == d)] for d in depths]
            for c, g in enumerate(groups):
                out["count"][a, b, c] = g.size
                if g.size == 0:
                    continue
                out["pod"][a, b, c] = probability_of_detection(g, thr)
                out["roc"][a, b, c] = pod_at_far(calib, g, far_grid)
                for r, road in enumerate(road_ids):
                    gr = v[cell & (sets == "pod") & (depth == depths[c])]
                    gr = gr[
                        roads[cell & (sets == "pod") & (depth == depths[c])] == road
                    ]
                    if gr.size:
                        out["pod_road"][a, b, c, r] = np.mean(gr > thr)
            boot = np.full((bootstrap, depths.size), nan)
            for i in range(bootstrap):
                cb = calib[rng.integers(0, calib.size, calib.size)]
                tb = np.quantile(cb, 1 - false_alarm_rate, method="higher")
                for c, g in enumerate(groups):
                    if g.size:
                        boot[i, c] = np.mean(g[rng.integers(0, g.size, g.size)] > tb)
            out["pod_low"][a, b], out["pod_high"][a, b] = np.quantile(
                boot, BOOTSTRAP_QUANTILES, axis=0
            )
            out["min_detectable"][a, b] = min_detectable(
                depths, out["pod"][a, b], target=pod_target
            )
            mdd = np.array(
                [min_detectable(depths, bb, target=pod_target) for bb in boot]
            )
            finite = mdd[np.isfinite(mdd)]
            if finite.size > 0.9 * bootstrap:
                # a resample that never reaches the target counts as infinitely deep
                lo, hi = np.quantile(
                    np.where(np.isfinite(mdd), mdd, np.inf),
                    BOOTSTRAP_QUANTILES,
                    method="inverted_cdf",
                )
                out["min_detectable_low"][a, b] = lo
                out["min_detectable_high"][a, b] = hi if np.isfinite(hi) else np.nan
    out.update(
        {
            "detector": names,
            "passes": ns,
            "depth": depths,
            "road": road_ids,
            "far_grid": far_grid,
        }
    )
    return out


def localisation_errors(
    found: Mapping[str, np.ndarray],
    depth: np.ndarray,
    passes: np.ndarray,
    sets: np.ndarray,
) -> dict:
    """Errors of the scan's estimates on the damaged campaigns, per passes and depth.

    ``found`` holds per campaign ``position`` and ``true_position`` (fractions of the
    span) and ``depth`` (estimated); returns the median and the central
    :data:`INTERVAL` of |x_hat - x_c| / L and of depth_hat - depth.
    """
    pod = np.asarray(sets) == "pod"
    depths = np.unique(depth[pod])
    ns = np.unique(passes)
    q = ((1 - INTERVAL) / 2, 0.5, (1 + INTERVAL) / 2)
    pos = np.full((ns.size, depths.size, 3), np.nan)
    dep = np.full((ns.size, depths.size, 3), np.nan)
    pos_err = np.abs(found["position"] - found["true_position"])
    dep_err = found["depth"] - depth
    for b, n in enumerate(ns):
        for c, d in enumerate(depths):
            m = pod & (passes == n) & (depth == d)
            if m.any():
                pos[b, c] = np.quantile(pos_err[m], q)
                dep[b, c] = np.quantile(dep_err[m], q)
    return {"position": pos, "depth": dep}


def passes_needed(stats: Mapping, *, pod_target: float = 0.9) -> np.ndarray:
    """Smallest number of passes reaching ``pod_target`` per detector and depth (0 if
    none)."""
    pod = stats["pod"]  # (detector, passes, depth)
    ns = np.asarray(stats["passes"])
    out = np.zeros((pod.shape[0], pod.shape[2]), dtype=int)
    for a in range(pod.shape[0]):
        for c in range(pod.shape[2]):
            ok = np.flatnonzero(pod[a, :, c] >= pod_target)
            out[a, c] = int(ns[ok[0]]) if ok.size else 0
    return out


def campaign_statistics(
    samples: xr.Dataset, spec: DetectionStudy, scenario: Mapping
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray], dict]:
    """Detector statistics of every campaign of a study, and the scan's estimates.

    Per number of passes the detectors are fitted on that number's ``fit`` set.
    ``scenario`` is the study's resolved base scenario: its bridge is the *nominal*
    model of the template bank; the oracle's signatures use the true bridge (the
    nominal one times the multipliers' means) at each campaign's true crack.
    Returns (statistics, scan estimates, the bank's description).
    """
    curves = samples["bdpd"].values
    passes = samples["passes"].values
    sets = campaign_sets(samples)
    crack = samples["crack_at"].values
    cache = ModelCache(max_size=4)
    bank = detection.template_bank(
        scenario,
        spec.scan.grid(),
        depth=spec.signature_depth,
        sizing_depths=SIZING_DEPTHS if "scan" in spec.detectors else (),
        cache=cache,
    )
    oracle = None
    if "oracle_matched" in spec.detectors:
        truth = true_mean_scenario(scenario, spec)
        positions = np.unique(crack)
        sig = detection.template_bank(
            truth, positions, depth=spec.signature_depth, cache=cache
        ).templates
        oracle = sig[np.searchsorted(positions, crack)]
    n = curves.shape[0]
    stats = {d: np.full(n, np.nan) for d in spec.detectors}
    found = {k: np.full(n, np.nan) for k in ("position", "depth", "amplitude")}
    for m in np.unique(passes):
        cell = passes == m
        fit = curves[cell & (sets == "fit")]
        vals, res = detector_values(
            curves[cell],
            fit,
            bank,
            spec.detectors,
            peak=samples["bdpd_peak"].values[cell],
            oracle=None if oracle is None else oracle[cell],
        )
        for d, v in vals.items():
            stats[d][cell] = v
        if res is not None:
            found["position"][cell] = res.position
            found["depth"][cell] = res.depth
            found["amplitude"][cell] = res.amplitude
    found["true_position"] = crack
    info = {
        "scan_positions": bank.positions,
        "scan_template_depth": bank.depth,
    }
    return stats, found, info


def campaign_sets(samples: xr.Dataset) -> np.ndarray:
    """Role names of the campaigns (the design's ``set`` codes)."""
    return np.asarray(CAMPAIGN_SETS)[samples["set"].values.astype(int)]


def true_mean_scenario(scenario: Mapping, spec: DetectionStudy) -> dict:
    """The scenario with the true bridge's mean stiffness and mass (oracle only)."""
    s = {k: dict(v) for k, v in scenario.items()}
    unc = spec.uncertainty
    if unc.bridge_stiffness is not None:
        s["bridge"]["youngs_modulus"] *= unc.bridge_stiffness.mean
    if unc.bridge_mass is not None:
        s["bridge"]["density"] *= unc.bridge_mass.mean
    return s


def detection_dataset(
    samples: xr.Dataset,
    study: StudyLike,
    *,
    seed: int,
    defaults: Mapping | None = None,
) -> xr.Dataset:
    """Detectors, thresholds, POD, false alarms and localisation of a detection study.

    ``defaults`` are the config's scenario defaults (the nominal model is the study's
    base scenario). The bootstrap is seeded by the study's
    :attr:`~bdpd.study.seeds.Stream.BOOTSTRAP` stream of the root ``seed``.
    """
    name = samples.attrs.get("study", "")
    spec = as_study(study, name=name)
    if not isinstance(spec, DetectionStudy):
        raise ValueError(
            f"studies.{name}: detection statistics need a detection design"
        )
    check_finite(samples, ["bdpd_peak", "crack_at"])
    scenario = resolve(study_scenario(defaults or {}, spec))
    values, found, info = campaign_statistics(samples, spec, scenario)
    boot_seed = stream_seed(seed, name, Stream.BOOTSTRAP)
    depth = samples["damage.depth"].values
    passes = samples["passes"].values
    sets = campaign_sets(samples)
    st = detection_statistics(
        values,
        depth,
        passes,
        sets,
        roads=samples["road"].values,
        false_alarm_rate=spec.false_alarm_rate,
        pod_target=spec.pod_target,
        bootstrap=spec.bootstrap,
        seed=boot_seed,
    )
    dims3 = ("detector", "passes", "depth")
    dims2 = ("detector", "passes")
    pct = "bootstrap 5 % / 95 % quantile of"
    far_t = spec.false_alarm_rate
    pod_long = f"probability of detection at the threshold for false-alarm rate {far_t}"
    mdd_long = f"smallest crack depth with POD >= {spec.pod_target}"
    ci = f"Clopper-Pearson {100 * INTERVAL:.0f} % interval of"
    variables = {
        "pod": (dims3, "pod", cf(pod_long, "1")),
        "pod_low": (dims3, "pod_low", cf(f"{pct} POD (low)", "1")),
        "pod_high": (dims3, "pod_high", cf(f"{pct} POD (high)", "1")),
        "pod_road": (
            (*dims3, "road"),
            "pod_road",
            cf(
                "POD on each road carpet (thresholds pooled over roads)",
                "1",
                allow_missing=True,
            ),
        ),
        "false_alarm_rate": (
            dims2,
            "false_alarm",
            cf("false-alarm rate achieved on the held-out healthy set", "1"),
        ),
        "false_alarm_rate_low": (
            dims2,
            "false_alarm_low",
            cf(f"{ci} the held-out false-alarm rate (low)", "1"),
        ),
        "false_alarm_rate_high": (
            dims2,
            "false_alarm_high",
            cf(f"{ci} the held-out false-alarm rate (high)", "1"),
        ),
        "threshold": (
            dims2,
            "threshold",
            cf("alarm threshold (statistic > threshold), from the threshold set"),
        ),
        "roc": (
            (*dims3, "far"),
            "roc",
            cf(
                "POD at the false-alarm rates of coordinate far (ROC; thresholds "
                "from the threshold set)",
                "1",
            ),
        ),
        "min_detectable_depth": (
            dims2,
            "min_detectable",
            cf(mdd_long, "1", allow_missing=True),
        ),
        "min_detectable_depth_low": (
            dims2,
            "min_detectable_low",
            cf(f"{pct} the minimum detectable depth (low)", "1", allow_missing=True),
        ),
        "min_detectable_depth_high": (
            dims2,
            "min_detectable_high",
            cf(f"{pct} the minimum detectable depth (high)", "1", allow_missing=True),
        ),
        "count": (dims3, "count", cf("damaged campaigns (pod set)")),
    }
    data = {k: (dims, st[key], attrs) for k, (dims, key, attrs) in variables.items()}
    data["healthy_count"] = (
        ("passes", "healthy_set"),
        st["healthy_count"],
        cf("healthy campaigns of each set"),
    )
    data["passes_needed"] = (
        ("detector", "depth"),
        passes_needed(st, pod_target=spec.pod_target),
        cf(
            f"fewest passes per state with POD >= {spec.pod_target} "
            "(0: none of those tried)"
        ),
    )
    data["oracle"] = (
        "detector",
        np.array([int(d in detection.ORACLE_DETECTORS) for d in st["detector"]]),
        cf("1: the detector uses the simulation's truth (an ORACLE, not a method)"),
    )
    coords = {
        "detector": st["detector"],
        "passes": (
            "passes",
            st["passes"],
            cf("passes per state (baseline and monitoring)"),
        ),
        "depth": ("depth", st["depth"], cf("crack depth fraction", "1")),
        "far": ("far", st["far_grid"], cf("false-alarm rate", "1")),
        "road": ("road", st["road"], cf("road carpet")),
        "healthy_set": ["fit", "threshold", "false_alarm"],
        "quantile": (
            "quantile",
            [(1 - INTERVAL) / 2, 0.5, (1 + INTERVAL) / 2],
            cf("quantile of the errors over the damaged campaigns", "1"),
        ),
    }
    if "scan" in spec.detectors:
        err = localisation_errors(found, depth, passes, sets)
        data["position_error"] = (
            ("passes", "depth", "quantile"),
            err["position"],
            cf("scan: |estimated - TRUE crack position| / L, quantiles", "1"),
        )
        data["depth_error"] = (
            ("passes", "depth", "quantile"),
            err["depth"],
            cf("scan: estimated - TRUE crack depth (fraction of H), quantiles", "1"),
        )
        coords["scan_position"] = (
            "scan_position",
            info["scan_positions"],
            cf("candidate crack positions of the scan, x / L", "1"),
        )
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "study": name,
            "bdpd_version": __version__,
            "false_alarm_target": spec.false_alarm_rate,
            "pod_target": spec.pod_target,
            "bootstrap": spec.bootstrap,
            "bootstrap_seed_entropy": str(boot_seed.entropy),
            "template_depth": spec.signature_depth,
            "oracle_detectors": ", ".join(detection.ORACLE_DETECTORS),
            "nominal_model": "blind detectors: templates and sizing curves from the "
            "study's nominal bridge and truck; fitted on the fit set",
            "sizing_depths": ", ".join(f"{d:g}" for d in SIZING_DEPTHS),
        },
    )


__all__ = [
    "binomial_interval",
    "campaign_sets",
    "campaign_statistics",
    "detection_dataset",
    "detection_statistics",
    "detector_values",
    "gaussian_roc_pod",
    "localisation_errors",
    "min_detectable",
    "passes_needed",
    "pod_at_far",
    "probability_of_detection",
    "roc_curve",
    "threshold",
]
