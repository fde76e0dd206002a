"""Campaign analysis: drift removal against the true-initial-state inversion, and
the calibration's p-values (uniform for healthy campaigns; small for the example's
crack). The 200-campaign KS test is expensive: set BDPD_CAMPAIGN_KS=1 (.ci/run)."""

import os

import numpy as np
import pytest
import scipy.stats

from bdpd import campaign as C
from bdpd import healthy_campaigns as H
from bdpd import scenario as sc
from bdpd.difference import bdpd, common_grid
from bdpd.measurement import measure_pass
from bdpd.recording import Recording

APPROACH = 60.0  # recorded approach [m]
SKIP = 1.0  # s (the default): the suspension transient (tau = 0.13 s) decays


def _manifest(**processing):
    return C.manifest_from_dict(
        {
            "name": "t",
            "bridge": {"span": 10.0},
            "processing": processing,
            "passes": [
                {"file": "a.csv", "state": "baseline", "bridge_start": 0.0},
                {"file": "b.csv", "state": "later", "bridge_start": 0.0},
            ],
        }
    )


@pytest.fixture(scope="module")
def two_passes():
    """Baseline and 20 %-cracked pass from rest 35 m and 10 m before the recorded
    stretch, with accelerometer biases of a few mg: the cropped records and the
    true-initial-state APs."""
    carpet = sc.scenario_carpet(
        sc.resolve({"road": {"approach": APPROACH + 40}}), seed=3
    )
    cache = sc.ModelCache()
    out = []
    for lead, damaged, bias in (
        (35.0, False, (0.03, -0.02)),
        (10.0, True, (-0.04, 0.05)),
    ):
        s = sc.resolve(
            {
                "road": {"approach": APPROACH + lead, "exit": 1.0},
                "measurement": {"dt": 0.002},
                "damage": {"depth": 0.2 if damaged else 0.0},
            }
        )
        res = cache.forward(
            s,
            damaged=damaged,
            y=sc.wheel_position(s, "baseline"),
            carpet=carpet,
            vehicle=sc.vehicles(s)[0],
        )
        true_ap = measure_pass(res, dt=0.002, initial_conditions="true").ap
        keep = res.x >= -APPROACH
        rec = Recording(
            path="sim",
            time=res.time[keep] - res.time[keep][0],
            dt=0.002,
            sensors={
                "body_acceleration": res.body_acceleration[keep] + bias[0],
                "axle_acceleration": res.axle_acceleration[keep] + bias[1],
            },
            position=res.x[keep],
            speed=None,
        )
        out.append((rec, res.x, true_ap))
    return out


def test_drift_removal_recovers_the_true_initial_state_bdpd(two_passes):
    grid = common_grid(10.0)
    truth = bdpd(
        two_passes[0][1],
        two_passes[0][2],
        two_passes[1][1],
        two_passes[1][2],
        grid=grid,
    )
    peak = np.max(np.abs(truth))
    got = {}
    for method in ("approach", "none"):
        m = _manifest(drift_removal=method, skip_s=SKIP)
        passes = [
            C._pass(n, st, rec, rec.position, m)
            for n, st, (rec, _, _) in zip(
                "ab", ("baseline", "later"), two_passes, strict=True
            )
        ]
        got[method] = C.analyse_passes(passes, m).bdpd[1]
    res = np.max(np.abs(got["approach"] - truth))
    res_none = np.max(np.abs(got["none"] - truth))
    print(
        f"true BDPD peak {peak * 1e6:.1f} um; residual with drift removal {res * 1e6:.2f} um ({100 * res / peak:.2f} %), without {res_none * 1e6:.0f} um"
    )
    assert peak > 2e-4
    assert res <= 0.05 * peak
    assert res_none > 0.5 * peak


