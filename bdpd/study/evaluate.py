"""Chunked evaluation of design rows: pairs of passes, campaigns, the Ishigami hook.

Both kinds of row go through one loop (:func:`run_rows`) with the same progress log
(rows done / total and the rate) and the same failure record: a row whose model raises
gets NaN outputs, ``failed = 1`` and its error message (``error``), and the analyses
refuse such a dataset naming the rows (:func:`bdpd.study.gather.check_finite`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from bdpd import __version__, parameters
from bdpd.road import Carpet
from bdpd.scenario import (
    GRID_POINTS,
    ModelCache,
    build_crossing,
    resolve,
    resolve_changes,
    run_pair,
    run_pairs,
    wheelbase,
)
from bdpd.scenario import scenario_carpet as _scenario_carpet
from bdpd.study.cf import cf, output_units
from bdpd.study.parse import as_study, study_scenario
from bdpd.study.seeds import Stream, pair_seed, stream_seed
from bdpd.study.spec import (
    ISHIGAMI_FACTORS,
    DetectionStudy,
    Study,
    StudyError,
    StudyLike,
)

ROW_ERRORS = (ValueError, ArithmeticError, RuntimeError)
"""Exceptions that fail one row (recorded) rather than the whole job."""
PASSES = ("baseline", "monitoring")


@dataclass(frozen=True)
class Column:
    """A per-row variable: trailing ``dims``/``shape``, dtype, fill and attrs."""

    attrs: Mapping[str, Any]
    dims: tuple[str, ...] = ()
    shape: tuple[int, ...] = ()
    dtype: type = float

    def empty(self, n: int) -> np.ndarray:
        """``n`` rows filled with NaN (floats) or 0 (integers)."""
        fill = np.nan if np.dtype(self.dtype).kind == "f" else 0
        return np.full((n, *self.shape), fill, dtype=self.dtype)


@dataclass
class RowResults:
    """What :func:`run_rows` returns: the columns, failure flags and messages."""

    values: dict[str, np.ndarray]
    failed: np.ndarray
    errors: list[str]


def run_rows(
    rows: range,
    evaluate: Callable[[int], Mapping[str, Any]],
    columns: Mapping[str, Column],
    *,
    title: str,
    log: Callable[[str], None] = print,
    every: float = 5.0,
) -> RowResults:
    """Evaluate ``rows`` one by one into ``columns``, logging progress and failures.

    ``evaluate(row)`` returns the row's values by column name (a subset of
    ``columns``). A row raising one of :data:`ROW_ERRORS` keeps the columns' fill
    values and is recorded as failed with ``"<Type>: <message>"``. Progress goes to
    ``log`` after the first row, at most every ``every`` seconds and after the last.
    """
    n = len(rows)
    values = {k: c.empty(n) for k, c in columns.items()}
    failed = np.zeros(n, dtype=np.int8)
    errors = [""] * n
    t0 = last = time.perf_counter()
    log(f"{title} {rows.start}..{rows.stop - 1} ({n} rows)")
    many = getattr(evaluate, "many", None)
    done = 0
    for block in _blocks(rows, BLOCK if many is not None else 1):
        if many is not None:
            outcomes = many(block)
        else:
            try:
                outcomes = [evaluate(block[0])]
            except ROW_ERRORS as err:
                outcomes = [err]
        for row, outcome in zip(block, outcomes, strict=True):
            i = row - rows.start
            if isinstance(outcome, BaseException):
                failed[i] = 1
                errors[i] = f"{type(outcome).__name__}: {outcome}"
                log(f"row {row} failed: {errors[i]}")
                continue
            for k, v in outcome.items():
                values[k][i] = v
        done += len(block)
        now = time.perf_counter()
        if now - last >= every or done == n:
            log(f"{done}/{n} rows done, {done / (now - t0):.1f} rows/s")
            last = now
    return RowResults(values, failed, errors)


BLOCK = 128
"""Rows evaluated together by an evaluator with a ``many`` method (the pairs' batched
kernel). Blocks are aligned to multiples of BLOCK in the design's row numbers, so a
row's block does not depend on the chunk boundaries (the kernel is batch-invariant
anyway: this only keeps the batches' memory bounded)."""


def _blocks(rows: range, size: int) -> list[list[int]]:
    """``rows`` in consecutive blocks of at most ``size``, split at multiples of size."""
    out, block = [], []
    for row in rows:
        if block and row % size == 0:
            out.append(block)
            block = []
        block.append(row)
    if block:
        out.append(block)
    return out


