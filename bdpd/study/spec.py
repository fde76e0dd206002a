"""Study definitions: validation, typed designs and their evaluation counts.

A *study* (one entry of the workflow config's ``studies``) names a design and the
scenario parameters it varies, addressed by dotted paths into the scenario
(:data:`bdpd.scenario.DEFAULTS`), e.g. ``damage.depth``:

``cartesian``
    ``levels: {path: [v1, v2, ...], ...}``: the product of the levels, the last path
    varying fastest, each repeated ``replicates`` times. (The workflow passes studies
    to its jobs as JSON with sorted keys, so there the paths are in alphabetical order.)
``monte_carlo``
    ``samples: N``, ``factors: {path: distribution}``: N independent draws.
``sobol``
    ``n_base: N`` (power of 2), ``factors``, ``second_order``: SALib's Saltelli/Sobol'
    sample, ``N (D + 2)`` rows, or ``N (2 D + 2)`` with second order.
``detection``
    campaigns of ``passes`` passes per state at crack ``depths``, ``pairs`` of each
    (:mod:`bdpd.detection`, the paper's open question of §7.4).

Distributions (``dist`` and its parameters): ``uniform {low, high}``, ``normal {mean,
sd}``, ``truncnorm {mean, sd, low, high}``, ``lognormal {mu, sigma}`` (of ln X),
``blab_litzka {sigma = 0.25, coverage = 0.987, mu = 0}`` (truncated Laplace of the
transverse wheel offset, :mod:`bdpd.transverse`).

This module holds the types: a typed, frozen :class:`Study` per design and the
factors' :class:`Distribution`. :func:`bdpd.study.parse.parse_study` checks a definition
and returns one. Everything crossing the Snakemake boundary (rule params,
the design's ``study_config`` attribute, the figure rules) is JSON, so
:func:`validate_study` returns the plain-dict form :meth:`Study.to_dict`; every function
of :mod:`bdpd.study` takes either form (:func:`as_study`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, ClassVar

from bdpd.detection import BLIND_DETECTORS, Uncertainty

DESIGNS = ("cartesian", "monte_carlo", "sobol", "detection")
_COMMON_KEYS = {"design", "outputs", "model", "chunk_size"}
STUDY_KEYS = {
    "detection": (_COMMON_KEYS - {"outputs"})
    | {
        "depths",
        "pairs",
        "passes",
        "false_alarm_rate",
        "pod_target",
        "bootstrap",
        "uncertainty",
        "signature_depth",
        "realisations",
        "detectors",
        "scan",
        "healthy_pairs",
        "damage_at",
        "roads",
    },
    "cartesian": _COMMON_KEYS | {"levels", "replicates", "realisations"},
    "monte_carlo": _COMMON_KEYS | {"samples", "factors", "realisations"},
    "sobol": _COMMON_KEYS
    | {"n_base", "factors", "second_order", "realisations", "num_resamples"},
}
"""Keys a study of each design may have (besides scenario sections)."""
DISTRIBUTIONS = {
    "uniform": ("low", "high"),
    "normal": ("mean", "sd"),
    "truncnorm": ("mean", "sd", "low", "high"),
    "lognormal": ("mu", "sigma"),
    "blab_litzka": (),
}
"""Required parameters of each distribution."""
OPTIONAL_PARAMETERS = {"blab_litzka": ("sigma", "coverage", "mu")}
MODELS = ("pair", "ishigami")
"""Study models: ``pair`` (the bdpd pair of passes) or ``ishigami`` (a test hook: the
Ishigami function of factors x1, x2, x3, output ``ishigami``)."""

STUDY_SCHEMA: dict[str, Any] = {
    "type": "object",
    "minProperties": 1,
    "required": ["design"],
    "additionalProperties": False,
    "properties": {
        "design": {
            "description": "cartesian, monte_carlo, sobol or detection.",
            "enum": list(DESIGNS),
        },
        "levels": {
            "description": "cartesian: {path: [values]}.",
            "type": "object",
            "minProperties": 1,
        },
        "replicates": {
            "description": "cartesian: repetitions of each level "
            "combination (noise realisations); "
            "default 1.",
            "type": "integer",
            "minimum": 1,
        },
        "samples": {
            "description": "monte_carlo: number of draws.",
            "type": "integer",
            "minimum": 1,
        },
        "factors": {
            "description": "monte_carlo / sobol: {path: {dist: ..., parameters}}.",
            "type": "object",
            "minProperties": 1,
        },
        "n_base": {
            "description": "sobol: base sample size N, a power of 2; "
            "evaluations N (D + 2), or N (2 D + 2) "
            "with second_order.",
            "type": "integer",
            "minimum": 2,
        },
        "second_order": {
            "description": "sobol: also compute second-order indices; default false.",
            "type": "boolean",
        },
        "num_resamples": {
            "description": "sobol: bootstrap resamples for the CIs; default 200.",
            "type": "integer",
            "minimum": 10,
        },
        "outputs": {
            "description": "Scalar outputs to analyse.",
            "type": "array",
            "minItems": 1,
            "items": {"type": "string"},
        },
        "realisations": {
            "description": "Noise realisations: per_sample "
            "(independent per row) or common "
            "(same for all rows; required for "
            "sobol).",
            "enum": ["common", "per_sample"],
        },
        "model": {
            "description": "pair (the bdpd pair of passes, default) or "
            "ishigami (test hook).",
            "enum": list(MODELS),
        },
        "chunk_size": {
            "description": "Rows per evaluation job of this study "
            "(default: the global chunk_size).",
            "type": "integer",
            "minimum": 1,
        },
        "depths": {
            "description": "detection: crack depths of the campaigns; "
            "must include 0 (healthy vs healthy = "
            "false alarms).",
            "type": "array",
            "minItems": 2,
            "items": {"type": "number"},
        },
        "pairs": {
            "description": "detection: campaigns per depth and number of passes.",
            "type": "integer",
            "minimum": 1,
        },
        "passes": {
            "description": "detection: numbers of passes per state to "
            "compare (each averaged).",
            "type": "array",
            "minItems": 1,
            "items": {"type": "integer", "minimum": 1},
        },
        "false_alarm_rate": {
            "description": "detection: false-alarm rate the "
            "threshold is set for (default "
            "0.05).",
            "type": "number",
            "exclusiveMinimum": 0,
            "exclusiveMaximum": 1,
        },
        "pod_target": {
            "description": "detection: POD defining the minimum "
            "detectable depth (default 0.9).",
            "type": "number",
            "exclusiveMinimum": 0,
            "exclusiveMaximum": 1,
        },
        "bootstrap": {
            "description": "detection: bootstrap resamples for the CIs (default 200).",
            "type": "integer",
            "minimum": 10,
        },
        "signature_depth": {
            "description": "detection: crack depth of the "
            "matched-filter signature "
            "(default 0.2).",
            "type": "number",
            "exclusiveMinimum": 0,
            "exclusiveMaximum": 1,
        },
        "detectors": {
            "description": "detection: detectors scored, of bdpd_peak, scan, "
            "mahalanobis (blind) and oracle_matched (an oracle: true crack "
            "position and bridge); default the blind ones.",
            "type": "array",
            "minItems": 1,
            "items": {"type": "string"},
        },
        "healthy_pairs": {
            "description": "detection: campaigns of each of the three healthy "
            "sets (fit, threshold, false alarms) per passes; default pairs.",
            "type": "integer",
        },
        "scan": {
            "description": "detection: candidate crack positions of the scan "
            "detector, {low: 0.05, high: 0.95, positions: 31} (fractions of the "
            "span).",
            "type": "object",
            "additionalProperties": False,
            "properties": {
                "low": {"type": "number"},
                "high": {"type": "number"},
                "positions": {"type": "integer"},
            },
        },
        "damage_at": {
            "description": "detection: crack position (fraction of the span; "
            "overrides damage.at) or {low, high} drawn per campaign.",
            "type": ["number", "object", "null"],
        },
        "roads": {
            "description": "detection: independent road carpets the campaigns "
            "are spread over (default 1).",
            "type": "integer",
        },
        "uncertainty": {
            "description": "detection: random draws per campaign.",
            "type": "object",
            "additionalProperties": False,
            "properties": {
                "truck_sd": {
                    "description": "sigma of "
                    "the N(1, "
                    "sd^2) "
                    "multipliers "
                    "of the "
                    "inversion "
                    "truck "
                    "(default "
                    "0.1; 0 = "
                    "exact).",
                    "type": "number",
                },
                "wander_sigma": {
                    "description": "Blab-Litzka "
                    "sigma "
                    "[m] "
                    "of "
                    "each "
                    "pass's "
                    "offset "
                    "(default "
                    "0.25; "
                    "null "
                    "= "
                    "nominal "
                    "track).",
                    "type": ["number", "null"],
                    "exclusiveMinimum": 0,
                },
                "bridge_stiffness": {
                    "description": "true bridge property over the nominal "
                    "model's: normal multiplier {mean, sd, per: campaign | state} "
                    "(default: exact).",
                    "type": ["object", "null"],
                    "additionalProperties": False,
                    "properties": {
                        "mean": {"type": "number"},
                        "sd": {"type": "number"},
                        "per": {"enum": ["campaign", "state"]},
                    },
                },
                "bridge_mass": {
                    "description": "true bridge property over the nominal "
                    "model's: normal multiplier {mean, sd, per: campaign | state} "
                    "(default: exact).",
                    "type": ["object", "null"],
                    "additionalProperties": False,
                    "properties": {
                        "mean": {"type": "number"},
                        "sd": {"type": "number"},
                        "per": {"enum": ["campaign", "state"]},
                    },
                },
                "coverage": {
                    "description": "central "
                    "probability "
                    "of the "
                    "offsets "
                    "(default "
                    "0.987).",
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "exclusiveMaximum": 1,
                },
            },
        },
    },
}
"""Schema of one study's keys (besides its scenario overrides); the cross-field
checks are :func:`bdpd.study.validate_study`'s."""

