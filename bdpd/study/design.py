"""Design tables: one row per model evaluation of a study.

Every random design is drawn on the unit hypercube (NumPy ``SeedSequence`` streams for
Monte Carlo, SALib's scrambled Sobol' sequence for Sobol) and mapped through the inverse
CDFs of the factors' distributions, so one code path serves all (:mod:`bdpd.study.spec`
lists the distributions).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from itertools import product

import numpy as np
import scipy.stats
import xarray as xr

from bdpd import __version__
from bdpd.study.cf import cf
from bdpd.study.parse import as_study
from bdpd.study.seeds import Stream, salib_seed, stream_seed
from bdpd.study.spec import (
    CAMPAIGN_SETS,
    DAMAGE_AT_STEP,
    CartesianStudy,
    DetectionStudy,
    Distribution,
    MonteCarloStudy,
    StudyError,
    StudyLike,
)
from bdpd.transverse import DEFAULT_COVERAGE, DEFAULT_SIGMA, laplace_scale

U_CLIP = 1e-12
"""Unit-hypercube draws are clipped to [U_CLIP, 1 - U_CLIP] (finite inverse CDFs)."""


def inverse_cdf(dist: Distribution | Mapping, u: np.ndarray) -> np.ndarray:
    """Map uniform draws ``u`` in (0, 1) to the distribution ``dist``.

    ``dist`` is a :class:`~bdpd.study.spec.Distribution` or its configured form
    ``{"dist": kind, parameter: value, ...}``.
    """
    if not isinstance(dist, Distribution):
        dist = Distribution(
            dist["dist"], {k: v for k, v in dist.items() if k != "dist"}
        )
    p = dist.params
    if dist.kind == "uniform":
        return p["low"] + (p["high"] - p["low"]) * u
    if dist.kind == "normal":
        return scipy.stats.norm.ppf(u, loc=p["mean"], scale=p["sd"])
    if dist.kind == "truncnorm":
        a = (p["low"] - p["mean"]) / p["sd"]
        b = (p["high"] - p["mean"]) / p["sd"]
        return scipy.stats.truncnorm.ppf(u, a, b, loc=p["mean"], scale=p["sd"])
    if dist.kind == "lognormal":
        return np.exp(scipy.stats.norm.ppf(u, loc=p["mu"], scale=p["sigma"]))
    if dist.kind == "blab_litzka":
        b = laplace_scale(dist.get("sigma", DEFAULT_SIGMA))
        coverage = dist.get("coverage", DEFAULT_COVERAGE)
        q = (1 - coverage) / 2 + coverage * u
        mu = dist.get("mu", 0.0)
        return np.where(q < 0.5, mu + b * np.log(2 * q), mu - b * np.log(2 * (1 - q)))
    raise StudyError(f"unknown distribution {dist.kind!r}")


def unit_sample(name: str, study: StudyLike, *, seed: int) -> np.ndarray:
    """Unit-hypercube coordinates (rows, factors) of a Monte Carlo or Sobol design."""
    study = as_study(study, name=name)
    names = study.factor_names()
    ss = stream_seed(seed, name, Stream.DESIGN)
    if isinstance(study, MonteCarloStudy):
        u = np.random.default_rng(ss).random((study.samples, len(names)))
    else:
        from SALib.sample import sobol as sobol_sample

        problem = {
            "num_vars": len(names),
            "names": names,
            "bounds": [[0.0, 1.0]] * len(names),
        }
        u = sobol_sample.sample(
            problem,
            study.n_base,
            calc_second_order=study.second_order,
            seed=salib_seed(ss),
        )
    return np.clip(u, U_CLIP, 1 - U_CLIP)


def design_values(
    name: str, study: StudyLike, *, seed: int
) -> tuple[dict[str, list | np.ndarray], np.ndarray | None]:
    """Column values of the design (per factor path) and the unit sample (or None)."""
    study = as_study(study, name=name)
    names = study.factor_names()
    if isinstance(study, DetectionStudy):
        return detection_columns(name, study, seed=seed), None
    if isinstance(study, CartesianStudy):
        combos = [
            c for c in product(*study.levels.values()) for _ in range(study.replicates)
        ]
        return {p: [c[i] for c in combos] for i, p in enumerate(names)}, None
    u = unit_sample(name, study, seed=seed)
    return {p: inverse_cdf(study.factors[p], u[:, i]) for i, p in enumerate(names)}, u


def detection_columns(
    name: str, study: DetectionStudy, *, seed: int
) -> dict[str, list]:
    """Columns of a detection design (:data:`~bdpd.study.spec.DETECTION_FACTORS`).

    Rows run over depths, then passes, then campaigns: at depth 0 the three healthy
    sets one after the other, ``healthy_pairs`` each. ``set`` is the campaign's role
    as its index in :data:`~bdpd.study.spec.CAMPAIGN_SETS`. Campaign ``i`` of a (depth,
    passes) cell is on road ``i % roads``; a ``damage_at`` range is drawn per
    campaign (design stream) from its grid of :data:`~bdpd.study.spec.DAMAGE_AT_STEP`.
    """
    cols: dict[str, list] = {p: [] for p in study.factor_names()}
    for depth, n in product(study.depths, study.passes):
        m = study.campaigns(depth)
        h = study.healthy_per_set
        for i in range(m):
            cols["damage.depth"].append(depth)
            cols["passes"].append(n)
            cols["pair"].append(i)
            cols["set"].append(i // h if depth == 0 else CAMPAIGN_SETS.index("pod"))
            cols["road"].append(i % study.roads)
    if study.damage_at is not None:
        cols["damage.at"] = list(
            damage_positions(name, study, len(cols["pair"]), seed=seed)
        )
    return cols


def damage_positions(
    name: str, study: DetectionStudy, rows: int, *, seed: int
) -> np.ndarray:
    """Crack position (fraction of the span) of each campaign with ``damage_at``."""
    at = study.damage_at
    if not isinstance(at, tuple):
        return np.full(rows, float(at))
    grid = damage_grid(at)
    rng = np.random.default_rng(stream_seed(seed, name, Stream.DESIGN))
    return grid[rng.integers(0, grid.size, rows)]


def damage_grid(at: tuple[float, float]) -> np.ndarray:
    """Crack positions a ``damage_at`` range ``(low, high)`` is drawn from."""
    n = max(2, round((at[1] - at[0]) / DAMAGE_AT_STEP) + 1)
    return np.round(np.linspace(at[0], at[1], n), 12)


def design_table(name: str, study: StudyLike, *, seed: int) -> xr.Dataset:
    """The design of a validated study: one row per evaluation.

    Returns a dataset with dimension ``sample``, one variable per factor path (named
    by the path), ``unit`` (the unit-hypercube coordinates for random designs) and the
    study definition and seed as attributes.
    """
    spec = as_study(study, name=name)
    values, u = design_values(name, spec, seed=seed)
    n = len(next(iter(values.values())))
    data = {}
    for p, v in values.items():
        arr = np.asarray(v)
        if arr.dtype.kind in "OU":
            arr = arr.astype(str)
        attrs = cf(f"design value of {p}")
        if isinstance(spec, DetectionStudy) and p == "set":
            attrs = cf(
                "campaign role",
                flag_values=", ".join(str(i) for i in range(len(CAMPAIGN_SETS))),
                flag_meanings=" ".join(CAMPAIGN_SETS),
            )
        data[p] = ("sample", arr, attrs)
    coords = {"sample": np.arange(n)}
    if u is not None:
        data["unit"] = (
            ("sample", "factor"),
            u,
            cf("unit-hypercube coordinates of the design"),
        )
        coords["factor"] = spec.factor_names()
    return xr.Dataset(
        data,
        coords=coords,
        attrs={
            "title": f"bdpd design of study {name}",
            "study": name,
            "design": spec.design,
            "study_config": json.dumps(spec.to_dict(), sort_keys=True),
            "seed": int(seed),
            "bdpd_version": __version__,
        },
    )
