"""Item 2: B/3 thirds ordering over several roads and the smooth road; both metrics."""

import time

import numpy as np

from bdpd.scenario import ModelCache, resolve, run_pair, scenario_carpet

t = time.time()
cache = ModelCache(max_size=8)
bands = ("third-3", "third-2", "third-1")
H = 0.51
roads = [("smooth", None)] + [(f"A#{k}", k) for k in range(8)]
rows = []
for rname, k in roads:
    out = {}
    for w in bands:
        sc = {
            "bridge": {"model": "plate", "elements": 20},
            "damage": {"depth": 0.5, "width": w},
        }
        if k is None:
            sc["road"] = {"class": "smooth"}
        s = resolve(sc)
        carpet = (
            None
            if k is None
            else scenario_carpet(s, seed=np.random.SeedSequence([20161, k]))
        )
        r = run_pair(s, seed=1, carpet=carpet, cache=cache, resolved=True)
        zone = np.abs(r.x - 7.0) <= 1.5 * H
        out[w] = (np.max(np.abs(r.bdpd[zone])), np.max(np.abs(r.bdpd)))
    near = [out[w][0] for w in bands]
    peak = [out[w][1] for w in bands]
    on = "".join("FML"[i] for i in np.argsort(near)[::-1])
    op = "".join("FML"[i] for i in np.argsort(peak)[::-1])
    print(
        f"{rname:7s} near-crack [mm] first/mid/last {near[0] * 1e3:.4f} {near[1] * 1e3:.4f} {near[2] * 1e3:.4f} order {on} | span peak {peak[0] * 1e3:.4f} {peak[1] * 1e3:.4f} {peak[2] * 1e3:.4f} order {op}  t={time.time() - t:.0f}s",
        flush=True,
    )