ISHIGAMI_FACTORS = ("x1", "x2", "x3")
DETECTION_FACTORS = ("damage.depth", "passes", "pair", "set", "road")
"""Columns of a detection design: crack depth, passes per state, campaign number,
the campaign's role (:data:`CAMPAIGN_SETS`) and its road carpet; ``damage.at`` (the
crack position) too when the study sets ``damage_at``."""
CAMPAIGN_SETS = ("fit", "threshold", "false_alarm", "pod")
"""Roles of detection campaigns: three independent healthy sets (fitting the
detectors, setting the threshold, measuring the false-alarm rate) and the damaged
campaigns (POD, nothing else)."""
UNCERTAINTY_KEYS = (
    "truck_sd",
    "wander_sigma",
    "coverage",
    "bridge_stiffness",
    "bridge_mass",
)
MULTIPLIER_KEYS = ("mean", "sd", "per")
SCAN_KEYS = ("low", "high", "positions")
DAMAGE_AT_STEP = 0.025
"""Spacing (fraction of the span) of the crack positions a ``damage_at`` range is
drawn from (one forward model per position and depth)."""


class StudyError(ValueError):
    """A study definition is invalid; the message names the study and the key."""


# --------------------------------------------------------------------------- types


@dataclass(frozen=True)
class Distribution:
    """A factor's distribution: its ``kind`` and parameters exactly as configured."""

    kind: str
    params: Mapping[str, float]

    def get(self, key: str, default: float) -> float:
        """Parameter ``key``, or ``default`` if not configured."""
        return self.params.get(key, default)

    def bounds(self) -> list[float]:
        """The configured ``low`` / ``high`` (empty for unbounded distributions)."""
        return [self.params[k] for k in ("low", "high") if k in self.params]

    def to_dict(self) -> dict:
        """``{"dist": kind, **params}``, the configured form."""
        return {"dist": self.kind, **self.params}


