"""Detection statistics (ROC, POD, minimum detectable damage) and campaigns."""

import numpy as np
import pytest

from bdpd.detection import TrackResponses, ledoit_wolf
from bdpd.scenario import ModelCache, resolve, scenario_carpet
from bdpd.study import design_table, evaluate_rows, validate_study
from bdpd.study.analysis.detection import (
    binomial_interval,
    campaign_sets,
    detection_dataset,
    detection_statistics,
    gaussian_roc_pod,
    min_detectable,
    passes_needed,
    pod_at_far,
    roc_curve,
    threshold,
)
from bdpd.vbi import simulate_pass
from bdpd.vehicle import QuarterCar

SMALL = {"bridge": {"elements": 40}, "road": {"approach": 20.0}}


def test_roc_of_two_gaussians_matches_closed_form():
    rng = np.random.default_rng(1)
    sep = 1.5
    healthy = rng.standard_normal(200_000)
    damaged = sep + rng.standard_normal(200_000)
    far = np.linspace(0.01, 0.99, 50)
    np.testing.assert_allclose(
        pod_at_far(healthy, damaged, far), gaussian_roc_pod(far, sep), atol=0.01
    )
    f, p, _ = roc_curve(healthy[:2000], damaged[:2000])
    assert f[0] == 0 and p[0] == 0 and f[-1] == 1 and p[-1] == 1
    assert np.all(np.diff(f) >= 0) and np.all(np.diff(p) >= 0)
    # area under the curve: Phi(sep / sqrt 2)
    from scipy.stats import norm

    assert np.trapezoid(p, f) == pytest.approx(norm.cdf(sep / np.sqrt(2)), abs=0.02)


def test_threshold_and_false_alarm_rate():
    h = np.arange(1000.0)
    thr = threshold(h, false_alarm_rate=0.05)
    assert np.mean(h > thr) == pytest.approx(0.05, abs=0.002)
    assert threshold(np.zeros(50)) == 0.0  # identical healthy values never alarm


def sets_of(depth, n):
    """Roles of synthetic campaigns: depth 0 split into the three healthy sets."""
    roles = np.full(depth.size, "pod", dtype=object)
    healthy = np.flatnonzero(depth == 0)
    roles[healthy] = np.array(["fit", "threshold", "false_alarm"])[
        np.arange(healthy.size) * 3 // healthy.size
    ]
    return roles.astype(str)


def test_statistics_keep_the_three_healthy_sets_apart():
    """Threshold from the threshold set, false alarms from the held-out set, POD from
    the damaged campaigns only."""
    rng = np.random.default_rng(2)
    n = 4000
    depth = np.concatenate([np.zeros(3 * n), np.full(n, 0.2), np.full(n, 0.4)])
    values = np.concatenate(
        [
            rng.standard_normal(3 * n),
            1.0 + rng.standard_normal(n),
            3.0 + rng.standard_normal(n),
        ]
    )
    sets = sets_of(depth, n)
    ones = np.ones(depth.size, dtype=int)
    st = detection_statistics({"i": values}, depth, ones, sets, bootstrap=50, seed=3)
    pod = st["pod"][0, 0]
    # 3 standard errors: binomial POD (0.007) and the healthy quantile (0.011)
    np.testing.assert_allclose(
        pod, gaussian_roc_pod(0.05, np.array([1.0, 3.0])), atol=0.04
    )
    assert st["false_alarm"][0, 0] == pytest.approx(0.05, abs=0.012)
    assert st["false_alarm_low"][0, 0] <= 0.05 <= st["false_alarm_high"][0, 0]
    assert np.all(st["pod_low"][0, 0] <= pod) and np.all(pod <= st["pod_high"][0, 0])
    # a shifted held-out set is seen as such: it is not the threshold set
    shifted = values.copy()
    shifted[sets == "false_alarm"] += 1.0
    st2 = detection_statistics({"i": shifted}, depth, ones, sets, bootstrap=10)
    assert st2["false_alarm"][0, 0] == pytest.approx(
        gaussian_roc_pod(0.05, 1.0), abs=0.03
    )
    np.testing.assert_array_equal(st2["pod"], st["pod"])
    with pytest.raises(ValueError, match="depth 0"):
        detection_statistics(
            {"i": values}, depth + 0.1, ones, np.full(depth.size, "pod"), bootstrap=10
        )


