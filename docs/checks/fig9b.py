import time

import numpy as np

from bdpd.scenario import ModelCache, resolve, run_pair

cache = ModelCache(max_size=4)
t = time.time()
B, H = 4.04, 0.51
for depth in (0.05, 0.5):
    r = {}
    for name, v in (
        (
            "beam plate section",
            {
                "model": "beam",
                "second_moment": [B * H**3 / 12],
                "area": [B * H],
                "section_depth": [H],
            },
        ),
        (
            "plate 40x20 nu0",
            {"model": "plate", "elements": 40, "elements_y": 20, "poisson": 0.0},
        ),
        (
            "plate 40x20 nu0 centre",
            {"model": "plate", "elements": 40, "elements_y": 20, "poisson": 0.0},
        ),
    ):
        sc = {"bridge": v, "damage": {"depth": depth}, "road": {"class": "smooth"}}
        if "centre" in name:
            sc["road"]["track"] = 0.5
        s = resolve(sc)
        r[name] = np.max(np.abs(run_pair(s, seed=1, cache=cache, resolved=True).bdpd))
        print(
            f"smooth {depth}: {name}: {r[name] * 1e3:.4f} mm ratio to plate-section beam {r[name] / r['beam plate section']:.3f} t={time.time() - t:.0f}",
            flush=True,
        )