def rows_dataset(
    name: str,
    study: Study,
    design: xr.Dataset,
    rows: range,
    result: RowResults,
    columns: Mapping[str, Column],
    *,
    coords: Mapping[str, Any] | None = None,
) -> xr.Dataset:
    """The chunk dataset over ``sample``: columns, failure record and factor values."""
    data = {
        k: (("sample", *c.dims), result.values[k], dict(c.attrs))
        for k, c in columns.items()
    }
    data["failed"] = ("sample", result.failed, cf("evaluation failed (1 = yes)"))
    data["error"] = (
        "sample",
        np.array(result.errors, dtype=str),
        cf("error message of a failed evaluation"),
    )
    for p in study.factor_names():
        data[p] = ("sample", design[p].values[list(rows)], design[p].attrs)
    return xr.Dataset(
        data,
        coords={"sample": np.asarray(list(rows)), **(coords or {})},
        attrs={"study": name, "bdpd_version": __version__},
    )


# --------------------------------------------------------------------------- pairs


def ishigami(
    x1: float, x2: float, x3: float, *, a: float = 7.0, b: float = 0.1
) -> float:
    """Ishigami function (test hook for the Sobol pipeline; Ishigami & Homma 1990)."""
    return math.sin(x1) + a * math.sin(x2) ** 2 + b * x3**4 * math.sin(x1)


def pair_columns(outputs: tuple[str, ...]) -> dict[str, Column]:
    """Per-row variables of a pair (or Ishigami) study chunk."""
    curve = {"dims": ("x",), "shape": (GRID_POINTS,)}
    return {
        **{o: Column(cf(o, output_units(o), allow_missing=True)) for o in outputs},
        "bdpd": Column(
            cf("BDPD (monitoring - baseline AP)", "m", allow_missing=True), **curve
        ),
        "bdpd_true": Column(
            cf(
                "true difference of bridge displacement under the wheel",
                "m",
                allow_missing=True,
            ),
            **curve,
        ),
        "position": Column(
            cf("transverse wheel position of the pass", "m", allow_missing=True),
            dims=("pass",),
            shape=(len(PASSES),),
        ),
        "span": Column(cf("bridge span", "m", allow_missing=True)),
        "contact_lost": Column(
            cf("tyre lost contact in a pass (1 = yes)"), dtype=np.int8
        ),
    }


def _plain(value: Any) -> Any:
    """A design value as a Python scalar."""
    return value.item() if isinstance(value, np.generic) else value


def _set(scenario: dict, path: str, value: Any) -> None:
    section, key = path.split(".")
    scenario.setdefault(section, {})[key] = _plain(value)


def pair_evaluator(
    name: str, study: Study, defaults: Mapping, design: xr.Dataset, *, seed: int
) -> Callable[[int], dict[str, Any]]:
    """``row -> values`` of :func:`bdpd.scenario.run_pair` (or the Ishigami hook)."""
    if study.model == "ishigami":
        return lambda row: {
            "ishigami": ishigami(
                *(float(design[p].values[row]) for p in ISHIGAMI_FACTORS)
            )
        }
    names = study.factor_names()
    base = study_scenario(defaults, study)
    cache = ModelCache()
    carpet = study_carpet(name, study, defaults, design, seed=seed)

    columns = {p: design[p].values for p in names}
    try:  # resolved once; each row then checks only its factor values
        resolved = resolve(base)
    except ValueError:  # the base is valid only with the rows' values: in full
        resolved = None

    def scenario(row: int) -> dict:
        if resolved is not None:
            return resolve_changes(
                resolved, {p: _plain(columns[p][row]) for p in names}
            )
        s = {k: dict(v) for k, v in base.items()}
        for p in names:
            _set(s, p, columns[p][row])
        return resolve(s)

    def values(res) -> dict[str, Any]:
        return {
            **{o: res.outputs[o] for o in study.outputs},
            "bdpd": res.bdpd,
            "bdpd_true": res.bdpd_true,
            "position": res.positions,
            "span": res.x[-1],
            "contact_lost": res.contact_lost,
        }

    def evaluate(row: int) -> dict[str, Any]:
        res = run_pair(
            scenario(row),
            seed=pair_seed(seed, name, row, study.realisations),
            carpet=carpet,
            cache=cache,
            resolved=True,
        )
        return values(res)

    def many(rows: list[int]) -> list:
        """Rows as one batch (:func:`bdpd.scenario.run_pairs`): values or the error."""
        out: list = [None] * len(rows)
        todo, scenarios = [], []
        for i, row in enumerate(rows):
            try:
                scenarios.append(scenario(row))
                todo.append(i)
            except ROW_ERRORS as err:
                out[i] = err
        results = run_pairs(
            scenarios,
            seeds=[pair_seed(seed, name, rows[i], study.realisations) for i in todo],
            carpet=carpet,
            cache=cache,
            resolved=True,
            errors=ROW_ERRORS,
        )
        for i, r in zip(todo, results, strict=True):
            out[i] = r if isinstance(r, BaseException) else values(r)
        return out

    evaluate.many = many
    return evaluate