def test_drift_removal_is_never_fitted_on_the_span(two_passes):
    """Changing the AP on the span leaves the fitted drift unchanged."""
    m = _manifest(drift_removal="approach")
    passes = [
        C._pass(n, st, rec, rec.position, m)
        for n, st, (rec, _, _) in zip(
            "ab", ("baseline", "later"), two_passes, strict=True
        )
    ]
    (_, d1) = C.drift_correct(passes, 0, m.processing)[1]
    p = passes[1]
    ap = p.profile.ap.copy()
    ap[p.profile.x >= 0] += 1e-3
    bumped = C.Pass(
        p.name,
        p.state,
        C.RecordedProfile(
            p.profile.time, p.profile.x, ap, p.profile.names, p.profile.offsets
        ),
        p.recording,
    )
    (_, d2) = C.drift_correct([passes[0], bumped], 0, m.processing)[1]
    np.testing.assert_array_equal(d1, d2)


def _small_manifest(wander):
    return C.manifest_from_dict(
        {
            "name": "ks",
            "bridge": {"span": 10.0, "modes": 5, "elements": 20},
            "calibration": {
                "wander_sigma": wander,
                "snr_db": 60.0,
                "seed": 7,
            },
            "passes": [
                {"file": f"{i}.csv", "state": s, "bridge_start": 0.0}
                for i, s in enumerate(("a", "a", "b", "b"))
            ],
        }
    )


@pytest.mark.skipif(
    os.environ.get("BDPD_CAMPAIGN_KS") != "1",
    reason="expensive (~minutes): BDPD_CAMPAIGN_KS=1, run by .ci/run",
)
def test_healthy_p_values_are_uniform():
    """200 healthy campaigns from the example's process (own lead-ins, biases) come
    from the distribution of the calibration's simulated campaigns.

    Two KS tests at 1 %: the 200 statistics against 99 calibration campaigns (two
    samples: the calibration's own sampling error counts, which a one-sample test of
    p-values computed against those same 99 values ignores — it rejected a correct
    calibration at p = 0.003 after an unrelated change of the random roads), and their
    p-values against 999 calibration campaigns, whose own sampling error is then
    small enough for a one-sample test of uniformity."""
    m = _small_manifest(0.002)
    rng = np.random.default_rng(5)
    plans = [
        H.PassPlan(s, float(v), 0.004, -40.0, 12.0)
        for s, v in zip("aabb", rng.uniform(24, 26, 4), strict=True)
    ]
    cache = sc.ModelCache(max_size=8)
    observed = []
    for ss in np.random.SeedSequence(99).spawn(200):
        r = np.random.default_rng(ss.spawn(1)[0])
        ps = H.simulate_campaign(
            m,
            plans,
            seed=ss,
            cache=cache,
            bias=r.uniform(-0.05, 0.05, (4, 2)),
            lead_ins=H.settling_distance(m.vehicle, 26.0) + r.uniform(0, 30, 4),
        )
        observed.append(ps)
    first = C.analyse_passes(observed[0], m)
    stats = [
        float(C.analyse_passes(ps, m).indicators["bdpd_peak"][1]) for ps in observed
    ]
    # campaign j of a calibration is seeded by child j of its seed, so the first 99
    # of 999 are the calibration with 99
    many = H.calibrate(m, first, observed[0], 999).simulated[:, 1]
    two = scipy.stats.ks_2samp(stats, many[:99])
    ks = scipy.stats.kstest([H.p_value(v, many) for v in stats], "uniform")
    print(
        f"KS, 200 healthy campaigns vs 99 calibration campaigns: D = {two.statistic:.3f}"
        f", p = {two.pvalue:.3f}; their p-values vs 999: D = {ks.statistic:.3f}, "
        f"p = {ks.pvalue:.3f}"
    )
    assert two.pvalue > 0.01 and ks.pvalue > 0.01


