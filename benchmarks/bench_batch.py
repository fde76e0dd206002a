"""Benchmark: pairs per second inside an evaluation job, batched (issue 12).

Evaluates rows of the shipped config's studies exactly as an evaluation job does
(the evaluator of :func:`bdpd.study.evaluate_rows`, block by block, on the study's
design table, one core), after the job's set-up (the evaluator and its first block,
which builds the healthy crossing and the crack's family; its CPU time is reported
apart), and reports per study the wall rate and the CPU rate (``time.process_time``, less sensitive to other jobs
on a shared machine) with the load average during the run:

* ``sobol_main``: beam with wander, 60 dB-class noise, truck errors and a new crack
  depth per Saltelli base sample (every pass on its own track);
* ``sobol_main_fixed_depth``: the same rows at one crack depth (the pass cost alone);
* ``sobol_main_drift``: the ``sobol_main`` rows with ``inversion.drift_removal:
  approach`` (batched since the drift step runs in ``run_pairs``);
* ``paper_wander``: the 10 m plate (20 x 10 elements, 20 modes), each pass at its own
  transverse position.

Also the cost of the parts: a damaged beam bridge for a new depth (FE model, modes,
static flexibility, wheel path, from the crack's family prepared once; more in
``bench_damage.py``), a plate path at a new transverse position, and one forward pass
of the compiled quarter-car kernel (a batch of 128 passes of 4401 samples over the
beam's 20-mode path, per pass); and, in a fresh process with numba's cache warm, the
import of numba and the first kernel calls (``numba_start_s``).

Usage: ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_batch.py [--rows 512]
[--json]`` (the workflow runs every job with one BLAS thread).
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from bdpd.scenario import ModelCache, resolve
from bdpd.study import design_table
from bdpd.study.evaluate import BLOCK, pair_columns, pair_evaluator, run_rows
from bdpd.study.parse import as_study, study_scenario
from bdpd.vbi.batch import simulate_batch
from bdpd.vehicle import QuarterCar

REPO = Path(__file__).resolve().parents[1]


def _rate(name, study, defaults, design, rows, seed):
    """Rows per second of an evaluation job's evaluator after its set-up: the
    evaluator (carpet, model cache) is made once, its first block of rows (the
    healthy crossing, the crack's family) is run untimed, then the next ``rows`` rows
    are timed (and, separately, the set-up; a design of fewer than ``BLOCK + rows``
    rows gets a shorter first block)."""
    spec = as_study(study, name=name)
    c0 = time.process_time()
    evaluate = pair_evaluator(name, spec, defaults, design, seed=seed)
    size = design.sizes["sample"]
    first = max(1, min(BLOCK, size - rows))  # a small design: a shorter first block
    evaluate.many(list(range(first)))
    setup = time.process_time() - c0
    n = min(rows, size - first)
    columns = pair_columns(spec.outputs)
    load0 = os.getloadavg()[0]
    t0, c0 = time.perf_counter(), time.process_time()
    run_rows(range(first, first + n), evaluate, columns, title=name, log=lambda m: None)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {
        "rows": n,
        "pairs_per_s_wall": round(n / wall, 1),
        "pairs_per_s_cpu": round(n / cpu, 1),
        "ms_per_pair_cpu": round(1e3 * cpu / n, 2),
        "setup_and_first_block_s_cpu": round(setup, 3),
        "load_average": round(0.5 * (load0 + os.getloadavg()[0]), 1),
    }


def _median_ms(fn, repeat=5):
    fn()
    ts = []
    for _ in range(repeat):
        c0 = time.process_time()
        fn()
        ts.append(time.process_time() - c0)
    return round(1e3 * statistics.median(ts), 2)


START = """
import time
t0 = time.perf_counter()
import numba
t1 = time.perf_counter()
from bdpd.scenario import run_pair
s = {"bridge": {"elements": 40, "modes": 20}, "road": {"approach": 20.0}}
t2 = time.perf_counter()
run_pair(s, seed=1)
t3 = time.perf_counter()
run_pair(s, seed=2)
t4 = time.perf_counter()
print(t1 - t0, (t3 - t2) - (t4 - t3))
"""


def _numba_start() -> dict:
    """Import of numba and the first kernel calls' extra cost (a first run_pair less a
    second one) in a fresh process, the cache warmed by this process."""
    out = subprocess.run(
        [sys.executable, "-c", START], capture_output=True, text=True, check=True
    ).stdout.split()
    return {
        "import_numba": round(float(out[0]), 3),
        "first_calls": round(float(out[1]), 3),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=512)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    defaults, seed = cfg["defaults"], cfg["seed"]
    studies = cfg["studies"]
    result = {}
    sobol = studies["sobol_main"]
    fixed = {
        **sobol,
        "damage": {"depth": 0.2},
        "factors": {k: v for k, v in sobol["factors"].items() if k != "damage.depth"},
    }
    for name, study, rows in (
        ("sobol_main", sobol, args.rows),
        ("sobol_main_fixed_depth", fixed, args.rows),
        ("sobol_main_drift", studies["sobol_main_drift"], args.rows),
        ("paper_wander", studies["paper_wander"], min(args.rows, 50)),
    ):
        design = design_table(name, study, seed=seed)
        result[name] = _rate(name, study, defaults, design, rows, seed)

    # parts: a damaged beam bridge and a plate path at a new position
    beam = resolve(study_scenario(defaults, as_study(sobol, name="sobol_main")))
    depths = iter(0.01 + 0.4 * k / 1000 for k in range(1000))
    beams = ModelCache()  # as in a job: the crack's family is prepared once

    def damaged_beam():
        s = {k: dict(v) for k, v in beam.items()}
        s["damage"]["depth"] = next(depths)
        beams.path(s, damaged=True, y=0.0)

    plate = resolve(
        study_scenario(defaults, as_study(studies["paper_wander"], name="paper_wander"))
    )
    cache = ModelCache()
    cache.path(plate, damaged=True, y=1.0)
    tracks = iter(0.5 + 2.0 * k / 1000 for k in range(1000))
    path = ModelCache().path(beam, damaged=False, y=0.0)
    roads = 1e-3 * np.random.default_rng(0).standard_normal((128, path.steps))
    cars = [QuarterCar()] * 128
    result["parts_ms_cpu"] = {
        "damaged_beam_bridge_and_path": _median_ms(damaged_beam),
        "plate_path_at_new_track": _median_ms(
            lambda: cache.path(plate, damaged=True, y=next(tracks))
        ),
        "forward_pass_compiled_kernel": round(
            _median_ms(lambda: simulate_batch([path] * 128, cars, roads)) / 128, 3
        ),
    }
    result["numba_start_s"] = _numba_start()
    result["machine"] = (
        f"{platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, OPENBLAS_NUM_THREADS="
        f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"
    )
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
