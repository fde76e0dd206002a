"""What a few metres of positioning error cost the BDPD, with and without registration.

Pairs of :func:`bdpd.scenario.run_pair` (class A road, 60 m approach, 15 m recorded
after the bridge, 60 dB noise, the 10 m beam, no wander, every pair its own road and
noise) whose passes' declared positions are off by ``N(0, sd)`` each
(``measurement.chainage_error_sd``), evaluated at the declared positions
(``registration: none``) and after registering the monitoring pass onto the baseline
pass (``registration: approach``). Printed per setting, over the pairs (median and
90th percentile, in mm):

- ``bdpd_error``: max |BDPD - true difference| with the truth at the *true* positions
  (what the pair's output reports: it includes the reference's own position error);
- ``frame_error``: the same against the truth moved into the reference pass's frame,
  i.e. the error registration itself leaves (the true difference is 0 off the span);
- ``bdpd_peak`` for the healthy (0 %) and the damaged (20 % crack) monitoring bridge.

Run::

    python examples/registration_comparison.py --pairs 50 --sd 3
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from bdpd.scenario import ModelCache, run_pair


def scenario(sd: float, registration: str, depth: float, max_shift: float) -> dict:
    """The pair's scenario (see the module docstring)."""
    return {
        "road": {"class": "A", "approach": 60.0, "exit": 15.0},
        "measurement": {
            "snr_db": 60.0,
            "chainage_error_sd": sd,
            "registration": registration,
            "registration_max_shift": max_shift,
        },
        "damage": {"depth": depth},
    }


def frame_error(res) -> float:
    """max |BDPD - truth in the reference's frame| [m] (truth 0 off the span)."""
    if res.chainage is None:
        return float(np.max(np.abs(res.bdpd - res.bdpd_true)))
    (e_b, _), (k_b, _) = res.chainage
    true_x = (res.x - e_b) / (1.0 + k_b)
    truth = np.interp(true_x, res.x, res.bdpd_true, left=0.0, right=0.0)
    return float(np.max(np.abs(res.bdpd - truth)))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--pairs", type=int, default=50)
    p.add_argument("--sd", type=float, default=3.0, help="chainage error sd [m]")
    p.add_argument("--max-shift", type=float, default=15.0)
    p.add_argument("--json", help="also write the summary here")
    a = p.parse_args(argv)
    cache = ModelCache()
    rows = []
    for sd, registration in ((0.0, "none"), (a.sd, "none"), (a.sd, "approach")):
        stats: dict[str, list] = {"bdpd_error": [], "frame_error": []}
        peaks: dict[float, list] = {0.0: [], 0.2: []}
        failed = 0
        for depth in (0.0, 0.2):
            for seed in range(a.pairs):
                s = scenario(sd, registration, depth, a.max_shift)
                try:
                    res = run_pair(s, seed=seed, cache=cache)
                except ValueError as err:
                    failed += 1
                    print(f"  pair {seed} failed: {err}", file=sys.stderr)
                    continue
                peaks[depth].append(res.outputs["bdpd_peak"])
                if depth > 0:
                    stats["bdpd_error"].append(res.outputs["bdpd_error"])
                    stats["frame_error"].append(frame_error(res))
        row = {"chainage_error_sd": sd, "registration": registration, "failed": failed}
        for name, values in (
            *stats.items(),
            ("bdpd_peak_healthy", peaks[0.0]),
            ("bdpd_peak_damaged", peaks[0.2]),
        ):
            v = 1e3 * np.asarray(values)
            row[name] = {
                "median": float(np.median(v)),
                "p90": float(np.quantile(v, 0.9)),
            }
        rows.append(row)
        cells = "  ".join(
            f"{k} {row[k]['median']:.3f}/{row[k]['p90']:.3f}"
            for k in (
                "bdpd_error",
                "frame_error",
                "bdpd_peak_healthy",
                "bdpd_peak_damaged",
            )
        )
        print(
            f"sd {sd:g} m, {registration:8s} (median/p90 mm, failed {failed}): {cells}"
        )
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"pairs": a.pairs, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
