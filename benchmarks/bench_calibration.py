"""Benchmark and Monte Carlo check of ``bdpd.calibration.calibrate``.

Case (as tests/test_calibration.py): the default quarter car (or VBI-2D's half car
with ``--half-car``) starting at rest 25 m before a 40 m stretch of ISO 8608 class A
road (seed 7), 20 m/s, dt = 1 ms, accelerations from bdpd.vbi.rigid_road_pass.

* timing: median wall time of one calibration (60 dB noise, initial guesses off by
  -25/+40/+26 %, registration off by 5 cm and 0.5 %);
* Monte Carlo (``--trials N``): each trial its own noise (60 dB), initial guesses
  (every free property x U(0.7, 1.3)) and registration error (offset U(-0.1, 0.1)
  m, speed x U(0.99, 1.01)), seeds from one root SeedSequence. Reports how many
  converged, the largest relative error of each property, and the rms of the
  z-scores (error / reported standard error; about 1 when the standard errors are
  right). The true tyre damping (0) sits on its bound, so its z-scores are not
  Gaussian and are left out.

Usage: ``python benchmarks/bench_calibration.py [--repeat 5] [--trials 30]
[--half-car] [--json]``. Timings are not asserted anywhere in the tests.
"""

import argparse
import json
import os
import platform

import numpy as np
from _timing import median_ms

from bdpd.calibration import CalibrationError, CalibrationPass, calibrate
from bdpd.noise import add_channel_noise
from bdpd.road import SampledProfile, iso8608_profile
from bdpd.vbi import rigid_road_pass
from bdpd.vehicle import HalfCar, QuarterCar

SPEED, DT, LENGTH, START = 20.0, 0.001, 40.0, -25.0
FITTED = ("suspension_stiffness", "suspension_damping", "tyre_stiffness")


def case(half_car: bool):
    road = iso8608_profile(-40.0, 60.0, road_class="A", seed=7)
    keep = (road.x >= 0.0) & (road.x <= LENGTH)
    known = SampledProfile(road.x[keep], road.z[keep])
    car = HalfCar() if half_car else QuarterCar()
    t = np.arange(0.0, (LENGTH + 30.0) / SPEED, DT)
    x = START + SPEED * t
    _, _, a, _ = rigid_road_pass(car, road, x_first=x, dt=DT, speed=SPEED)
    if half_car:
        props = car.describe_properties()
        lin = car.linear()
        sensors = {
            f"{kind}_acceleration_{k}": a @ lin.sensors[f"{sensor}{k}"]
            for k in (1, 2)
            for kind, sensor in (("body", "body_above_axle"), ("axle", "axle"))
        }
    else:
        props = car.describe() | {"tyre_damping": 0.0}
        sensors = {"body_acceleration": a[:, 0], "axle_acceleration": a[:, 1]}
    return known, props, t, x, sensors


def run(known, props, t, x, sensors, *, seed, guess_factors, offset, factor, model):
    noisy = add_channel_noise(sensors, snr_db=60, seed=seed)
    guess = dict(props)
    for name, f in guess_factors.items():
        v = props[name]
        guess[name] = [f * e for e in v] if isinstance(v, list) else f * v
    p = CalibrationPass(t, noisy, offset + factor * x)
    return calibrate([p], known, guess, model=model)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--trials", type=int, default=30)
    parser.add_argument("--half-car", action="store_true")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    model = "half_car" if args.half_car else "quarter_car"
    known, props, t, x, sensors = case(args.half_car)
    result = {
        "case": f"{model}, 40 m class A stretch, 20 m/s, dt 1 ms, 60 dB",
        "samples": int(t.size),
    }
    fixed = {"suspension_stiffness": 0.75, "suspension_damping": 1.4}
    fixed["tyre_stiffness"] = 1.26
    result["calibrate_ms"] = median_ms(
        lambda: run(
            known,
            props,
            t,
            x,
            sensors,
            seed=3,
            guess_factors=fixed,
            offset=0.05,
            factor=1.005,
            model=model,
        ),
        args.repeat,
    )
    root = np.random.SeedSequence(20261216)
    errors, zscores, failures = [], [], []
    for i, child in enumerate(root.spawn(args.trials)):
        gen = np.random.default_rng(child)
        noise_seed = int(gen.integers(2**31))
        factors = {k: float(gen.uniform(0.7, 1.3)) for k in FITTED}
        offset, factor = float(gen.uniform(-0.1, 0.1)), float(gen.uniform(0.99, 1.01))
        try:
            res = run(
                known,
                props,
                t,
                x,
                sensors,
                seed=noise_seed,
                guess_factors=factors,
                offset=offset,
                factor=factor,
                model=model,
            )
        except CalibrationError as err:
            failures.append({"trial": i, "error": str(err)})
            continue
        err, z = {}, {}
        for label, est in res.estimates.items():
            name = label.split("[")[0]
            true = props[name]
            if isinstance(true, list):
                true = true[int(label.split("[")[1].rstrip("]"))]
            if name in FITTED:
                err[label] = (est.value - true) / true
                z[label] = (est.value - true) / est.standard_error
            else:
                err[label] = est.value - true  # tyre damping: absolute [N s/m]
        errors.append(err)
        zscores.append(z)
    labels = list(errors[0]) if errors else []
    result["monte_carlo"] = {
        "trials": args.trials,
        "converged": len(errors),
        "failures": failures,
        "max_abs_error": {
            k: max(abs(e[k]) for e in errors) for k in labels
        },  # relative; tyre damping in N s/m
        "z_rms": {
            k: float(np.sqrt(np.mean([z[k] ** 2 for z in zscores])))
            for k in labels
            if k in zscores[0]
        },
    }
    result["machine"] = {
        "platform": platform.platform(),
        "processor": platform.processor(),
        "cpus": os.cpu_count(),
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for k, v in result.items():
            print(f"{k}: {v}")


if __name__ == "__main__":
    main()
