"""Checking study definitions: :func:`parse_study`, :func:`validate_study`.

Every problem raises :class:`~bdpd.study.spec.StudyError` naming the dotted key
(``studies.<name>.<key>``) and what is allowed, before any job runs. The helpers at the
end take a study in either form (:data:`~bdpd.study.spec.StudyLike`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from bdpd.detection import BLIND_DETECTORS, DETECTORS, Multiplier, Uncertainty
from bdpd.scenario import DEFAULTS, OUTPUTS, resolve
from bdpd.study.spec import (
    DESIGNS,
    DISTRIBUTIONS,
    ISHIGAMI_FACTORS,
    MODELS,
    MULTIPLIER_KEYS,
    OPTIONAL_PARAMETERS,
    SCAN_KEYS,
    STUDY_KEYS,
    UNCERTAINTY_KEYS,
    CartesianStudy,
    DetectionStudy,
    Distribution,
    MonteCarloStudy,
    ScanSpec,
    SobolStudy,
    Study,
    StudyError,
    StudyLike,
)
from bdpd.transverse import DEFAULT_COVERAGE

# --------------------------------------------------------------------------- parsing


def validate_study(name: str, study: Mapping, defaults: Mapping | None = None) -> dict:
    """Check a study definition; returns its normalised plain-dict form.

    ``parse_study(name, study, defaults).to_dict()``: every key with its default
    filled in, JSON-able (the workflow passes it to jobs as a rule parameter).

    Raises
    ------
    StudyError
        Naming ``studies.<name>.<key>`` and what is allowed.
    """
    return parse_study(name, study, defaults).to_dict()


def as_study(study: StudyLike, *, name: str = "?") -> Study:
    """``study`` as a :class:`Study`: itself, or its parsed plain-dict form.

    A plain dict is checked again (cheap) but its scenario sections are not resolved:
    that needs the config defaults and was done by :func:`validate_study`.
    """
    if isinstance(study, Study):
        return study
    return parse_study(name, study, check_scenario=False)


def parse_study(
    name: str,
    study: Mapping,
    defaults: Mapping | None = None,
    *,
    check_scenario: bool = True,
) -> Study:
    """Check a study definition and return it as a typed :class:`Study`.

    Parameters
    ----------
    name : str
        The study's name (messages say ``studies.<name>.<key>``).
    study : mapping
        The definition, as in the config.
    defaults : mapping, optional
        The config's scenario ``defaults`` the study's own sections are laid over.
    check_scenario : bool
        Resolve the study's base scenario (:func:`bdpd.scenario.resolve`) to check
        its sections.

    Raises
    ------
    StudyError
        Naming the dotted key and what is allowed.
    """
    where = f"studies.{name}"
    if not isinstance(study, Mapping) or not study:
        raise StudyError(
            f"{where}: empty study; give at least a design and its levels or factors"
        )
    design = study.get("design")
    if design not in DESIGNS:
        raise StudyError(
            f"{where}.design must be one of {', '.join(DESIGNS)}, got {design!r}"
        )
    sections = set(DEFAULTS)
    unknown = set(study) - STUDY_KEYS[design] - sections
    if unknown:
        raise StudyError(
            f"{where}: unknown key(s) {', '.join(sorted(unknown))} for a {design} "
            f"design; allowed: {', '.join(sorted(STUDY_KEYS[design] | sections))}"
        )
    model = study.get("model", "pair")
    common = {
        "model": model,
        "scenario": {k: v for k, v in study.items() if k in sections},
    }
    if "chunk_size" in study:
        common["chunk_size"] = _whole(where, "chunk_size", study["chunk_size"])
    if model not in MODELS:
        raise StudyError(
            f"{where}.model must be one of {', '.join(MODELS)}, got {model!r}"
        )
    if model == "pair" and check_scenario:
        try:
            resolve(merge_scenario(defaults or {}, common["scenario"]))
        except ValueError as err:
            raise StudyError(f"{where}: {err}") from None
    if design == "detection":
        return _parse_detection(where, study, common)
    if design == "cartesian":
        spec = _parse_levels(where, study, model)
        if model == "pair" and check_scenario:
            _check_level_values(where, spec["levels"], defaults, common["scenario"])
    else:
        spec = _parse_random(where, study, model, design)
    realisations = study.get(
        "realisations", "common" if design == "sobol" else "per_sample"
    )
    if realisations not in ("common", "per_sample"):
        raise StudyError(
            f"{where}.realisations must be common or per_sample, got {realisations!r}"
        )
    if design == "sobol" and realisations != "common":
        raise StudyError(
            f"{where}.realisations must be common for a sobol design "
            "(the Sobol model must be deterministic in its factors)"
        )
    allowed = ("ishigami",) if model == "ishigami" else OUTPUTS
    outputs = _outputs(where, study.get("outputs", list(allowed)), allowed)
    cls = {
        "cartesian": CartesianStudy,
        "monte_carlo": MonteCarloStudy,
        "sobol": SobolStudy,
    }[design]
    return cls(**common, **spec, realisations=realisations, outputs=outputs)


def _parse_levels(where: str, study: Mapping, model: str) -> dict:
    levels = study.get("levels")
    if not isinstance(levels, Mapping) or not levels:
        raise StudyError(f"{where}.levels must map parameter paths to lists of values")
    for path, values in levels.items():
        _check_path(where, path, model)
        if not _is_list(values) or not values:
            raise StudyError(
                f"{where}.levels.{path} must be a non-empty list of values"
            )
    replicates = _whole(where, "replicates", study.get("replicates", 1))
    return {"levels": dict(levels), "replicates": replicates}


def _check_level_values(
    where: str, levels: Mapping, defaults: Mapping | None, scenario: Mapping
) -> None:
    """Each level value in the study's base scenario, resolved on its own: a bad value
    stops the workflow before any job, naming the level (combinations of values are
    checked when their rows run)."""
    base = merge_scenario(defaults or {}, scenario)
    for path, values in levels.items():
        section, _, key = path.partition(".")
        if section not in DEFAULTS:
            continue
        for i, value in enumerate(values):
            trial = merge_scenario(base, {section: {key: value}})
            try:
                resolve(trial)
            except ValueError as err:
                raise StudyError(f"{where}.levels.{path}[{i}]: {err}") from None


def _parse_random(where: str, study: Mapping, model: str, design: str) -> dict:
    factors = study.get("factors")
    if not isinstance(factors, Mapping) or not factors:
        raise StudyError(f"{where}.factors must map parameter paths to distributions")
    dists = {}
    for path, dist in factors.items():
        _check_path(where, path, model)
        dists[path] = parse_distribution(f"{where}.factors.{path}", dist)
    if design == "monte_carlo":
        return {
            "factors": dists,
            "samples": _whole(where, "samples", study.get("samples")),
        }
    n = study.get("n_base")
    if isinstance(n, bool) or not isinstance(n, int) or n < 2 or n & (n - 1):
        raise StudyError(f"{where}.n_base must be a power of 2 (>= 2), got {n!r}")
    so = study.get("second_order", False)
    if not isinstance(so, bool):
        raise StudyError(f"{where}.second_order must be true or false, got {so!r}")
    resamples = _whole(where, "num_resamples", study.get("num_resamples", 200))
    return {
        "factors": dists,
        "n_base": n,
        "second_order": so,
        "num_resamples": resamples,
    }


def parse_distribution(where: str, spec: Any) -> Distribution:
    """Check ``{dist: kind, parameter: value, ...}``; ``where`` names the key."""
    if not isinstance(spec, Mapping) or spec.get("dist") not in DISTRIBUTIONS:
        raise StudyError(
            f"{where} must be {{dist: one of {', '.join(DISTRIBUTIONS)}, ...}}, "
            f"got {spec!r}"
        )
    kind = spec["dist"]
    required = DISTRIBUTIONS[kind]
    missing = [p for p in required if p not in spec]
    if missing:
        raise StudyError(
            f"{where}: a {kind} distribution needs {', '.join(required)}; "
            f"missing {', '.join(missing)}"
        )
    extra = set(spec) - {"dist", *required, *OPTIONAL_PARAMETERS.get(kind, ())}
    if extra:
        raise StudyError(
            f"{where}: unknown parameter(s) {', '.join(sorted(extra))} for {kind}"
        )
    params = {p: v for p, v in spec.items() if p != "dist"}
    for p, v in params.items():
        if not _is_number(v) or not math.isfinite(v):
            raise StudyError(f"{where}.{p} must be a finite number, got {v!r}")
    if kind in ("uniform", "truncnorm") and not params["low"] < params["high"]:
        raise StudyError(f"{where}: low must be < high")
    for p in ("sd", "sigma"):
        if p in params and params[p] <= 0:
            raise StudyError(f"{where}.{p} must be > 0, got {params[p]!r}")
    if kind == "blab_litzka" and not 0 < params.get("coverage", DEFAULT_COVERAGE) < 1:
        raise StudyError(f"{where}.coverage must be in (0, 1)")
    return Distribution(kind, params)


def _parse_detection(where: str, study: Mapping, common: dict) -> DetectionStudy:
    if common["model"] != "pair":
        raise StudyError(f"{where}.model must be pair for a detection design")
    depths = study.get("depths", list(DetectionStudy.depths))
    if (
        not _is_list(depths)
        or not depths
        or any(not _is_number(d) or not 0 <= d < 1 for d in depths)
    ):
        raise StudyError(f"{where}.depths must be a list of crack depths in [0, 1)")
    if 0 not in depths:
        raise StudyError(
            f"{where}.depths must include 0 (healthy vs healthy campaigns give the "
            "false alarms)"
        )
    if sorted(set(depths)) != list(depths):
        raise StudyError(f"{where}.depths must be increasing without repeats")
    if study.get("realisations", "per_sample") != "per_sample":
        raise StudyError(
            f"{where}.realisations must be per_sample for a detection design "
            "(every campaign draws its own passes)"
        )
    passes = study.get("passes", [1])
    if not _is_list(passes) or not passes:
        raise StudyError(f"{where}.passes must be a list of whole numbers >= 1")
    rates = {}
    for key in ("false_alarm_rate", "pod_target", "signature_depth"):
        v = study.get(key, getattr(DetectionStudy, key))
        if not _is_number(v) or not 0 < v < 1:
            raise StudyError(f"{where}.{key} must be in (0, 1), got {v!r}")
        rates[key] = float(v)
    detectors = study.get("detectors", list(BLIND_DETECTORS))
    if not _is_list(detectors) or not detectors:
        raise StudyError(
            f"{where}.detectors must be a non-empty list of {', '.join(DETECTORS)}"
        )
    bad = [d for d in detectors if d not in DETECTORS]
    if bad or len(set(detectors)) != len(detectors):
        what = ", ".join(map(str, bad)) or "a repeated detector"
        raise StudyError(
            f"{where}.detectors: unknown {what}; allowed: {', '.join(DETECTORS)}"
        )
    pairs = _whole(where, "pairs", study.get("pairs", DetectionStudy.pairs))
    healthy = _whole(where, "healthy_pairs", study.get("healthy_pairs", pairs))
    if healthy < 2:
        raise StudyError(
            f"{where}.healthy_pairs must be >= 2 (the detectors are fitted on a "
            f"healthy set), got {healthy!r}"
        )
    return DetectionStudy(
        **common,
        depths=tuple(float(d) for d in depths),
        pairs=pairs,
        healthy_pairs=healthy,
        passes=tuple(_whole(where, "passes", n) for n in passes),
        bootstrap=_whole(where, "bootstrap", study.get("bootstrap", 200)),
        uncertainty=_parse_uncertainty(where, study.get("uncertainty") or {}),
        outputs=tuple(detectors),
        realisations="per_sample",
        scan=_parse_scan(where, study.get("scan") or {}),
        damage_at=_parse_damage_at(where, study.get("damage_at")),
        roads=_whole(where, "roads", study.get("roads", 1)),
        **rates,
    )


def _parse_scan(where: str, scan: Mapping) -> ScanSpec:
    where = f"{where}.scan"
    if not isinstance(scan, Mapping):
        raise StudyError(f"{where} must be {{low, high, positions}}, got {scan!r}")
    unknown = set(scan) - set(SCAN_KEYS)
    if unknown:
        raise StudyError(
            f"{where}: unknown key(s) {', '.join(sorted(unknown))}; "
            f"allowed: {', '.join(SCAN_KEYS)}"
        )
    d = ScanSpec()
    low, high = scan.get("low", d.low), scan.get("high", d.high)
    for key, v in (("low", low), ("high", high)):
        if not _is_number(v) or not 0 < v < 1:
            raise StudyError(
                f"{where}.{key} must be a fraction of the span in (0, 1), got {v!r}"
            )
    n = _whole(where, "positions", scan.get("positions", d.positions))
    if not low < high and not (n == 1 and low == high):
        raise StudyError(
            f"{where}: empty scan range, low ({low!r}) must be < high ({high!r})"
        )
    return ScanSpec(low=float(low), high=float(high), positions=n)


def _parse_damage_at(where: str, value: Any) -> float | tuple[float, float] | None:
    where = f"{where}.damage_at"
    if value is None:
        return None
    if _is_number(value):
        if not 0 < value < 1:
            raise StudyError(f"{where} must be in (0, 1), got {value!r}")
        return float(value)
    if not isinstance(value, Mapping) or set(value) != {"low", "high"}:
        raise StudyError(
            f"{where} must be a fraction of the span or {{low, high}}, got {value!r}"
        )
    low, high = value["low"], value["high"]
    if not all(_is_number(v) and 0 < v < 1 for v in (low, high)) or not low < high:
        raise StudyError(f"{where}: need 0 < low < high < 1, got {dict(value)!r}")
    return (float(low), float(high))


def _parse_multiplier(where: str, value: Any) -> Multiplier | None:
    if value is None:
        return None
    if not isinstance(value, Mapping):
        raise StudyError(f"{where} must be {{mean, sd, per}}, got {value!r}")
    unknown = set(value) - set(MULTIPLIER_KEYS)
    if unknown:
        raise StudyError(
            f"{where}: unknown key(s) {', '.join(sorted(unknown))}; "
            f"allowed: {', '.join(MULTIPLIER_KEYS)}"
        )
    mean, sd = value.get("mean", 1.0), value.get("sd", 0.0)
    if not _is_number(mean) or not 0.5 <= mean <= 1.5:
        raise StudyError(f"{where}.mean must be in [0.5, 1.5], got {mean!r}")
    if not _is_number(sd) or not 0 <= sd <= 0.2:
        raise StudyError(f"{where}.sd must be in [0, 0.2] (sigma >= 0), got {sd!r}")
    per = value.get("per", "campaign")
    if per not in ("campaign", "state"):
        raise StudyError(f"{where}.per must be campaign or state, got {per!r}")
    return Multiplier(mean=float(mean), sd=float(sd), per=per)


def _parse_uncertainty(where: str, unc: Mapping) -> Uncertainty:
    where = f"{where}.uncertainty"
    if not isinstance(unc, Mapping):
        raise StudyError(f"{where} must be a mapping, got {unc!r}")
    unknown = set(unc) - set(UNCERTAINTY_KEYS)
    if unknown:
        raise StudyError(
            f"{where}: unknown key(s) {', '.join(sorted(unknown))}; "
            f"allowed: {', '.join(UNCERTAINTY_KEYS)}"
        )
    default = Uncertainty()
    truck_sd = unc.get("truck_sd", default.truck_sd)
    if not _is_number(truck_sd) or truck_sd < 0:
        raise StudyError(f"{where}.truck_sd must be >= 0, got {truck_sd!r}")
    wander = unc.get("wander_sigma", default.wander_sigma)
    if wander is not None and (not _is_number(wander) or wander <= 0):
        raise StudyError(f"{where}.wander_sigma must be > 0 or null, got {wander!r}")
    coverage = unc.get("coverage", default.coverage)
    if not isinstance(coverage, int | float) or not 0 < coverage < 1:
        raise StudyError(f"{where}.coverage must be in (0, 1), got {coverage!r}")
    return Uncertainty(
        truck_sd=float(truck_sd),
        wander_sigma=wander,
        coverage=float(coverage),
        bridge_stiffness=_parse_multiplier(
            f"{where}.bridge_stiffness", unc.get("bridge_stiffness")
        ),
        bridge_mass=_parse_multiplier(f"{where}.bridge_mass", unc.get("bridge_mass")),
    )


def _outputs(where: str, outputs: Any, allowed: Sequence[str]) -> tuple[str, ...]:
    if not _is_list(outputs) or not outputs:
        raise StudyError(f"{where}.outputs must be a non-empty list")
    bad = [o for o in outputs if o not in allowed]
    if bad:
        raise StudyError(
            f"{where}.outputs: unknown {', '.join(map(str, bad))}; "
            f"allowed: {', '.join(allowed)}"
        )
    return tuple(outputs)


def _is_number(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, int | float)


def _is_list(value: Any) -> bool:
    return isinstance(value, Sequence) and not isinstance(value, str)


def _whole(where: str, key: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise StudyError(f"{where}.{key} must be a whole number >= 1, got {value!r}")
    return value


def _check_path(where: str, path: str, model: str) -> None:
    if model == "ishigami":
        if path not in ISHIGAMI_FACTORS:
            raise StudyError(
                f"{where}: the ishigami model takes factors x1, x2, x3, not {path!r}"
            )
        return
    parts = str(path).split(".")
    if (
        len(parts) != 2
        or parts[0] not in DEFAULTS
        or parts[1] not in DEFAULTS[parts[0]]
    ):
        raise StudyError(
            f"{where}: {path!r} is not a scenario parameter; use section.key with a "
            f"section of {', '.join(DEFAULTS)} (see config/README.md)"
        )
    if path == "bridge.model":
        raise StudyError(f"{where}: {path} cannot be varied within a study")


# --------------------------------------------------------------------------- helpers


def merge_scenario(defaults: Mapping, overrides: Mapping) -> dict:
    """Nested copy of ``defaults`` with the sections of ``overrides`` laid over it."""
    out = {k: dict(v) for k, v in defaults.items()}
    for section, values in overrides.items():
        out.setdefault(section, {}).update(values)
    return out


def study_scenario(defaults: Mapping, study: StudyLike) -> dict:
    """The study's base scenario: config defaults plus the study's own sections."""
    if isinstance(study, Study):
        return merge_scenario(defaults, study.scenario)
    return merge_scenario(defaults, {k: v for k, v in study.items() if k in DEFAULTS})


def factor_names(study: StudyLike) -> list[str]:
    """The varied parameter paths of a study (its design's columns), in order."""
    return as_study(study).factor_names()


def n_evaluations(study: StudyLike) -> int:
    """Number of model evaluations (pairs of passes) of a validated study."""
    return as_study(study).n_evaluations()


def n_chunks(study: StudyLike, chunk_size: int) -> int:
    """Number of evaluation jobs for ``chunk_size`` rows per job."""
    return math.ceil(n_evaluations(study) / chunk_size)
