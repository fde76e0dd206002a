"""Study designs, config validation and the Sobol pipeline (package level)."""

import math

import numpy as np
import pytest

from bdpd.study import (
    StudyError,
    design_table,
    evaluate_rows,
    gather,
    n_evaluations,
    sobol_indices,
    summary,
    validate_study,
)

SMALL = {"bridge": {"elements": 40}, "road": {"approach": 20.0}}


def run_study(name, study, defaults=None, *, seed=11, chunk=None):
    study = validate_study(name, study, defaults or {})
    design = design_table(name, study, seed=seed)
    n = design.sizes["sample"]
    chunk = chunk or n
    parts = [
        evaluate_rows(
            name,
            study,
            defaults or {},
            design,
            range(a, min(a + chunk, n)),
            seed=seed,
            log=lambda m: None,
        )
        for a in range(0, n, chunk)
    ]
    return study, gather(parts, design=design)


def test_ishigami_indices_recovered():
    """Analytic Ishigami indices (a = 7, b = 0.1), SALib-style tolerances."""
    a, b = 7.0, 0.1
    v1 = 0.5 * (1 + b * math.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * math.pi**8 * (1 / 18 - 1 / 50)
    var = v1 + v2 + v13
    s1 = np.array([v1, v2, 0.0]) / var
    st = np.array([v1 + v13, v2, v13]) / var
    box = {"dist": "uniform", "low": -math.pi, "high": math.pi}
    study, samples = run_study(
        "ishigami",
        {
            "design": "sobol",
            "model": "ishigami",
            "n_base": 4096,
            "factors": {"x1": box, "x2": box, "x3": box},
        },
    )
    ds = sobol_indices(samples, study, seed=11).isel(n_base=-1).sel(output="ishigami")
    np.testing.assert_allclose(ds.S1, s1, atol=5e-2, rtol=1e-1)
    np.testing.assert_allclose(ds.ST, st, atol=5e-2, rtol=1e-1)
    # the convergence axis holds smaller prefixes of the same sample
    full = sobol_indices(samples, study, seed=11)
    assert list(full.n_base.values)[-1] == 4096 and 8 in full.n_base.values


def test_sobol_refuses_nan_and_names_samples():
    box = {"dist": "uniform", "low": -math.pi, "high": math.pi}
    study, samples = run_study(
        "ishigami",
        {
            "design": "sobol",
            "model": "ishigami",
            "n_base": 8,
            "factors": {"x1": box, "x2": box, "x3": box},
        },
    )
    samples["ishigami"].values[[3, 17]] = np.nan
    with pytest.raises(ValueError, match=r"\[3, 17\]"):
        sobol_indices(samples, study, seed=11)


def test_damage_dominates_peak_and_wander_dominates_error():
    """Paper-consistent global sensitivities on the real model (10 m beam)."""
    truck = {
        f"inversion.{p}": {"dist": "normal", "mean": 1.0, "sd": 0.1}
        for p in (
            "body_mass",
            "axle_mass",
            "suspension_stiffness",
            "suspension_damping",
            "tyre_stiffness",
        )
    }
    factors = {"damage.depth": {"dist": "uniform", "low": 0.0, "high": 0.5}, **truck}
    defaults = {**SMALL, "measurement": {"snr_db": 60.0}}
    study, samples = run_study(
        "gsa_a",
        {"design": "sobol", "n_base": 32, "factors": factors, "outputs": ["bdpd_peak"]},
        defaults,
    )
    ds = sobol_indices(samples, study, seed=11).isel(n_base=-1).sel(output="bdpd_peak")
    st = dict(zip(ds.factor.values, ds.ST.values, strict=True))
    assert st["damage.depth"] > 0.8, st
    assert max(v for k, v in st.items() if k != "damage.depth") < 0.1, st

    factors.update(
        {
            "wander.baseline": {"dist": "blab_litzka"},
            "wander.monitoring": {"dist": "blab_litzka"},
        }
    )
    study, samples = run_study(
        "gsa_b",
        {
            "design": "sobol",
            "n_base": 32,
            "factors": factors,
            "outputs": ["bdpd_error"],
        },
        defaults,
    )
    ds = sobol_indices(samples, study, seed=11).isel(n_base=-1).sel(output="bdpd_error")
    st = dict(zip(ds.factor.values, ds.ST.values, strict=True))
    wander = st["wander.baseline"] + st["wander.monitoring"]
    assert wander > 0.8 and all(
        wander > 3 * v for k, v in st.items() if not k.startswith("wander")
    ), st


def test_results_do_not_depend_on_chunking():
    spec = {
        "design": "monte_carlo",
        "samples": 7,
        "factors": {"inversion.body_mass": {"dist": "normal", "mean": 1, "sd": 0.1}},
    }
    defaults = {**SMALL, "damage": {"depth": 0.2}, "measurement": {"snr_db": 60.0}}
    _, a = run_study("mc", spec, defaults, chunk=7)
    _, b = run_study("mc", spec, defaults, chunk=3)
    for v in ("bdpd_peak", "bdpd", "inversion.body_mass"):
        np.testing.assert_array_equal(a[v].values, b[v].values)


def test_cartesian_summary_per_level():
    spec = {"design": "cartesian", "levels": {"damage.depth": [0.0, 0.1, 0.3]}}
    study, samples = run_study("cart", spec, SMALL)
    assert samples.sizes["sample"] == 3 == n_evaluations(study)
    s = summary(samples, study)
    peaks = s.bdpd_peak_mean.values
    assert peaks[0] == 0 and peaks[1] < peaks[2]
    np.testing.assert_array_equal(s["damage.depth"].values, [0.0, 0.1, 0.3])


def test_design_sizes_and_seeding():
    f = {
        "damage.depth": {"dist": "uniform", "low": 0, "high": 0.5},
        "wander.monitoring": {"dist": "blab_litzka"},
    }
    sob = validate_study("s", {"design": "sobol", "n_base": 16, "factors": f})
    assert n_evaluations(sob) == 16 * 4
    assert n_evaluations({**sob, "second_order": True}) == 16 * 6
    d1, d2 = design_table("s", sob, seed=5), design_table("s", sob, seed=5)
    np.testing.assert_array_equal(d1["damage.depth"], d2["damage.depth"])
    assert not np.array_equal(
        d1["damage.depth"], design_table("s", sob, seed=6)["damage.depth"]
    )
    w = d1["wander.monitoring"].values
    assert np.all(np.abs(w) <= 0.25 / math.sqrt(2) * math.log(1 / 0.013) + 1e-12)
    mc = validate_study(
        "m",
        {
            "design": "monte_carlo",
            "samples": 5000,
            "factors": {
                "inversion.body_mass": {"dist": "normal", "mean": 1.0, "sd": 0.1}
            },
        },
    )
    x = design_table("m", mc, seed=5)["inversion.body_mass"].values
    assert abs(x.mean() - 1) < 3 * 0.1 / math.sqrt(5000) and abs(x.std() - 0.1) < 0.005


@pytest.mark.parametrize(
    ("study", "match"),
    [
        ({}, "empty study"),
        ({"design": "latin"}, "design must be one of"),
        (
            {
                "design": "sobol",
                "n_base": 100,
                "factors": {"damage.depth": {"dist": "uniform", "low": 0, "high": 0.5}},
            },
            "n_base must be a power of 2",
        ),
        (
            {
                "design": "sobol",
                "n_base": 64,
                "factors": {
                    "damage.severity": {"dist": "uniform", "low": 0, "high": 0.5}
                },
            },
            "damage.severity",
        ),
        (
            {
                "design": "monte_carlo",
                "samples": 10,
                "factors": {"damage.depth": {"dist": "normal", "mean": 0.2}},
            },
            "needs mean, sd; missing sd",
        ),
        (
            {
                "design": "monte_carlo",
                "samples": 10,
                "factors": {"damage.depth": {"dist": "weibull"}},
            },
            "dist: one of",
        ),
        ({"design": "cartesian", "levels": {}}, "levels"),
        (
            {"design": "cartesian", "levels": {"damage.depth": [0.1]}, "samples": 3},
            "unknown key",
        ),
        (
            {
                "design": "cartesian",
                "levels": {"damage.depth": [0.1]},
                "damage": {"severity": 1},
            },
            "damage.severity",
        ),
        (
            {
                "design": "sobol",
                "n_base": 8,
                "factors": {"damage.depth": {"dist": "uniform", "low": 0, "high": 0.5}},
                "outputs": ["peak"],
            },
            "outputs",
        ),
        (
            {
                "design": "sobol",
                "n_base": 8,
                "factors": {"damage.depth": {"dist": "uniform", "low": 0, "high": 0.5}},
                "realisations": "per_sample",
            },
            "realisations must be common",
        ),
    ],
)
def test_bad_study_named(study, match):
    with pytest.raises(StudyError, match=match) as info:
        validate_study("bad", study, {})
    assert "studies.bad" in str(info.value)


def test_failed_rows_are_recorded_alike_for_pairs_and_campaigns(tmp_path):
    """A wheel off the road carpet fails its row, not the job: NaN, failed, error."""
    from bdpd.io import write_netcdf
    from bdpd.study import detection_dataset

    far = {"dist": "uniform", "low": 40.0, "high": 50.0}
    pair = {
        "design": "monte_carlo",
        "samples": 3,
        "factors": {"wander.monitoring": far},
    }
    campaign = {
        "design": "detection",
        "depths": [0.0, 0.3],
        "pairs": 3,
        "uncertainty": {"truck_sd": 0.0, "wander_sigma": 100.0},
    }
    for spec in (pair, campaign):
        study, samples = run_study(spec["design"], spec, SMALL)
        failed = samples.failed.values == 1
        assert failed.any(), spec["design"]
        for o in study.get("outputs", ["bdpd_peak", "crack_at"]):
            assert np.array_equal(np.isnan(samples[o].values), failed), o
        errors = samples.error.values
        assert all(("carpet" in e) == f for e, f in zip(errors, failed, strict=True))
        assert samples.attrs["failed_samples"] == int(failed.sum())
        write_netcdf(samples, tmp_path / f"{spec['design']}.nc")  # NaN allowed there
    with pytest.raises(ValueError, match="NaN/inf.*first errors"):
        detection_dataset(samples, study, seed=11)


def test_named_streams_keep_their_spawn_keys():
    """Seeds are part of the results: stream numbers and keys must not move."""
    import zlib

    from bdpd.study import Stream, pair_seed, stream_seed, study_seed

    key = zlib.crc32(b"s")
    assert study_seed(7, "s").spawn_key == (key,)
    assert [int(s) for s in Stream] == [0, 1, 2, 3]
    assert stream_seed(7, "s", Stream.ROAD).spawn_key == (key, 1)
    assert pair_seed(7, "s", 5, "per_sample").spawn_key == (key, 2, 5)
    assert pair_seed(7, "s", 5, "common").spawn_key == (key, 2, 0)
    assert stream_seed(7, "s", Stream.BOOTSTRAP).entropy == 7


def test_validated_study_round_trips_through_its_plain_form():
    from bdpd.study import SobolStudy, parse_study

    spec = {
        "design": "sobol",
        "n_base": 8,
        "factors": {"damage.depth": {"dist": "uniform", "low": 0, "high": 0.5}},
        "damage": {"at": 0.4},
    }
    study = parse_study("s", spec, SMALL)
    assert isinstance(study, SobolStudy) and study.per_base == 3
    plain = validate_study("s", spec, SMALL)
    assert plain == study.to_dict()
    assert plain["factors"] == spec["factors"] and plain["damage"] == {"at": 0.4}
    assert plain["realisations"] == "common" and plain["num_resamples"] == 200
    assert validate_study("s", plain, SMALL) == plain  # idempotent
    assert n_evaluations(plain) == n_evaluations(study) == 24