def evaluate_rows(
    name: str,
    study: StudyLike,
    defaults: Mapping,
    design: xr.Dataset,
    rows: range,
    *,
    seed: int,
    log: Callable[[str], None] = print,
    every: float = 5.0,
) -> xr.Dataset:
    """Evaluate design rows ``rows``; returns a dataset over ``sample``.

    Each row runs :func:`bdpd.scenario.run_pair` (or the Ishigami test function) on
    the study scenario with the row's factor values; detection designs run campaigns
    (:func:`evaluate_detection_rows`). A row that fails gets NaN outputs,
    ``failed = 1`` and its error message; the analyses refuse such a dataset.
    Progress (rows done / total, rate) goes to ``log`` every ``every`` s.
    """
    spec = as_study(study, name=name)
    if isinstance(spec, DetectionStudy):
        return evaluate_detection_rows(
            name, spec, defaults, design, rows, seed=seed, log=log, every=every
        )
    columns = pair_columns(spec.outputs)
    result = run_rows(
        rows,
        pair_evaluator(name, spec, defaults, design, seed=seed),
        columns,
        title=f"study {name}: evaluating rows",
        log=log,
        every=every,
    )
    x = (
        "x",
        np.linspace(0.0, 1.0, GRID_POINTS),
        cf("position along the span, x / L", "1"),
    )
    return rows_dataset(
        name,
        spec,
        design,
        rows,
        result,
        columns,
        coords={"x": x, "pass": list(PASSES)},
    )


def study_carpet(
    name: str, study: StudyLike, defaults: Mapping, design: xr.Dataset, *, seed: int
) -> Carpet | None:
    """The road carpet every pair of study ``name`` runs on (common random numbers).

    Drawn from the study's road stream of the root ``seed``, over the longest span and
    approach of its design (the design table or the gathered samples).
    """
    base = study_scenario(defaults, as_study(study, name=name))
    return _scenario_carpet(
        resolve(carpet_scenario(base, study, design)),
        seed=stream_seed(seed, name, Stream.ROAD),
    )


def carpet_scenario(base: dict, study: StudyLike, design: xr.Dataset) -> dict:
    """Scenario that fixes the study's carpet: the longest span, approach and run-out
    of the design."""
    s = {k: dict(v) for k, v in base.items()}
    for path in ("bridge.span", "road.approach", "road.exit"):
        if path in design:
            section, key = path.split(".")
            s[section][key] = float(np.max(design[path].values))
    if "bridge.supports" in design:  # the longest support layout of the design
        layouts = [
            parameters.check(
                parameters.param("bridge.supports"),
                v.item() if isinstance(v, np.generic) else v,
            )
            for v in design["bridge.supports"].values
        ]
        bridge = s.setdefault("bridge", {})
        span = bridge.get("span", parameters.default("bridge.span"))
        bridge["supports"] = max(layouts, key=lambda v: span if v is None else v[-1])
    vehicle_paths = [p for p in ("vehicle.model", "vehicle.file") if p in design]
    if vehicle_paths:  # the longest wheelbase of the design's vehicles
        rows = {
            tuple(str(design[p].values[i]) for p in vehicle_paths)
            for i in range(design.sizes[design[vehicle_paths[0]].dims[0]])
        }
        trials = []
        for row in sorted(rows):
            trial = {k: dict(v) for k, v in s.items()}
            for p, value in zip(vehicle_paths, row, strict=True):
                trial.setdefault("vehicle", {})[p.split(".")[1]] = value
            trials.append((wheelbase(resolve(trial)), trial))
        s = max(trials, key=lambda t: t[0])[1]
    return s


# --------------------------------------------------------------------------- campaigns