def test_binomial_interval_is_clopper_pearson():
    from scipy.stats import binomtest

    lo, hi = binomial_interval(7, 200, level=0.9)
    ref = binomtest(7, 200).proportion_ci(confidence_level=0.9, method="exact")
    assert (lo, hi) == pytest.approx((ref.low, ref.high), rel=1e-9)
    assert binomial_interval(0, 50)[0] == 0.0 and binomial_interval(50, 50)[1] == 1.0


def test_ledoit_wolf_matches_the_published_estimator():
    """Shrinkage of Ledoit & Wolf (2004) on data with a known answer: iid rows of a
    diagonal covariance shrink towards it; a rank-1 signal keeps its direction."""
    rng = np.random.default_rng(0)
    p, n = 50, 40
    x = rng.standard_normal((n, p))
    cov, s = ledoit_wolf(x)
    # the true covariance is I, the target: much shrinkage, the estimate close to I
    assert s > 0.6
    assert np.linalg.norm(cov - np.eye(p)) < np.linalg.norm(
        np.cov(x.T, bias=True) - np.eye(p)
    )
    # identical rows: the identity (no information)
    c0, s0 = ledoit_wolf(np.ones((5, 3)))
    np.testing.assert_array_equal(c0, np.eye(3))
    assert s0 == 1.0
    # against the closed form on a 2-D example computed by hand
    x2 = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 2.0], [0.0, -2.0]])
    c2, s2 = ledoit_wolf(x2)
    sample = x2.T @ x2 / 4  # diag(0.5, 2), mean 0
    m = 1.25
    d2 = ((0.5 - m) ** 2 + (2 - m) ** 2) / 2
    b2 = (sum(np.sum(r**2) ** 2 for r in x2) - 4 * np.sum(sample**2)) / (16 * 2)
    shrink = min(b2, d2) / d2
    assert s2 == pytest.approx(shrink)
    np.testing.assert_allclose(c2, shrink * m * np.eye(2) + (1 - shrink) * sample)


def test_min_detectable_and_passes_needed():
    assert min_detectable(
        [0.1, 0.2, 0.3], [0.5, 0.8, 1.0], target=0.9
    ) == pytest.approx(0.25)
    assert np.isnan(min_detectable([0.1, 0.2], [0.1, 0.2]))
    assert min_detectable([0.1, 0.2], [0.95, 1.0]) == 0.1
    stats = {
        "pod": np.array([[[0.05, 0.3, 0.6], [0.05, 0.7, 0.95], [0.05, 0.92, 1.0]]]),
        "passes": [1, 4, 16],
    }
    np.testing.assert_array_equal(passes_needed(stats), [[0, 16, 4]])


def run(study, defaults):
    """Design, campaigns and detection statistics of a small study."""
    st = validate_study("det", study, defaults)
    d = design_table("det", st, seed=5)
    samples = evaluate_rows(
        "det", st, defaults, d, range(d.sizes["sample"]), seed=5, log=lambda m: None
    )
    samples.attrs["study"] = "det"
    return samples, detection_dataset(samples, st, seed=5, defaults=defaults)


FEW = {"low": 0.1, "high": 0.9, "positions": 9}  # coarse: a cheap template bank


def test_no_uncertainty_detects_everything_without_false_alarms():
    """No wander, no noise, the exact truck: every blind detector alarms on every
    damaged campaign (depth >= 5 %) and never on a healthy one."""
    study = {
        "design": "detection",
        "depths": [0.0, 0.05, 0.3],
        "pairs": 4,
        "passes": [1, 3],
        "scan": FEW,
        "bootstrap": 10,
        "uncertainty": {"truck_sd": 0.0, "wander_sigma": None},
    }
    samples, ds = run(study, SMALL)
    healthy = samples["damage.depth"].values == 0
    assert np.all(samples.bdpd.values[healthy] == 0.0)
    assert list(ds.detector.values) == ["bdpd_peak", "scan", "mahalanobis"]
    np.testing.assert_array_equal(ds.pod.values, 1.0)
    np.testing.assert_array_equal(ds.false_alarm_rate.values, 0.0)
    assert ds.oracle.values.tolist() == [0, 0, 0]
    # noise-free campaigns on the nominal bridge: the scan finds the crack at 0.7 L
    # exactly (a candidate position) and sizes it within the sizing grid's error
    np.testing.assert_allclose(ds.position_error.values, 0.0, atol=1e-12)
    assert np.max(np.abs(ds.depth_error.values)) < 0.01


