"""Resources each job asks a cluster scheduler for (README: "Running on a SLURM cluster").

Every job is one core (``threads: 1``); ``runtime`` [min] and ``mem_mb`` scale with the
work: rows per chunk x the cost of one evaluation, for the study's costliest design
point (longest span and approach, slowest vehicle, finest time step and mesh). Costs
are seconds on one x86_64 core, measured while other jobs shared the machine, then
multiplied by :data:`RUNTIME_SAFETY`: SLURM kills a job that outlives its runtime,
while a generous runtime only delays backfilling a little.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import NamedTuple

from bdpd.scenario import CROSSING_KEYS, GRID_POINTS, resolve
from bdpd.study.analysis.detection import SIZING_DEPTHS
from bdpd.study.parse import as_study, study_scenario
from bdpd.study.spec import (
    DAMAGE_AT_STEP,
    CartesianStudy,
    DetectionStudy,
    SobolStudy,
    Study,
    StudyLike,
)

JOB_START_S = 20.0
"""Start-up of a job [s]: Python, Snakemake and bdpd imports, reading the inputs."""
PAIR_S = 0.004
"""One pair of passes [s] (beam, or plate with 20 modes) over :data:`REF_STEPS`, in
the batched, compiled kernels (:func:`bdpd.scenario.run_pairs`): measured 1.5 ms of
CPU per pair at one crack depth by ``benchmarks/bench_batch.py`` on a quiet machine
(4.8 ms with the numpy kernel), more on a busy one."""
REF_STEPS = 4400
"""Time steps of the reference pass: (100 m approach + 10 m span) / (25 m/s x 1 ms)."""
CROSSING_S = {"beam": 0.015, "plate": 7.0}
"""Building one bridge [s] (FE model, modes, static flexibility: no influence matrix
in the batched kernel): a beam of 100 elements (measured 5.6-7 ms of CPU), a plate of
100 x 10 elements."""
CRACKED_BEAM_S = 0.004
"""A cracked beam for a new depth from its crack's family [s]
(:mod:`bdpd.cracked_bridge`; 100 elements: measured 2.3 ms of CPU by
``benchmarks/bench_damage.py``)."""
CRACK_FAMILY_S = 0.05
"""Preparing a crack's family once per job [s] (measured 18-28 ms of CPU)."""
PLATE_PATH_S = 0.004
"""Sampling a plate's modes along a new wheel track [s] (20 x 10 elements: measured
2.3-3.6 ms of CPU), per pass of a plate study."""
BATCH_MB = 150.0
"""Memory of one block of rows in the batched kernel (:data:`bdpd.study.evaluate.BLOCK`
rows, two passes of 4401 samples each) [MB]."""
RUNTIME_SAFETY = 3.0
"""Factor on the estimated runtime."""
MIN_RUNTIME = 5
"""Smallest runtime a job asks for [min]."""
BASE_MB = 500.0
"""Memory of a job before any crossing [MB]. Measured peaks: a beam job 185 MB (10 m)
to 360 MB (30 m), a plate job 2.1 GB, almost all of it the crossings it keeps."""
CACHED_CROSSINGS = 8
"""Crossings a job keeps (:class:`bdpd.scenario.ModelCache`, at most 8)."""
PLATE_CROSSING_MB = 250.0
"""Memory of one plate crossing of 100 x 10 elements over :data:`REF_STEPS` [MB]."""
MEM_SAFETY = 1.5
"""Factor on the estimated memory."""
MIN_MEM_MB = 1000
"""Smallest memory a job asks for [MB]."""
ISHIGAMI_ROW_S = 1e-4
"""One evaluation of the Ishigami test function [s]."""
DETECTION_PASS_FRACTION = 0.25
"""Cost of one pass of a detection campaign relative to a pair (the forward passes
are cached per grid line: a campaign pass is an interpolation, noise and inversion)."""
GATHER_ROW_S = 5e-3
"""Gathering, summarising or plotting one row [s]."""
RESAMPLE_ROW_S = 2e-6
"""One bootstrap resample of one row of a Sobol analysis [s]."""


