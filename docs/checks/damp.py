# ruff: noqa: UP031
import numpy as np

from bdpd.scenario import build_crossing, resolve, run_pair

for model, spans in (("beam", (10, 20, 30)), ("plate", (10,))):
    for span in spans:
        for depth in (0.2, 0.5):
            r = {}
            for choice in ("refit", "healthy"):
                sc = {
                    "bridge": {"model": model, "span": span, "damaged_damping": choice},
                    "damage": {"depth": depth},
                }
                r[choice] = run_pair(sc, seed=20161)
            s = resolve(
                {
                    "bridge": {
                        "model": model,
                        "span": span,
                        "damaged_damping": "healthy",
                    },
                    "damage": {"depth": depth},
                }
            )
            cd = build_crossing(
                s, damaged=True, track=None if model == "beam" else 0.35 * 4.03
            )
            a, b = r["refit"].bdpd, r["healthy"].bdpd
            pk = np.max(abs(a))
            print(
                model,
                span,
                depth,
                "peak refit %.4f mm healthy %.4f mm  maxdiff %.5f mm (%.2f %% of peak) peakdiff %.3f %%  zeta1,2 healthy-coef damaged %.5f %.5f"
                % (
                    pk * 1e3,
                    np.max(abs(b)) * 1e3,
                    np.max(abs(a - b)) * 1e3,
                    100 * np.max(abs(a - b)) / pk,
                    100 * (np.max(abs(b)) - pk) / pk,
                    cd.bridge.zeta[0],
                    cd.bridge.zeta[1],
                ),
            )