@dataclass(frozen=True, kw_only=True)
class Study:
    """A validated study (base of the per-design classes).

    Attributes
    ----------
    model : str
        ``pair`` or ``ishigami`` (:data:`MODELS`).
    outputs : tuple of str
        Output variables evaluated and analysed.
    realisations : str
        ``per_sample`` (noise seeded by row) or ``common`` (the same for every row).
    chunk_size : int or None
        Rows per evaluation job; None = the workflow's global ``chunk_size``.
    scenario : mapping
        The study's own scenario sections, laid over the config's ``defaults``.
    """

    design: ClassVar[str]
    model: str = "pair"
    outputs: tuple[str, ...]
    realisations: str = "per_sample"
    chunk_size: int | None = None
    scenario: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)

    def factor_names(self) -> list[str]:
        """The varied parameter paths (the design's columns), in order."""
        raise NotImplementedError

    def n_evaluations(self) -> int:
        """Number of model evaluations (design rows)."""
        raise NotImplementedError

    def _design_dict(self) -> dict:
        raise NotImplementedError

    def to_dict(self) -> dict:
        """The normalised plain-dict form (JSON-able; rule params, design attrs)."""
        out = {
            "design": self.design,
            "model": self.model,
            "outputs": list(self.outputs),
            "realisations": self.realisations,
            **self._design_dict(),
            **self.scenario,
        }
        if self.chunk_size is not None:
            out["chunk_size"] = self.chunk_size
        return out


@dataclass(frozen=True, kw_only=True)
class CartesianStudy(Study):
    """Every combination of ``levels`` (last path fastest), ``replicates`` times each."""

    design: ClassVar[str] = "cartesian"
    levels: Mapping[str, Sequence]
    replicates: int = 1

    def factor_names(self) -> list[str]:
        return list(self.levels)

    def n_evaluations(self) -> int:
        return math.prod(len(v) for v in self.levels.values()) * self.replicates

    def _design_dict(self) -> dict:
        return {"levels": dict(self.levels), "replicates": self.replicates}


