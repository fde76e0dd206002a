"""Write a realistic synthetic measurement campaign: CSV pass files and a manifest.

Usage::

    python examples/make_example_campaign.py OUT_DIR [--seed 2026]
    bdpd campaign OUT_DIR/manifest.yaml -o campaign.nc --calibrate 99

The passes are simulated with bdpd (the paper's 10 m bridge and quarter car, an ISO
8608 class A road) and written as a data logger writes them: 500 Hz, accelerations
in g *with* gravity (+1 g at rest), a small constant bias per accelerometer and pass
(up to 5 mg), 60 dB noise, an odometer column ``position_m`` with its own origin per
pass and a logger clock ``time_s`` that does not start at 0. Each pass starts from
rest 0-30 m further than the truck needs to forget that start (5 time constants of
its body bounce, ~640 m at 26 m/s) before the recorded stretch, so it enters it in its
own steady state; speeds
are 24-26 m/s and each pass has its own transverse wander. The later state
(``2026-12``) has a 20 % crack at 0.7 L (the paper's damage).

Everything comes from one root seed (``--seed``), spawned with SeedSequence.
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import yaml

from bdpd import campaign, healthy_campaigns
from bdpd.recording import STANDARD_GRAVITY
from bdpd.vehicle import QuarterCar

STATES = ("baseline", "2026-12")
PASSES_PER_STATE = 4
WANDER_SIGMA = 0.002  # m: see README "Analysing measured passes"
APPROACH = 60.0  # m of recorded approach
RUN_OUT = 5.0  # m recorded after the bridge
DT = 0.002  # 500 Hz
CRACK = {"depth": 0.2, "at": 0.7}
QUARTER_CAR = QuarterCar()  # the paper's (manifest_dict writes the same properties)


def manifest_dict(files, bridge_starts) -> dict:
    return {
        "name": "example",
        "bridge": {"span": 10.0},
        "vehicle": {  # the paper's quarter car (inline; no model: a quarter car)
            "body_mass": 16200.0,
            "axle_mass": 700.0,
            "suspension_stiffness": 400000.0,
            "suspension_damping": 10000.0,
            "tyre_stiffness": 1750000.0,
        },
        "signals": {
            "units": "g",
            "gravity_included": True,
            "gravity": STANDARD_GRAVITY,
            "lowpass_hz": None,
        },
        "processing": {"drift_removal": "approach", "degree": 2, "skip_s": 1.0},
        "alignment": {"method": "none"},
        "reference": "baseline",
        "damage_at": 7.0,
        "calibration": {
            "statistic": "bdpd_peak",
            "false_alarm_rate": 0.05,
            "road_class": "A",
            "road_spacing": 0.05,
            "wander_sigma": WANDER_SIGMA,
            "snr_db": 60.0,
            "truck_sd": 0.0,
            "lead_in": None,
            "seed": 1,
        },
        "passes": [
            {"file": f, "state": s, "bridge_start": round(float(b), 3)}
            for f, s, b in zip(
                files,
                [s for s in STATES for _ in range(PASSES_PER_STATE)],
                bridge_starts,
                strict=True,
            )
        ],
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path, help="folder for the CSV files and manifest.yaml")
    ap.add_argument("--seed", type=int, default=2026, help="root seed (default 2026)")
    ap.add_argument(
        "--healthy",
        action="store_true",
        help="no crack in the later state (a healthy repeat)",
    )
    args = ap.parse_args(argv)
    root = np.random.SeedSequence(args.seed)
    sim_ss, draw_ss = root.spawn(2)
    rng = np.random.default_rng(draw_ss)
    n = PASSES_PER_STATE * len(STATES)
    states = [s for s in STATES for _ in range(PASSES_PER_STATE)]
    speeds = rng.uniform(24.0, 26.0, n)
    settle = healthy_campaigns.settling_distance(
        QUARTER_CAR, 26.0
    )  # the truck has forgotten its start
    lead_ins = settle + rng.uniform(0.0, 30.0, n)
    bias = rng.uniform(-5e-3, 5e-3, (n, 2)) * STANDARD_GRAVITY  # m/s2, up to 5 mg
    odometer = rng.uniform(100.0, 400.0, n)  # position_m where the bridge starts
    clock = rng.uniform(0.0, 600.0, n)  # logger time of the first sample [s]
    files = [f"p{i + 1:02d}_{s}.csv" for i, s in enumerate(states)]
    m = campaign.manifest_from_dict(manifest_dict(files, odometer))
    plans = [
        healthy_campaigns.PassPlan(s, float(v), DT, -APPROACH, m.span + RUN_OUT)
        for s, v in zip(states, speeds, strict=True)
    ]
    passes = healthy_campaigns.simulate_campaign(
        m,
        plans,
        seed=sim_ss,
        damage=CRACK,
        damaged_states=() if args.healthy else (STATES[1],),
        bias=bias,
        lead_ins=lead_ins,
    )
    args.out.mkdir(parents=True, exist_ok=True)
    for f, p, b, t0 in zip(files, passes, odometer, clock, strict=True):
        rec = p.recording
        g = STANDARD_GRAVITY  # local gravity declared in the manifest
        body = (rec.sensors["body_acceleration"] + g) / STANDARD_GRAVITY
        axle = (rec.sensors["axle_acceleration"] + g) / STANDARD_GRAVITY
        rows = np.column_stack([t0 + rec.time, body, axle, rec.position + b])
        path = args.out / f
        with path.open("w") as fh:
            fh.write(
                f"# synthetic data logger record, bdpd example campaign, seed {args.seed}\n"
            )
            fh.write("time_s,body_acceleration,axle_acceleration,position_m\n")
            np.savetxt(fh, rows, fmt=["%.4f", "%.8f", "%.8f", "%.4f"], delimiter=",")
    (args.out / "manifest.yaml").write_text(
        f"# example campaign written by examples/make_example_campaign.py --seed {args.seed}\n"
        + yaml.safe_dump(manifest_dict(files, odometer), sort_keys=False)
    )
    print(f"wrote {n} passes and {args.out / 'manifest.yaml'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
