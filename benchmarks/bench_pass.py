"""Benchmark: one forward pass + apparent profile for the paper case.

10 m beam (Table 2), 100 elements, 3 % Rayleigh damping, ISO 8608 class A road,
100 m approach, 25 m/s, dt = 1 ms (4401 samples). Reports medians of repeated runs:

* setup: FE assembly, eigen-analysis (all modes) and the crossing's influence matrices;
* pass: VBI + inversion with the model reused, for each solver.

Usage: ``python benchmarks/bench_pass.py [--repeat 21] [--json]``. Timings are not
asserted anywhere in the tests.
"""

import argparse
import json
import os
import platform

from _timing import median_ms

from bdpd.inversion import apparent_profile
from bdpd.road import iso8608_profile
from bdpd.simulation import beam_bridge
from bdpd.vbi import crossing, simulate_pass
from bdpd.vehicle import QuarterCar


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=21)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()

    car = QuarterCar()
    road = iso8608_profile(-101.0, 11.0, road_class="A", seed=1)
    setup_model = median_ms(lambda: beam_bridge(span=10), args.repeat)
    bridge = beam_bridge(span=10)
    setup_crossing = median_ms(lambda: crossing(bridge), args.repeat)
    cross = crossing(bridge)

    def one_pass(solver):
        res = simulate_pass(cross, car, road, solver=solver)
        apparent_profile(
            res.body_acceleration,
            res.axle_acceleration,
            vehicle=car,
            dt=cross.dt,
            true_state=res.initial_state,
        )

    result = {
        "case": "10 m beam, 100 elements, ISO A, 100 m approach, 25 m/s, dt 1 ms",
        "samples": int(cross.steps),
        "modes": int(bridge.omega.size),
        "setup_model_ms": setup_model,
        "setup_crossing_ms": setup_crossing,
        "setup_total_ms": setup_model + setup_crossing,
        "pass_coupled_ms": median_ms(lambda: one_pass("coupled"), args.repeat),
        "pass_iterative_ms": median_ms(lambda: one_pass("iterative"), args.repeat),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for k, v in result.items():
            print(f"{k:20s} {v:.2f}" if isinstance(v, float) else f"{k:20s} {v}")


if __name__ == "__main__":
    main()