class EvaluationCost(NamedTuple):
    """Estimated cost of one evaluation job of a study."""

    setup_s: float
    """Job start and the crossings built before the first row [s]."""
    per_row_s: float
    """One design row [s]."""
    mem_mb: float
    """Peak memory [MB]."""
    bridge_s: float = 0.0
    """The part of ``per_row_s`` that builds the bridges a row cannot reuse [s]."""
    designs: int | None = None
    """Distinct bridge-defining level combinations of a Cartesian design (its rows
    repeat them: replicates, other factors), whose bridges a job builds once each;
    None when every row may define its own bridge."""


def distinct_bridges(study: Study) -> int | None:
    """Distinct combinations of the bridge-defining levels of a Cartesian design
    (None for sampled designs, whose factors are continuous)."""
    if not isinstance(study, CartesianStudy):
        return None
    count = 1
    for path, values in study.levels.items():
        if path.startswith(CROSSING_KEYS):
            count *= len(values)
    return count


def extreme(study: Study, base: Mapping, path: str, pick: Callable) -> float:
    """Largest/smallest (``pick`` = max/min) value of a scenario key over a design.

    Its levels, or the bounds of its factor's distribution, else the base value.
    """
    section, key = path.split(".", 1)
    values = [base[section][key]]
    if isinstance(study, CartesianStudy) and path in study.levels:
        values = study.levels[path]
    elif path in getattr(study, "factors", {}):
        values = study.factors[path].bounds() or values
    numbers = [float(v) for v in values if isinstance(v, int | float)]
    return pick(numbers) if numbers else float(base[section][key])


def crossings_rebuilt(study: Study, model: str) -> int:
    """Bridges a row builds anew: 0 if no varied factor changes the bridge model,
    1 if only the damage varies (the healthy bridge is reused), else 2. A plate's
    wheel track (:data:`bdpd.scenario.PLATE_TRACK_KEYS`) changes only the path."""
    varied = [p for p in study.factor_names() if p.startswith(CROSSING_KEYS)]
    if not varied:
        return 0
    if all(p.startswith("damage.") for p in varied):
        return 1
    return 2


class UnitCosts(NamedTuple):
    """Costs of a study's costliest design point, on one core."""

    pair_s: float
    """One pair of passes, with the sampling of its wheel paths [s]."""
    crossing_s: float
    """Building one bridge [s]."""
    crossing_mb: float
    """Memory of one cached bridge crossing [MB]."""
    steps: float
    """Time steps of a pass."""
    model: str
    """The bridge model, ``beam`` or ``plate``."""


def unit_costs(study: Study, defaults: Mapping) -> UnitCosts:
    """Pair, bridge build and crossing memory at the study's costliest design point
    (longest span and approach, slowest vehicle, finest time step and mesh)."""
    base = resolve(study_scenario(defaults, study))
    model = base["bridge"]["model"]
    span = extreme(study, base, "bridge.span", max)
    speed = extreme(study, base, "vehicle.speed", min)
    dt = extreme(study, base, "measurement.dt", min)
    steps = (extreme(study, base, "road.approach", max) + span) / (speed * dt)
    on_bridge = span / (speed * dt)
    elements = extreme(study, base, "bridge.elements", max)
    if model == "beam":
        crossing_s = CROSSING_S["beam"] * (elements / 100) ** 3
        crossing_mb = 2 * 8 * on_bridge**2 / 1e6  # influence matrices (iterative)
        path_s = 0.0
    else:
        size = elements * extreme(study, base, "bridge.elements_y", max) / 1000
        crossing_s = CROSSING_S["plate"] * size
        crossing_mb = PLATE_CROSSING_MB * size * max(1.0, steps / REF_STEPS)
        path_s = 2 * PLATE_PATH_S * size / 0.2 * on_bridge / 400
    return UnitCosts(
        PAIR_S * steps / REF_STEPS + path_s, crossing_s, crossing_mb, steps, model
    )


