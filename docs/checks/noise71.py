"""Item 4: noise at 60 dB: 10/20/30 m beams + 10 m plate full width; clean baseline
variant; drift vs approach length; chord removal, linear detrend over the approach, high-pass."""

import sys
import time

import numpy as np
from scipy.signal import butter, sosfiltfilt

from bdpd.difference import bdpd as bdpd_fn
from bdpd.measurement import measure_pass
from bdpd.scenario import ModelCache, resolve, scenario_carpet, vehicles, wheel_position

t0 = time.time()
N = int(sys.argv[1]) if len(sys.argv) > 1 else 30
which_cases = (
    sys.argv[2].split(",")
    if len(sys.argv) > 2
    else ["beam10", "beam20", "beam30", "plate10", "approach"]
)


def passes(s, carpet, cache):
    veh, model = vehicles(s)
    out = {}
    for dmg in (False, True):
        y = wheel_position(s, "monitoring" if dmg else "baseline")
        out[dmg] = cache.forward(s, damaged=dmg, y=y, carpet=carpet, vehicle=veh)
    return out, model


def ap(res, model, s, snr, seed):
    m = measure_pass(
        res,
        dt=s["measurement"]["dt"],
        inversion_vehicle=model,
        snr_db=snr,
        noise_seed=seed,
    )
    return res.x, m.ap


def highpass(x, a, cutoff):
    dx = x[1] - x[0]
    sos = butter(2, cutoff, btype="highpass", fs=1 / dx, output="sos")
    return sosfiltfilt(sos, a)


def detrend_approach(x, a, span):
    app = x < 0
    c = np.polyfit(x[app], a[app], 1)
    return a - np.polyval(c, x)


def stats(name, s, N, cache):
    span = s["bridge"]["span"]
    carpet = scenario_carpet(s, seed=np.random.SeedSequence(20161))
    fw, model = passes(s, carpet, cache)
    grid = np.linspace(0, span, 401)
    x0, a0 = ap(fw[False], model, s, None, 0)
    x1, a1 = ap(fw[True], model, s, None, 0)
    true = bdpd_fn(x0, a0, x1, a1, grid=grid)
    pk = np.max(np.abs(true))
    cut = 1.0 / (2 * span)  # cycles/m: keeps wavelengths up to 2 L
    true_hp = bdpd_fn(x0, highpass(x0, a0, cut), x1, highpass(x1, a1, cut), grid=grid)
    err = {k: [] for k in ("both", "clean_base", "chord", "detrend", "highpass")}
    for i in range(N):
        xb, ab = ap(fw[False], model, s, 60.0, np.random.SeedSequence([7, i, 0]))
        xm, am = ap(fw[True], model, s, 60.0, np.random.SeedSequence([7, i, 1]))
        d = bdpd_fn(xb, ab, xm, am, grid=grid)
        err["both"].append(d - true)
        err["clean_base"].append(bdpd_fn(x0, a0, xm, am, grid=grid) - true)
        chord = d[0] + (d[-1] - d[0]) * grid / span
        err["chord"].append(d - chord - true)
        dd = bdpd_fn(
            xb,
            detrend_approach(xb, ab, span),
            xm,
            detrend_approach(xm, am, span),
            grid=grid,
        )
        err["detrend"].append(dd - true)
        dh = bdpd_fn(xb, highpass(xb, ab, cut), xm, highpass(xm, am, cut), grid=grid)
        err["highpass"].append(dh - true_hp)
    line = f"{name}: true peak {pk * 1e3:.3f} mm; high-pass keeps {np.max(np.abs(true_hp)) / pk:.2f} of the peak; rms error over the bridge [mm] (median over {N}) / its ratio to the peak:"
    for k, v in err.items():
        v = np.array(v)
        rms = np.sqrt(np.mean(v**2, axis=1))
        mx = np.max(np.abs(v), axis=1)
        line += f"\n   {k:10s} rms {np.median(rms) * 1e3:.4f}  max {np.median(mx) * 1e3:.4f}  max/peak {np.median(mx) / pk:.3f}"
    print(line + f"   t={time.time() - t0:.0f}s", flush=True)


cache = ModelCache(max_size=4)
for c in which_cases:
    if c.startswith("beam"):
        stats(
            f"beam {c[4:]} m, 20 %",
            resolve({"bridge": {"span": float(c[4:])}, "damage": {"depth": 0.2}}),
            N,
            cache,
        )
    elif c == "plate10":
        stats(
            "plate 10 m full width, 20 %",
            resolve(
                {"bridge": {"model": "plate", "elements": 20}, "damage": {"depth": 0.2}}
            ),
            N,
            cache,
        )
    elif c == "approach":
        for L in (10.0, 25.0, 50.0, 100.0, 200.0):
            stats(
                f"beam 10 m, 20 %, approach {L:g} m",
                resolve({"road": {"approach": L}, "damage": {"depth": 0.2}}),
                N,
                cache,
            )
