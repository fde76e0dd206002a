"""Positioning errors along the road in detection campaigns (issue 18 item 3)."""

import numpy as np

from bdpd.detection import campaign_chainage_errors
from bdpd.scenario import resolve
from bdpd.study import design_table, evaluate_rows, validate_study
from bdpd.study.seeds import pair_seed

ROAD = {"class": "A", "approach": 60.0, "exit": 15.0}
EXACT = {"truck_sd": 0.0, "wander_sigma": None}


def campaigns(measurement, *, rows=None, passes=(4,)):
    """Samples of a small detection study (no wander, no truck error, 60 dB)."""
    defaults = {
        "bridge": {"elements": 40},
        "road": ROAD,
        "measurement": {"snr_db": 60.0, **measurement},
    }
    study = {
        "design": "detection",
        "depths": [0.0, 0.3],
        "pairs": 2,
        "passes": list(passes),
        "uncertainty": EXACT,
    }
    st = validate_study("det", study, defaults)
    d = design_table("det", st, seed=5)
    rows = range(d.sizes["sample"]) if rows is None else rows
    s = evaluate_rows("det", st, defaults, d, rows, seed=5, log=lambda m: None)
    assert not s.failed.values.any(), s.error.values
    return s, resolve({**defaults, "damage": {"depth": 0.3}})


def test_registered_campaigns_match_correctly_placed_ones_in_the_reference_frame():
    """3 m sigma of declared bridge starts: unregistered, the healthy campaigns'
    BDPD is many times the 30 % crack's; registered onto the first healthy pass,
    every campaign's BDPD is the correctly placed campaign's moved along the span by
    the reference pass's own error (registration is relative), within 1 % of the
    crack's peak, and every shift is found within a millimetre."""
    exact, _ = campaigns({})
    off, _ = campaigns({"chainage_error_sd": 3.0})
    reg, s = campaigns({"chainage_error_sd": 3.0, "registration": "approach"})
    deep = exact["damage.depth"].values == 0.3
    healthy = ~deep
    peak = np.max(np.abs(exact.bdpd.values[deep]))
    assert np.max(np.abs(exact.bdpd.values[healthy])) < 0.2 * peak
    assert np.min(np.max(np.abs(off.bdpd.values[healthy]), axis=1)) > 3 * peak
    assert np.nanmax(reg.registration_shift_error_rms.values) < 1e-3
    assert reg.registration_dropped.values.sum() == 0
    grid = np.linspace(0.0, 10.0, exact.sizes["x"])
    for i, row in enumerate(exact["sample"].values):
        e = campaign_chainage_errors(
            s, 4, seed=pair_seed(5, "det", int(row), "per_sample")
        )
        np.testing.assert_allclose(
            np.sqrt(np.mean(e[0] ** 2, axis=1)),
            reg.chainage_error_rms.values[i],
            rtol=1e-12,
        )
        e_ref = e[0, 0, 0]
        inside = (grid - e_ref >= 0) & (grid - e_ref <= 10.0)
        moved = np.interp(grid[inside] - e_ref, grid, exact.bdpd.values[i])
        np.testing.assert_allclose(
            reg.bdpd.values[i][inside], moved, atol=0.01 * peak, rtol=0
        )


def test_registration_without_positioning_errors_reproduces_the_campaign():
    """Registration of correctly placed passes (each pass inverted on its own,
    registered, averaged on the grid) gives the averaged-acceleration campaign."""
    exact, _ = campaigns({})
    reg, _ = campaigns({"registration": "approach"})
    peak = np.max(np.abs(exact.bdpd.values))
    np.testing.assert_allclose(reg.bdpd.values, exact.bdpd.values, atol=5e-3 * peak)


def test_positioning_errors_do_not_depend_on_chunking():
    """Rows evaluated alone give the same campaigns as the whole design."""
    meas = {"chainage_error_sd": 3.0, "chainage_scale_sd": 0.01}
    whole, _ = campaigns(meas, passes=(2,))
    part, _ = campaigns(meas, rows=range(3, 5), passes=(2,))
    np.testing.assert_array_equal(part.bdpd.values, whole.bdpd.values[3:5])
    np.testing.assert_array_equal(
        part.chainage_scale_rms.values, whole.chainage_scale_rms.values[3:5]
    )
    assert np.all(whole.chainage_scale_rms.values > 0)


def test_registration_with_scale_errors_recovers_the_campaign():
    """An odometer/speed scale error per pass (1 % sigma) as well: with
    ``approach_scale`` every campaign's BDPD is the correctly placed one mapped into
    the reference pass's declared frame ``e_ref + (1 + k_ref) x`` within 2 % of the
    crack's peak (0.4 % measured)."""
    exact, _ = campaigns({})
    meas = {
        "chainage_error_sd": 3.0,
        "chainage_scale_sd": 0.01,
        "registration": "approach_scale",
    }
    reg, s = campaigns(meas)
    assert reg.registration_dropped.values.sum() == 0
    deep = exact["damage.depth"].values == 0.3
    peak = np.max(np.abs(exact.bdpd.values[deep]))
    grid = np.linspace(0.0, 10.0, exact.sizes["x"])
    worst = 0.0
    for i, row in enumerate(exact["sample"].values):
        seed = pair_seed(5, "det", int(row), "per_sample")
        e = campaign_chainage_errors(s, 4, seed=seed)
        x = (grid - e[0, 0, 0]) / (1.0 + e[1, 0, 0])  # true positions of the grid
        inside = (x >= 0) & (x <= 10.0)
        moved = np.interp(x[inside], grid, exact.bdpd.values[i])
        worst = max(worst, np.max(np.abs(reg.bdpd.values[i][inside] - moved)) / peak)
    assert worst < 0.02, worst


def test_ambiguous_passes_are_left_out_never_used():
    """Wheel paths far apart (wander sigma 0.5 m): passes that do not register are
    left out of their state's average and counted (the reference, the first healthy
    pass, never); a campaign left without a current pass fails, saying why."""
    defaults = {
        "bridge": {"elements": 40},
        "road": ROAD,
        "measurement": {
            "snr_db": 60.0,
            "chainage_error_sd": 3.0,
            "registration": "approach",
        },
    }
    study = {
        "design": "detection",
        "depths": [0.0, 0.3],
        "pairs": 2,
        "passes": [4],
        "uncertainty": {"truck_sd": 0.0, "wander_sigma": 0.5},
    }
    st = validate_study("det", study, defaults)
    d = design_table("det", st, seed=5)
    s = evaluate_rows("det", st, defaults, d, range(8), seed=5, log=lambda m: None)
    ok = s.failed.values == 0
    dropped = s.registration_dropped.values[ok]
    assert dropped.sum() > 0
    assert np.all(dropped[:, 0] <= 3) and np.all(dropped[:, 1] <= 3)
    assert np.all(np.isfinite(s.bdpd.values[ok]))
    for err in s.error.values[~ok]:
        assert "every pass of the current state is ambiguous" in str(err)