@pytest.mark.parametrize("model", ["half_car", "articulated_5axle"])
def test_multi_axle_campaigns_use_the_axle_averaged_bdpd(model):
    """Issue 14 item 5: a multi-axle truck's campaign inverts every sensor and
    averages the BDPDs of its apparent profiles; without uncertainty every blind
    detector finds every crack and never alarms on a healthy campaign."""
    study = {
        "design": "detection",
        "depths": [0.0, 0.1, 0.3],
        "pairs": 4,
        "passes": [1, 2],
        "scan": FEW,
        "bootstrap": 10,
        "uncertainty": {"truck_sd": 0.0, "wander_sigma": None},
    }
    smooth = {"bridge": SMALL["bridge"], "road": {"approach": 20.0, "class": "smooth"}}
    s = {**smooth, "vehicle": {"model": model}}
    samples, ds = run(study, s)
    healthy = samples["damage.depth"].values == 0
    assert np.all(samples.bdpd.values[healthy] == 0.0)
    np.testing.assert_array_equal(ds.pod.values, 1.0)
    np.testing.assert_array_equal(ds.false_alarm_rate.values, 0.0)
    np.testing.assert_allclose(ds.position_error.values, 0.0, atol=1e-12)
    # the campaign BDPD is the noise-free axle-averaged BDPD of the pair API
    from bdpd.scenario import run_pair

    pair = run_pair({**s, "damage": {"depth": 0.3}}, seed=0)
    deep = samples["damage.depth"].values == 0.3
    peak = np.max(np.abs(pair.bdpd_true))
    tyre_damping = model == "articulated_5axle"  # first order in dt (bdpd.inversion)
    np.testing.assert_allclose(
        samples.bdpd.values[deep][0],
        pair.bdpd,
        atol=(2e-3 if tyre_damping else 1e-9) * peak,
    )


def test_blind_scan_detects_and_localises_a_crack_it_was_not_told_about():
    """True bridge 3 % softer than the nominal model the detectors use, crack at
    0.3 L (not 0.7 L): the scan still detects (POD rises with depth) and localises
    (the median position error shrinks with passes)."""
    study = {
        "design": "detection",
        "depths": [0.0, 0.1, 0.3],
        "pairs": 20,
        "passes": [1, 16],
        "damage_at": 0.3,
        "detectors": ["scan", "oracle_matched"],
        "scan": {"low": 0.1, "high": 0.9, "positions": 17},
        "bootstrap": 20,
        "uncertainty": {
            "truck_sd": 0.1,
            "wander_sigma": 0.25,
            "bridge_stiffness": {"mean": 0.97, "sd": 0.0},
        },
    }
    samples, ds = run(study, {**SMALL, "measurement": {"snr_db": 60.0}})
    assert np.all(samples.crack_at.values == 0.3)
    pod = ds.pod.sel(detector="scan").values  # (passes 1, 16; depth 10 %, 30 %)
    err = 2 * np.sqrt(0.25 / 20)
    assert pod[0, 1] > pod[0, 0] + err  # one pass: deeper cracks are found more often
    assert pod[1, 0] > pod[0, 0] + err and pod[1, 1] == 1.0  # 16 passes: all of them
    med = ds.position_error.sel(quantile=0.5).values  # (passes, depth)
    assert med[1, 0] < med[0, 0] and med[1, 1] <= med[0, 1]
    assert med[1, 1] <= 0.05
    print("blind scan POD", pod, "median |x - x_c| / L", med)
    print("oracle POD", ds.pod.sel(detector="oracle_matched").values)
    assert ds.oracle.sel(detector="oracle_matched") == 1


def test_held_out_false_alarm_rate_within_its_binomial_interval():
    """Thresholds from one healthy set, false alarms counted on another: the achieved
    rate lies in the 99.9 % binomial interval of the 5 % target."""
    n = 150
    study = {
        "design": "detection",
        "depths": [0.0, 0.3],
        "pairs": 2,
        "healthy_pairs": n,
        "passes": [1],
        "scan": FEW,
        "bootstrap": 10,
        "uncertainty": {"truck_sd": 0.1, "wander_sigma": 0.25},
    }
    samples, ds = run(study, {**SMALL, "measurement": {"snr_db": 60.0}})
    sets = campaign_sets(samples)
    assert [int(np.sum(sets == k)) for k in ("fit", "threshold", "false_alarm")] == [
        n,
        n,
        n,
    ]
    lo, hi = (binomtest_bounds := binomial_interval(round(0.05 * n), n, level=0.999))
    for name in ds.detector.values:
        far = float(ds.false_alarm_rate.sel(detector=name, passes=1))
        assert lo <= far <= hi, (name, far, binomtest_bounds)
    np.testing.assert_array_equal(ds.healthy_count.values, [[n, n, n]])


