"""Apparent profile (paper §4) and BDPD (paper §5) on the paper's runs."""

import numpy as np
import pytest

from bdpd.difference import bdpd, common_grid, indicators
from bdpd.inversion import apparent_profile
from bdpd.road import iso8608_profile
from bdpd.simulation import beam_bridge, beam_damage
from bdpd.vbi import crossing, simulate_pass
from bdpd.vehicle import QuarterCar

CAR = QuarterCar()


@pytest.fixture(scope="module")
def road():
    return iso8608_profile(-101.0, 31.0, road_class="A", seed=20161)


@pytest.fixture(scope="module")
def healthy10():
    return crossing(beam_bridge(span=10))


def invert(res, **kwargs):
    kwargs.setdefault("vehicle", CAR)
    return apparent_profile(
        res.body_acceleration,
        res.axle_acceleration,
        dt=res.time[1] - res.time[0],
        true_state=res.initial_state,
        **kwargs,
    )


@pytest.mark.parametrize("solver", ["coupled", "iterative"])
def test_ap_identity_on_class_a_road(healthy10, road, solver):
    """Noise-free data, true model, true ICs: AP = r + w_b under the wheel."""
    res = simulate_pass(healthy10, CAR, road, solver=solver)
    ap = invert(res)
    truth = res.road_profile + res.bridge_displacement
    assert res.x[0] == pytest.approx(-100.0)
    assert np.max(np.abs(ap - truth)) <= 1e-9
    # the identity is not trivial: the bridge moves the AP by millimetres
    assert np.max(np.abs(res.bridge_displacement)) > 1e-3


def test_ap_is_not_double_integrated_axle_signal(healthy10, road):
    """The force-driven model differs from integrating the axle accelerometer twice
    (which drifts); the identity above would fail for that shortcut."""
    res = simulate_pass(healthy10, CAR, road)
    dt = res.time[1]
    v = np.concatenate(
        [
            [0],
            np.cumsum(
                0.5 * dt * (res.axle_acceleration[1:] + res.axle_acceleration[:-1])
            ),
        ]
    )
    u = res.axle_displacement[0] + np.concatenate(
        [[0], np.cumsum(0.5 * dt * (v[1:] + v[:-1]))]
    )
    assert np.max(np.abs(u - (res.road_profile + res.bridge_displacement))) > 1e-4


def test_zero_initial_conditions_change_aps_not_bdpd(road, healthy10):
    damaged = crossing(beam_bridge(span=10, damage=beam_damage(span=10, depth=0.2)))
    base = simulate_pass(healthy10, CAR, road)
    mon = simulate_pass(damaged, CAR, road)
    grid = common_grid(10.0)
    ap_true = [invert(r) for r in (base, mon)]
    ap_zero = [invert(r, initial_conditions="zero") for r in (base, mon)]
    assert np.max(np.abs(ap_zero[0] - ap_true[0])) > 1e-3  # the APs do change
    d_true = bdpd(base.x, ap_true[0], mon.x, ap_true[1], grid=grid)
    d_zero = bdpd(base.x, ap_zero[0], mon.x, ap_zero[1], grid=grid)
    assert np.max(np.abs(d_zero - d_true)) <= 1e-12


def test_initial_condition_error_mapping(healthy10, road):
    res = simulate_pass(healthy10, CAR, road)
    ap = invert(res)
    ap_err = invert(res, initial_conditions={"displacement": 0.01})
    # a displacement error of both DOFs shifts the rigid-body position only
    np.testing.assert_allclose(ap_err - ap, 0.01, atol=1e-12)
    with pytest.raises(ValueError, match="allowed"):
        invert(res, initial_conditions={"rotation": 1.0})
    with pytest.raises(ValueError, match="'true', 'zero'"):
        invert(res, initial_conditions="exact")


def test_solvers_agree_with_damage_on_class_a_road(road):
    cross = crossing(beam_bridge(span=10, damage=beam_damage(span=10, depth=0.3)))
    a = simulate_pass(cross, CAR, road, solver="coupled")
    b = simulate_pass(cross, CAR, road, solver="iterative", tol=1e-6)
    for name in (
        "body_acceleration",
        "axle_acceleration",
        "bridge_displacement",
        "contact_force",
    ):
        x, y = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(x - y)) <= 1e-3 * np.max(np.abs(x)), name


@pytest.mark.parametrize("span", [10.0, 20.0, 30.0])
def test_bdpd_grows_strictly_with_damage(road, span):
    """Peak |BDPD| is 0 for 0 % and grows strictly for 5 ... 50 % (paper Fig. 7)."""
    healthy = simulate_pass(crossing(beam_bridge(span=span)), CAR, road)
    ap0 = invert(healthy)
    grid = common_grid(span)
    peaks = []
    for depth in np.arange(0.0, 0.501, 0.05):
        cross = crossing(
            beam_bridge(span=span, damage=beam_damage(span=span, depth=depth))
        )
        res = simulate_pass(cross, CAR, road)
        d = bdpd(healthy.x, ap0, res.x, invert(res), grid=grid)
        peaks.append(indicators(grid, d, damage_at=0.7 * span)["bdpd_peak"])
    assert peaks[0] == 0.0
    assert np.all(np.diff(peaks) > 0), peaks
    if span == 10.0:
        # order of magnitude of the paper's Fig. 7a at 20 %: 1e-4 m
        assert round(np.log10(peaks[4])) == -4, peaks[4]


def test_indicators_of_a_known_curve():
    grid = np.linspace(0, 10, 1001)
    curve = -1e-4 * np.sin(np.pi * grid / 10)
    ind = indicators(grid, curve, damage_at=7.0)
    assert ind["bdpd_peak"] == pytest.approx(1e-4)
    assert ind["bdpd_at_damage"] == pytest.approx(-1e-4 * np.sin(0.7 * np.pi))
    assert ind["bdpd_rms"] == pytest.approx(1e-4 / np.sqrt(2), rel=1e-5)


def test_bdpd_interpolates_differently_sampled_passes():
    grid = np.linspace(0, 10, 101)
    xa, xb = np.linspace(-1, 10, 441), np.linspace(-2, 10.0, 97)
    d = bdpd(xa, 2 * xa, xb, 3 * xb, grid=grid)
    np.testing.assert_allclose(d, grid, atol=1e-12)
    with pytest.raises(ValueError, match="not the bridge"):
        bdpd(xa[xa < 5], 2 * xa[xa < 5], xb, xb, grid=grid)


def test_bad_run_input():
    bridge = beam_bridge(span=10)
    for kwargs, match in [
        ({"speed": 0}, "speed"),
        ({"speed": -25}, "speed"),
        ({"dt": 0}, "dt"),
        ({"approach": -1}, "approach"),
        ({"dt": 1.0}, "dt"),
    ]:
        with pytest.raises(ValueError, match=match):
            crossing(bridge, **kwargs)