def campaign_evaluator(
    name: str,
    study: DetectionStudy,
    defaults: Mapping,
    design: xr.Dataset,
    *,
    seed: int,
) -> Callable[[int], dict[str, Any]]:
    """``row -> campaign BDPD`` of one campaign (:func:`bdpd.detection.campaign_bdpd`).

    The forward passes of each crack depth, position and road along the carpet's grid
    lines are computed once per job and reused by every campaign
    (:class:`bdpd.detection.TrackResponses`). Road ``k`` of ``roads`` is drawn from
    the study's road stream (road 0: the stream itself, as with one road).
    """
    from bdpd.detection import (
        LEAD_IN_ROADS,
        BridgeMixture,
        LeadInBank,
        TrackResponses,
        bdpd_peak,
        bridge_draws,
        campaign,
        lagrange_weights,
        multiplier_nodes,
        positioning,
    )
    from bdpd.scenario import axle_spacing, true_vehicle
    from bdpd.study.seeds import child_seed

    base = resolve(study_scenario(defaults, study))
    if base["bridge"]["model"] != "beam":
        raise StudyError(f"studies.{name}: detection designs run on beam bridges")
    cache = ModelCache(max_size=len(study.depths) + 2)
    road_stream = stream_seed(seed, name, Stream.ROAD)
    carpets = [
        _scenario_carpet(
            base, seed=road_stream if k == 0 else child_seed(road_stream, k)
        )
        for k in range(study.roads)
    ]
    vehicle = true_vehicle(base)
    spacing = axle_spacing(base)  # None: the quarter car
    unc = study.uncertainty
    nodes = (multiplier_nodes(unc.bridge_stiffness), multiplier_nodes(unc.bridge_mass))
    lead_in = base["road"]["lead_in"]
    lead_roads = []
    if lead_in > 0:
        from bdpd.scenario import lead_in_road

        lead_roads = [
            lead_in_road(base, seed=child_seed(road_stream, 0, j))
            for j in range(LEAD_IN_ROADS)
        ]
        if lead_roads[0] is None:  # smooth road: a lead-in changes nothing
            lead_roads = []
    responses: dict[tuple, TrackResponses] = {}

    def track_responses(
        depth: float, at: float, road: int, stiffness: float, mass: float
    ) -> TrackResponses:
        key = (depth, at if depth > 0 else None, road, stiffness, mass)
        if key not in responses:
            s = {k: dict(v) for k, v in base.items()}
            s["damage"]["depth"] = depth
            s["damage"]["at"] = at
            s["bridge"]["youngs_modulus"] *= stiffness  # the true bridge
            s["bridge"]["density"] *= mass
            cross = cache.crossing(
                s, damaged=depth > 0, track=None, axle_spacing=spacing
            )
            lead = None
            if lead_roads:
                longer = {k: dict(v) for k, v in s.items()}
                longer["road"]["approach"] += lead_in
                lead = LeadInBank(
                    build_crossing(longer, damaged=depth > 0, track=None),
                    vehicle,
                    base["solver"]["method"],
                    base["solver"]["tol"],
                    lead_roads,
                    -s["road"]["approach"],
                    cross.x,
                )
            responses[key] = TrackResponses(
                cross,
                vehicle,
                carpets[road],
                base["solver"]["method"],
                base["solver"]["tol"],
                lead,
            )
        return responses[key]

    def state(depth: float, at: float, road: int, mult: np.ndarray) -> BridgeMixture:
        w_e = lagrange_weights(nodes[0], mult[0])
        w_m = lagrange_weights(nodes[1], mult[1])
        return BridgeMixture(
            tuple(
                track_responses(depth, at, road, e, m)
                for e in nodes[0]
                for m in nodes[1]
            ),
            np.outer(w_e, w_m).ravel(),
        )

    positioned = positioning(base)
    depth_col = design["damage.depth"].values
    passes_col = design["passes"].values
    road_col = design["road"].values
    at_col = (
        design["damage.at"].values
        if "damage.at" in design
        else np.full(depth_col.size, float(base["damage"]["at"]))
    )

    def evaluate(row: int) -> dict[str, Any]:
        depth, at, road = float(depth_col[row]), float(at_col[row]), int(road_col[row])
        row_seed = pair_seed(seed, name, row, "per_sample")
        mult = bridge_draws(unc, child_seed(row_seed, 3))  # after the 3 campaign draws
        result = campaign(
            base,
            healthy=state(0.0, at, road, mult[0]),
            current=state(depth, at, road, mult[1]),
            passes=int(passes_col[row]),
            uncertainty=unc,
            seed=row_seed,
            lead_roads=len(lead_roads),
        )
        curve = result.bdpd
        out = {
            "bdpd": curve,
            "bdpd_peak": float(bdpd_peak(curve[None])[0]),
            "crack_at": at,
            "bridge_stiffness": mult[:, 0],
            "bridge_mass": mult[:, 1],
        }
        if positioned:
            out.update(_positioning_values(result))
        return out

    return evaluate