def test_track_responses_interpolate_exactly():
    s = resolve(SMALL)
    carpet = scenario_carpet(s, seed=4)
    cache = ModelCache()
    cross = cache.crossing(s, damaged=False, track=None)
    car = QuarterCar()
    tr = TrackResponses(cross, car, carpet, "coupled", 0.01)
    for y in (0.9, 1.4137, carpet.y[10]):
        acc, state = tr.at(y)
        direct = simulate_pass(cross, car, carpet.track(y))
        ref = np.stack([direct.body_acceleration, direct.axle_acceleration])
        assert np.max(np.abs(acc - ref)) <= 1e-9 * np.max(np.abs(ref))
        np.testing.assert_allclose(state, direct.initial_state, atol=1e-15)


@pytest.mark.parametrize("model", ["half_car", "articulated_5axle"])
def test_multi_axle_track_responses_interpolate_exactly(model):
    """Every sensor of a multi-axle pass at any y is the interpolation of the passes
    along the carpet's grid lines (the passes are affine in the road)."""
    from bdpd.scenario import axle_spacing, true_vehicle

    s = resolve({**SMALL, "vehicle": {"model": model}})
    carpet = scenario_carpet(s, seed=4)
    cache = ModelCache()
    cross = cache.crossing(s, damaged=False, track=None, axle_spacing=axle_spacing(s))
    truck = true_vehicle(s)
    tr = TrackResponses(cross, truck, carpet, "coupled", 0.01)
    for y in (0.9, 1.4137):
        acc, state = tr.at(y)
        direct = simulate_pass(cross, truck, carpet.track(y))
        ref = np.stack(list(direct.sensor_accelerations().values()))
        assert np.max(np.abs(acc - ref)) <= 1e-9 * np.max(np.abs(ref))
        st = direct.initial_state
        np.testing.assert_allclose(
            state,
            np.concatenate([st.displacement, st.velocity, st.contact_rate]),
            atol=1e-12,
        )


BAD_STUDIES = [
    ({"depths": [0.1, 0.2]}, "include 0"),
    ({"depths": [0.0, 0.3, 0.2]}, "increasing"),
    ({"passes": [0]}, "passes"),
    ({"false_alarm_rate": 1.5}, "false_alarm_rate"),
    ({"uncertainty": {"sigma": 1}}, "uncertainty"),
    ({"outputs": ["bdpd_rms"]}, "outputs"),
    ({"detectors": ["matched"]}, r"det\.detectors: unknown matched"),
    ({"detectors": []}, r"det\.detectors"),
    ({"scan": {"low": 0.6, "high": 0.4}}, r"det\.scan: empty scan range"),
    ({"scan": {"low": 0.0}}, r"det\.scan\.low"),
    ({"roads": 0}, r"det\.roads"),
    ({"uncertainty": {"truck_sd": -0.1}}, r"det\.uncertainty\.truck_sd"),
    (
        {"uncertainty": {"bridge_stiffness": {"sd": -0.01}}},
        r"det\.uncertainty\.bridge_stiffness\.sd",
    ),
    (
        {"uncertainty": {"bridge_mass": {"per": "day"}}},
        r"det\.uncertainty\.bridge_mass\.per",
    ),
    ({"damage_at": {"low": 0.8, "high": 0.2}}, r"det\.damage_at"),
    ({"damage_at": 1.2}, r"det\.damage_at"),
    ({"healthy_pairs": 1}, r"det\.healthy_pairs"),
]


@pytest.mark.parametrize(("change", "match"), BAD_STUDIES)
def test_bad_detection_study(change, match):
    from bdpd.study import StudyError

    with pytest.raises(StudyError, match=match):
        validate_study("det", {"design": "detection", **change}, {})