@pytest.mark.skipif(
    os.environ.get("BDPD_CAMPAIGN_KS") != "1",
    reason="expensive (~minutes): BDPD_CAMPAIGN_KS=1, run by .ci/run",
)
@pytest.mark.parametrize("healthy", [False, True])
def test_example_campaign_end_to_end(tmp_path, capsys, healthy):
    """examples/make_example_campaign.py -> bdpd campaign --calibrate 99: the crack's
    p-value is small, the healthy repeat's is not (README numbers)."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    from bdpd.cli import main

    script = Path(__file__).parents[1] / "examples" / "make_example_campaign.py"
    subprocess.run(
        [
            sys.executable,
            str(script),
            str(tmp_path / "ex"),
            *(["--healthy"] if healthy else []),
        ],
        check=True,
    )
    capsys.readouterr()
    assert (
        main(
            [
                "campaign",
                str(tmp_path / "ex" / "manifest.yaml"),
                "-o",
                str(tmp_path / "c.nc"),
                "--calibrate",
                "99",
            ]
        )
        == 0
    )
    later = json.loads(capsys.readouterr().out)["states"]["2026-12"]
    print(later)
    if healthy:
        assert later["p_value"] > 0.05 and later["bdpd_peak"] < later["threshold"]
    else:
        assert later["p_value"] <= 0.02 and later["bdpd_peak"] > later["threshold"]


def test_simulated_campaign_covers_every_record_when_the_starts_differ():
    """Declared bridge starts metres apart: the longest record (the first) does not
    end furthest along. Every simulated pass covers its own recorded extent (the
    simulated road reaches the largest end, not the longest record's)."""
    m = _small_manifest(0.002)
    plans = [
        H.PassPlan("a", 25.0, 0.004, -50.0, 12.0),  # the longest record: 62 m
        H.PassPlan("a", 25.0, 0.004, -40.0, 15.0),  # ends 3 m further along
        H.PassPlan("b", 25.0, 0.004, -44.0, 13.0),
        H.PassPlan("b", 25.0, 0.004, -38.0, 14.5),
    ]
    passes = H.simulate_campaign(m, plans, seed=3, lead_ins=[10.0] * 4)
    for plan, p in zip(plans, passes, strict=True):
        x = p.recording.position
        assert x[0] == pytest.approx(plan.start, abs=0.1)
        assert x[-1] == pytest.approx(plan.end, abs=0.1)


def _aligned_manifest(wander, seed):
    return C.manifest_from_dict(
        {
            "name": "w",
            "bridge": {"span": 10.0, "modes": 5, "elements": 20},
            "alignment": {"method": "approach"},
            "calibration": {
                "wander_sigma": wander,
                "snr_db": 60.0,
                "seed": seed,
                "lead_in": 20.0,
                "false_alarm_rate": 0.5,
            },
            "passes": [
                {"file": f"{i}.csv", "state": s, "bridge_start": 0.0}
                for i, s in enumerate("aabb")
            ],
        }
    )


def test_calibration_with_alignment_says_when_the_wander_is_too_large():
    """Aligned campaign, --calibrate: the simulated healthy passes wander N(0,
    calibration.wander_sigma); with 0.25 m (the default) some are 0.4-0.7 m from the
    reference pass and do not register (a limit of registration on the isotropic
    carpet), and the error says so, naming the key; the same seed with the recorded
    passes' 2 mm of wander calibrates."""
    plans = [H.PassPlan(s, 25.0, 0.004, -60.0, 15.0) for s in "aabb"]
    m = _aligned_manifest(0.002, 2)
    observed = H.simulate_campaign(m, plans, seed=11)
    result = C.analyse_passes(observed, m)
    with pytest.raises(ValueError, match="calibration.wander_sigma = 0.25 m") as err:
        H.calibrate(_aligned_manifest(0.25, 2), result, observed, 1)
    assert "registration of simulated pass 2 is ambiguous" in str(err.value)
    assert "not a fault of the campaign" in str(err.value)
    cal = H.calibrate(m, result, observed, 1)
    assert np.all(np.isfinite(cal.simulated[:, 1]))
