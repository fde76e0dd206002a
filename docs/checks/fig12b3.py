import time

import numpy as np

from bdpd.scenario import ModelCache, resolve, run_pair

cache = ModelCache()
t = time.time()
for width in ("third-3", "tenth-10", "thirtieth-30"):
    for depth in (0.1, 0.2, 0.3, 0.5):
        s = resolve(
            {
                "bridge": {"model": "plate", "elements": 20},
                "measurement": {"snr_db": 60.0},
                "damage": {"width": width, "depth": depth},
            }
        )
        rs = [run_pair(s, seed=1000 + i, cache=cache, resolved=True) for i in range(30)]
        b = np.array([r.bdpd for r in rs])
        tr = np.array([r.bdpd_true for r in rs])
        q = np.quantile(b, [0.05, 0.95], axis=0)
        zone = np.abs(rs[0].x - 7.0) <= 1.5 * 0.5
        tp = np.max(np.abs(tr), axis=1).mean()
        tz = np.max(np.abs(tr[:, zone]), axis=1).mean()
        # detection: fraction of single passes whose |BDPD| near the crack exceeds ...
        err = np.max(np.abs(b - tr), axis=1)
        print(
            f"{width} {depth}: true peak {tp * 1e3:.4f} mm, near crack {tz * 1e3:.4f} mm; 5-95 band width max {np.max(q[1] - q[0]) * 1e3:.3f} mm; median max|err| {np.median(err) * 1e3:.3f} mm; snr signal/noise {tp / np.median(err):.2f}  t={time.time() - t:.0f}s",
            flush=True,
        )
