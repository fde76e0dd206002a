"""Benchmark: a damaged beam bridge and its wheel path for a new crack depth (issue 12
item 1), as the batched path of a ``sobol_main`` job gets them.

Times, as medians of CPU time (``time.process_time``) over ``--depths`` new depths
(each measured once, never a depth seen before), with the load average:

* ``new_depth``: :meth:`bdpd.scenario.ModelCache.path` for a new depth of a crack whose
  family is prepared (what a Saltelli row with a new depth costs);
* ``full_build``: the reference it replaces, :func:`bdpd.scenario.build_bridge` +
  :func:`bdpd.vbi.batch.static_flexibility` + :func:`bdpd.vbi.batch.modal_path`;
* its parts: the FE model (``K0 - loss T``), the modes
  (:meth:`bdpd.modal.StiffnessFamily.solve`), ``K_d^-1`` (block inverse), the rest
  (damping, static flexibility, path);
* ``family``: preparing the crack's family once (reduced basis: four dense
  eigen-analyses; the crack's blocks of ``K0``).

Usage: ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_damage.py [--depths 200]``
(the workflow runs every job with one BLAS thread).
"""

import argparse
import json
import os
import platform
import statistics
import time
from pathlib import Path

import yaml

from bdpd.cracked_bridge import cracked_bridges
from bdpd.scenario import (
    ModelCache,
    _crack,
    _path_keywords,
    build_bridge,
    resolve,
)
from bdpd.study.parse import as_study, study_scenario
from bdpd.vbi.batch import modal_path, static_flexibility

REPO = Path(__file__).resolve().parents[1]


def _median_ms(fn, args) -> float:
    fn(args[0])
    ts = []
    for a in args[1:]:
        c0 = time.process_time()
        fn(a)
        ts.append(time.process_time() - c0)
    return round(1e3 * statistics.median(ts), 3)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--depths", type=int, default=200)
    args = parser.parse_args()
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    beam = resolve(
        study_scenario(
            cfg["defaults"], as_study(cfg["studies"]["sobol_main"], name="sobol_main")
        )
    )
    n = args.depths
    # distinct depths in (0, 0.5), a new one for every call
    fresh = iter(0.5 * (k + 0.5) / (8 * n) for k in range(8 * n))

    def scenario(depth):
        s = {k: dict(v) for k, v in beam.items()}
        s["damage"]["depth"] = depth
        return s

    load0 = os.getloadavg()[0]
    cache = ModelCache()
    c0 = time.process_time()
    cache.path(scenario(next(fresh)), damaged=True, y=0.0)  # prepares the family
    first = time.process_time() - c0
    family = cache.cracked(beam)
    out = {
        "new_depth": _median_ms(
            lambda s: cache.path(s, damaged=True, y=0.0),
            [scenario(next(fresh)) for _ in range(n)],
        ),
        "full_build": _median_ms(
            lambda s: modal_path(
                b := build_bridge(s, damaged=True),
                **_path_keywords(s),
                flexibility=static_flexibility(b),
            ),
            [scenario(next(fresh)) for _ in range(max(20, n // 5))],
        ),
        "parts": {
            "fe_model": _median_ms(family.fe, [next(fresh) for _ in range(n)]),
            "modes": _median_ms(
                lambda d: family.family.solve(1 - (1 - d) ** 3),
                [next(fresh) for _ in range(n)],
            ),
            "stiffness_inverse": _median_ms(
                family.stiffness_inverse, [next(fresh) for _ in range(n)]
            ),
        },
        "first_depth_with_family_ms": round(1e3 * first, 1),
    }
    healthy, _ = cache.bridge(beam, damaged=False)
    c0 = time.process_time()
    cracked_bridges(healthy, _crack(beam, depth=0.5))
    out["family_ms"] = round(1e3 * (time.process_time() - c0), 1)
    out["load_average"] = round(0.5 * (load0 + os.getloadavg()[0]), 1)
    out["machine"] = (
        f"{platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, OPENBLAS_NUM_THREADS="
        f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"
    )
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