def evaluation_cost(study: StudyLike, defaults: Mapping) -> EvaluationCost:
    """(setup [s], per row [s], peak memory [MB]) of one evaluation job of a study."""
    study = as_study(study)
    if study.model == "ishigami":
        return EvaluationCost(JOB_START_S, ISHIGAMI_ROW_S, BASE_MB)
    unit = unit_costs(study, defaults)
    if isinstance(study, DetectionStudy):
        # crossings for each depth and the signature, then campaigns of passes
        return EvaluationCost(
            JOB_START_S + (len(study.depths) + 2) * unit.crossing_s,
            DETECTION_PASS_FRACTION * unit.pair_s * max(study.passes),
            _job_mb(unit),
        )
    setup = 2 * unit.crossing_s
    varied = {p for p in study.factor_names() if p.startswith(CROSSING_KEYS)}
    if unit.model == "beam" and varied == {"damage.depth"}:
        # a new depth of one crack: from the crack's family, prepared once
        setup += CRACK_FAMILY_S
        bridge = CRACKED_BEAM_S * unit.crossing_s / CROSSING_S["beam"]
    else:
        bridge = crossings_rebuilt(study, unit.model) * unit.crossing_s
    return EvaluationCost(
        JOB_START_S + setup,
        unit.pair_s + bridge,
        _job_mb(unit),
        bridge_s=bridge,
        designs=distinct_bridges(study),
    )


def _job_mb(unit: UnitCosts) -> float:
    """Peak memory of an evaluation job [MB]: a block of rows and the cache."""
    return (
        BASE_MB
        + BATCH_MB * unit.steps / REF_STEPS
        + CACHED_CROSSINGS * unit.crossing_mb
    )


def minutes(seconds: float) -> int:
    """Runtime to ask for [min]: ``seconds`` x :data:`RUNTIME_SAFETY`, >= the minimum."""
    return max(MIN_RUNTIME, math.ceil(RUNTIME_SAFETY * seconds / 60))


def megabytes(mb: float) -> int:
    """Memory to ask for [MB]: ``mb`` x :data:`MEM_SAFETY` in 100 MB steps, >= the
    minimum."""
    return max(MIN_MEM_MB, 100 * math.ceil(MEM_SAFETY * mb / 100))


def evaluate_runtime(study: StudyLike, defaults: Mapping, *, rows: int) -> int:
    """Minutes for one chunk of ``rows`` rows: setup + rows x cost per row, with the
    bridges of a Cartesian design built once per distinct level combination."""
    cost = evaluation_cost(study, defaults)
    bridges = rows if cost.designs is None else min(rows, cost.designs)
    seconds = cost.setup_s + rows * (cost.per_row_s - cost.bridge_s)
    return minutes(seconds + bridges * cost.bridge_s)


def evaluate_mem_mb(study: StudyLike, defaults: Mapping) -> int:
    """Peak memory of one chunk [MB]: the job's cached bridge crossings dominate."""
    return megabytes(evaluation_cost(study, defaults).mem_mb)


def dataset_mb(study: StudyLike) -> float:
    """In-memory size of a study's samples.nc [MB]: two curves and scalars per row."""
    return as_study(study).n_evaluations() * (2 * GRID_POINTS + 32) * 8 / 1e6


def template_signatures(study: DetectionStudy) -> int:
    """Noise-free crack signatures a detection analysis computes: the scan's bank
    (each candidate position at each sizing depth, :data:`SIZING_DEPTHS`) and the
    oracle's (each true crack position)."""
    depths = 1
    if "scan" in study.detectors:
        depths = len(SIZING_DEPTHS) + (study.signature_depth not in SIZING_DEPTHS)
    bank = study.scan.positions * depths
    if "oracle_matched" not in study.detectors:
        return bank
    if isinstance(study.damage_at, tuple):
        low, high = study.damage_at
        return bank + math.floor((high - low) / DAMAGE_AT_STEP + 1e-9) + 1
    return bank + 1


def post_runtime(study: StudyLike, defaults: Mapping | None = None) -> int:
    """Minutes for gathering, analysing or plotting one study (grows with its rows;
    a Sobol bootstrap resamples each output num_resamples times per base size; a
    detection analysis adds its crack signatures, each a damaged bridge and a
    noise-free pair, :func:`template_signatures`, costed on ``defaults``' bridge)."""
    study = as_study(study)
    rows = study.n_evaluations()
    resamples = study.num_resamples if isinstance(study, SobolStudy) else 0
    work = rows * GATHER_ROW_S + rows * resamples * RESAMPLE_ROW_S
    if isinstance(study, DetectionStudy):
        unit = unit_costs(study, defaults or {})
        work += template_signatures(study) * (unit.pair_s + unit.crossing_s)
    return minutes(JOB_START_S + work)


def post_mem_mb(study: StudyLike) -> int:
    """Peak memory of a post-processing job [MB]: a few copies of the samples."""
    return megabytes(BASE_MB + 4 * dataset_mb(study))