def _positioning_values(result) -> dict[str, Any]:
    """Per-campaign positioning columns (:func:`positioning_columns`) of a
    :class:`bdpd.detection.Campaign`."""
    e, k = result.chainage
    out = {
        "chainage_error_rms": np.sqrt(np.mean(e**2, axis=1)),
        "chainage_scale_rms": np.sqrt(np.mean(k**2, axis=1)),
    }
    regs = result.registrations
    if regs is not None:
        out["registration_dropped"] = result.dropped().astype(float)
        # the shift error relative to the reference: truth e - e_ref (k = 0)
        err = [
            [
                r.shift - (e[s, j] - e[0, 0])
                for j, r in enumerate(rs)
                if not r.flagged and (s, j) != (0, 0)
            ]
            for s, rs in enumerate(regs)
        ]
        out["registration_shift_error_rms"] = np.array(
            [np.sqrt(np.mean(np.square(v))) if v else np.nan for v in err]
        )
    return out


def positioning_columns(registration: bool) -> dict[str, Column]:
    """Columns of a detection chunk with positioning errors (TRUTH, not seen by any
    detector) and, with registration, what it did."""
    cols = {
        "chainage_error_rms": Column(
            cf(
                "TRUE rms positioning offset e of the state's passes (truth)",
                "m",
                allow_missing=True,
            ),
            dims=("state",),
            shape=(2,),
        ),
        "chainage_scale_rms": Column(
            cf(
                "TRUE rms positioning scale error k of the state's passes (truth)",
                "1",
                allow_missing=True,
            ),
            dims=("state",),
            shape=(2,),
        ),
    }
    if registration:
        cols["registration_dropped"] = Column(
            cf(
                "passes of the state left out: registration ambiguous (flagged)",
                "1",
                allow_missing=True,
            ),
            dims=("state",),
            shape=(2,),
        )
        cols["registration_shift_error_rms"] = Column(
            cf(
                "rms error of the registered shifts against the truth e - e_ref "
                "(the state's registered passes but the reference; NaN: none)",
                "m",
                allow_missing=True,
            ),
            dims=("state",),
            shape=(2,),
        )
    return cols


def evaluate_detection_rows(
    name: str,
    study: StudyLike,
    defaults: Mapping,
    design: xr.Dataset,
    rows: range,
    *,
    seed: int,
    log: Callable[[str], None] = print,
    every: float = 5.0,
) -> xr.Dataset:
    """Campaign damage indices for rows of a detection design (see :mod:`bdpd.detection`).

    Failed campaigns are recorded like failed pairs (NaN, ``failed``, ``error``).
    """
    from bdpd.detection import positioning

    spec = as_study(study, name=name)
    columns = detection_columns()
    base = resolve(study_scenario(defaults, spec))
    if positioning(base):
        columns |= positioning_columns(base["measurement"]["registration"] != "none")
    result = run_rows(
        rows,
        campaign_evaluator(name, spec, defaults, design, seed=seed),
        columns,
        title=f"study {name}: evaluating campaigns",
        log=log,
        every=every,
    )
    x = (
        "x",
        np.linspace(0.0, 1.0, GRID_POINTS),
        cf("position along the span, x / L", "1"),
    )
    return rows_dataset(
        name,
        spec,
        design,
        rows,
        result,
        columns,
        coords={"x": x, "state": ["healthy", "current"]},
    )


def detection_columns() -> dict[str, Column]:
    """Per-campaign variables of a detection chunk: the BDPD and the truth."""
    return {
        "bdpd": Column(
            cf(
                "campaign BDPD (mean monitoring - mean baseline AP)",
                "m",
                allow_missing=True,
            ),
            dims=("x",),
            shape=(GRID_POINTS,),
        ),
        "bdpd_peak": Column(cf("max |BDPD| of the campaign", "m", allow_missing=True)),
        "bridge_stiffness": Column(
            cf(
                "TRUE bridge EI over the nominal model's per state (truth)",
                "1",
                allow_missing=True,
            ),
            dims=("state",),
            shape=(2,),
        ),
        "bridge_mass": Column(
            cf(
                "TRUE bridge mass over the nominal model's per state (truth)",
                "1",
                allow_missing=True,
            ),
            dims=("state",),
            shape=(2,),
        ),
        "crack_at": Column(
            cf(
                "TRUE crack position, fraction of the span (truth, not seen by the "
                "blind detectors)",
                "1",
                allow_missing=True,
            )
        ),
    }