def test_uncertain_bridge_interpolates_the_forward_model():
    """A true bridge with drawn EI and mass is the quadratic interpolation of forward
    models at mean and mean +- 2 sd: against the direct model at a drawn value its AP
    error is small beside the multipliers' own effect on the AP."""
    from bdpd.detection import (
        BridgeMixture,
        Multiplier,
        lagrange_weights,
        multiplier_nodes,
    )
    from bdpd.inversion import apparent_profile

    s = resolve({**SMALL, "damage": {"depth": 0.3}})
    carpet = scenario_carpet(s, seed=4)
    cache = ModelCache()
    car = QuarterCar()

    def responses(e, m):
        t = {k: dict(v) for k, v in s.items()}
        t["bridge"]["youngs_modulus"] *= e
        t["bridge"]["density"] *= m
        cross = cache.crossing(t, damaged=True, track=None)
        return TrackResponses(cross, car, carpet, "coupled", 0.01)

    def ap(pair):
        acc, state = pair
        return apparent_profile(
            acc[0], acc[1], vehicle=car, dt=0.001, true_state=tuple(state)
        )

    ne = multiplier_nodes(Multiplier(0.97, 0.03))
    nm = multiplier_nodes(Multiplier(1.0, 0.02))
    assert ne == pytest.approx((0.91, 0.97, 1.03)) and multiplier_nodes(None) == (1.0,)
    e, m = 0.97 + 1.3 * 0.03, 1.0 - 0.7 * 0.02
    weights = np.outer(lagrange_weights(ne, e), lagrange_weights(nm, m)).ravel()
    mix = BridgeMixture(tuple(responses(a, b) for a in ne for b in nm), weights)
    y = 1.3
    error = np.max(np.abs(ap(mix.at(y)) - ap(responses(e, m).at(y))))
    effect = np.max(np.abs(ap(responses(e, m).at(y)) - ap(responses(1, 1).at(y))))
    assert error < 0.1 * effect  # measured: 2.2e-6 m against 5.7e-5 m
    # exact at a node
    at_node = BridgeMixture(mix.responses, np.outer([0, 1, 0], [1, 0, 0]).ravel())
    np.testing.assert_array_equal(at_node.at(y)[0], responses(0.97, 0.96).at(y)[0])


def test_roads_positions_and_environmental_variation():
    """roads: K spreads the campaigns over K carpets (POD per road); a damage_at
    range draws each campaign's crack from its grid; per: state stiffness changes
    between visits raise the BDPD spread of healthy campaigns."""
    from bdpd.study.design import damage_grid

    base = {
        "design": "detection",
        "depths": [0.0, 0.3],
        "pairs": 6,
        "healthy_pairs": 6,
        "passes": [1],
        "roads": 3,
        "damage_at": {"low": 0.3, "high": 0.7},
        "detectors": ["bdpd_peak", "oracle_matched"],
        "scan": FEW,
        "bootstrap": 10,
        "uncertainty": {"truck_sd": 0.0, "wander_sigma": None},
    }
    samples, ds = run(base, SMALL)
    np.testing.assert_array_equal(np.bincount(samples.road.values), [8, 8, 8])
    grid = damage_grid((0.3, 0.7))
    assert np.isin(samples.crack_at.values, grid).all()
    assert np.unique(samples.crack_at.values).size > 3
    assert ds.pod_road.dims == ("detector", "passes", "depth", "road")
    assert ds.sizes["road"] == 3
    # without wander or noise, healthy campaigns differ only between roads: none
    healthy = samples.bdpd.values[samples["damage.depth"].values == 0]
    np.testing.assert_array_equal(healthy, 0.0)
    env = {
        **base,
        "roads": 1,
        "damage_at": None,
        "uncertainty": {
            "truck_sd": 0.0,
            "wander_sigma": None,
            "bridge_stiffness": {"mean": 1.0, "sd": 0.03, "per": "state"},
        },
    }
    samples2, _ = run(env, SMALL)
    h2 = samples2.bdpd.values[samples2["damage.depth"].values == 0]
    mult = samples2.bridge_stiffness.values
    assert np.all(mult[:, 0] != mult[:, 1])  # drawn anew for the current state
    assert np.max(np.abs(h2)) > 1e-5  # a healthy bridge 3 % stiffer or softer: BDPD


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"detectors": ["scan", "matched"]}, r"studies\.smoke_detection\.detectors"),
        ({"scan": {"low": 0.5, "high": 0.5}}, r"studies\.smoke_detection\.scan"),
        ({"roads": 0}, r"studies\.smoke_detection\.roads"),
        (
            {"uncertainty": {"bridge_stiffness": {"mean": 1.0, "sd": -0.02}}},
            r"studies\.smoke_detection\.uncertainty\.bridge_stiffness\.sd",
        ),
    ],
)
def test_bad_detection_keys_stop_the_workflow_before_any_job(tmp_path, change, match):
    import re

    from conftest import smoke_config, snakemake, write_config

    cfg = smoke_config()
    cfg["studies"]["smoke_detection"].update(change)
    path = write_config(tmp_path / "bad.yaml", cfg)
    res = snakemake(tmp_path, "-j1", "all", "--configfile", path, check=False)
    assert res.returncode != 0
    assert re.search(match, res.stderr), res.stderr[-2000:]
    assert not (tmp_path / "results").exists()