@dataclass(frozen=True, kw_only=True)
class MonteCarloStudy(Study):
    """``samples`` independent draws of the ``factors``."""

    design: ClassVar[str] = "monte_carlo"
    samples: int
    factors: Mapping[str, Distribution]

    def factor_names(self) -> list[str]:
        return list(self.factors)

    def n_evaluations(self) -> int:
        return self.samples

    def _design_dict(self) -> dict:
        return {
            "samples": self.samples,
            "factors": {p: d.to_dict() for p, d in self.factors.items()},
        }


@dataclass(frozen=True, kw_only=True)
class SobolStudy(Study):
    """SALib's Saltelli sample of the ``factors`` with base size ``n_base``."""

    design: ClassVar[str] = "sobol"
    realisations: str = "common"
    n_base: int
    factors: Mapping[str, Distribution]
    second_order: bool = False
    num_resamples: int = 200

    @property
    def per_base(self) -> int:
        """Rows per base sample: ``2 D + 2`` with second order, else ``D + 2``."""
        d = len(self.factors)
        return 2 * d + 2 if self.second_order else d + 2

    def factor_names(self) -> list[str]:
        return list(self.factors)

    def n_evaluations(self) -> int:
        return self.n_base * self.per_base

    def _design_dict(self) -> dict:
        return {
            "n_base": self.n_base,
            "factors": {p: d.to_dict() for p, d in self.factors.items()},
            "second_order": self.second_order,
            "num_resamples": self.num_resamples,
        }


@dataclass(frozen=True)
class ScanSpec:
    """Candidate crack positions of the scan detector: ``positions`` evenly spaced
    from ``low`` to ``high`` (fractions of the span)."""

    low: float = 0.05
    high: float = 0.95
    positions: int = 31

    def grid(self) -> list[float]:
        """The candidate positions (fractions of the span)."""
        if self.positions == 1:
            return [self.low]
        step = (self.high - self.low) / (self.positions - 1)
        return [self.low + i * step for i in range(self.positions)]


@dataclass(frozen=True, kw_only=True)
class DetectionStudy(Study):
    """Campaigns of ``passes`` passes per state, ``pairs`` at each crack depth.

    Depth 0 has three independent healthy sets of ``healthy_pairs`` campaigns each
    (:data:`CAMPAIGN_SETS`). ``damage_at`` is None (the scenario's ``damage.at``), a
    fraction of the span, or ``(low, high)`` (drawn per campaign from a grid of
    :data:`DAMAGE_AT_STEP`); ``roads`` independent carpets share the campaigns.
    """

    design: ClassVar[str] = "detection"
    depths: tuple[float, ...] = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)
    pairs: int = 2000
    passes: tuple[int, ...] = (1,)
    false_alarm_rate: float = 0.05
    pod_target: float = 0.9
    bootstrap: int = 200
    signature_depth: float = 0.2
    uncertainty: Uncertainty = field(default_factory=Uncertainty)
    healthy_pairs: int | None = None
    scan: ScanSpec = field(default_factory=ScanSpec)
    damage_at: float | tuple[float, float] | None = None
    roads: int = 1
    outputs: tuple[str, ...] = BLIND_DETECTORS

    @property
    def detectors(self) -> tuple[str, ...]:
        """The detectors scored (the study's ``detectors``)."""
        return self.outputs

    @property
    def healthy_per_set(self) -> int:
        """Campaigns of each healthy set per number of passes."""
        return self.pairs if self.healthy_pairs is None else self.healthy_pairs

    def campaigns(self, depth: float) -> int:
        """Campaigns per number of passes at ``depth`` (three sets at depth 0)."""
        return 3 * self.healthy_per_set if depth == 0 else self.pairs

    def factor_names(self) -> list[str]:
        extra = [] if self.damage_at is None else ["damage.at"]
        return [*DETECTION_FACTORS, *extra]

    def to_dict(self) -> dict:
        out = super().to_dict()
        del out["outputs"]  # the detectors
        return out

    def n_evaluations(self) -> int:
        return len(self.passes) * sum(self.campaigns(d) for d in self.depths)

    def _design_dict(self) -> dict:
        return {
            "depths": list(self.depths),
            "pairs": self.pairs,
            "passes": list(self.passes),
            "false_alarm_rate": self.false_alarm_rate,
            "pod_target": self.pod_target,
            "bootstrap": self.bootstrap,
            "signature_depth": self.signature_depth,
            "uncertainty": asdict(self.uncertainty),
            "detectors": list(self.outputs),
            "healthy_pairs": self.healthy_per_set,
            "scan": asdict(self.scan),
            "damage_at": (
                {"low": self.damage_at[0], "high": self.damage_at[1]}
                if isinstance(self.damage_at, tuple)
                else self.damage_at
            ),
            "roads": self.roads,
        }


StudyLike = Study | Mapping[str, Any]
"""A :class:`Study` or its plain-dict form (as read back from JSON)."""
