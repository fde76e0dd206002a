"""Item 1: plate vs beam on the same road, smooth road, plate's own section, nu=0, finer mesh."""

import time

import numpy as np

from bdpd.scenario import ModelCache, resolve, run_pair, scenario_carpet

B, H = 4.04, 0.51
cache = ModelCache(max_size=4)
t = time.time()
base_road = resolve({"bridge": {"model": "plate", "elements": 20}})
carpet = scenario_carpet(base_road, seed=np.random.SeedSequence(20161))
variants = {
    "beam Table 2": {"bridge": {"model": "beam"}},
    "beam plate section": {
        "bridge": {
            "model": "beam",
            "second_moment": [B * H**3 / 12],
            "area": [B * H],
            "section_depth": [H],
        }
    },
    "plate 20x10 nu0.2": {"bridge": {"model": "plate", "elements": 20}},
    "plate 20x10 nu0": {"bridge": {"model": "plate", "elements": 20, "poisson": 0.0}},
    "plate 40x20 nu0.2": {
        "bridge": {"model": "plate", "elements": 40, "elements_y": 20}
    },
}
res = {}
for road in ("A", "smooth"):
    for name, v in variants.items():
        for depth in (0.05, 0.2, 0.5):
            sc = {**v, "damage": {"depth": depth}}
            if road == "smooth":
                sc["road"] = {"class": "smooth"}
            try:
                s = resolve(sc)
            except ValueError as e:
                print(name, e)
                break
            r = run_pair(
                s,
                seed=1,
                carpet=None if road == "smooth" else carpet,
                cache=cache,
                resolved=True,
            )
            res[road, name, depth] = r
            print(
                f"{road:6s} {name:20s} {depth:.2f}: peak {np.max(np.abs(r.bdpd)) * 1e3:.4f} mm  true-bdd peak {np.max(np.abs(r.bdpd_true)) * 1e3:.4f} mm  t={time.time() - t:.0f}s",
                flush=True,
            )
for road in ("A", "smooth"):
    for depth in (0.05, 0.2, 0.5):
        ref = np.max(np.abs(res[road, "beam Table 2", depth].bdpd))
        line = ", ".join(
            f"{n}: {np.max(np.abs(res[road, n, depth].bdpd)) / ref:.3f}"
            for n in variants
            if (road, n, depth) in res
        )
        print(f"ratio to beam Table 2 | {road} {depth}: {line}")
