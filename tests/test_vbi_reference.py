"""Cross-validation against the peer program VBI-2D and the closed-form moving force.

Data: tests/data/*.csv, copied from shared/reference (see REFERENCE_README.md there:
10 m beam, 100 elements, undamped, quarter car at 25 m/s, smooth road, no approach,
dt = 1 ms, 0.4 s window, VBI-2D commit 1d36c83 under GNU Octave 7.3.0).
"""

import numpy as np
import pytest

from bdpd.road import SmoothProfile
from bdpd.simulation import beam_bridge
from bdpd.vbi import ConvergenceError, crossing, simulate_pass
from bdpd.vehicle import QuarterCar

SIGNALS = {
    "a_body_up_mps2": "body_acceleration",
    "a_axle_up_mps2": "axle_acceleration",
    "w_under_wheel_up_m": "bridge_displacement",
    "contact_force_on_bridge_up_N": "contact_force",
    "w_mid_up_m": "probe_displacement",
    "u_body_up_m": "body_displacement",
    "u_axle_up_m": "axle_displacement",
}


@pytest.fixture(scope="module")
def reference_crossing():
    bridge = beam_bridge(span=10, elements=100, damping_ratio=0.0)  # all modes: full FE
    return crossing(bridge, speed=25.0, approach=0.0, dt=1e-3)


def max_relative_error(ours, theirs):
    """max |ours - theirs| / max |theirs| (relative to the signal's peak)."""
    return np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs))


@pytest.mark.parametrize(
    ("solver", "tol", "file"),
    [
        ("coupled", 0.01, "vbi2d_qcar_smooth_coupled_dt1e-3.csv"),
        ("iterative", 1e-10, "vbi2d_qcar_smooth_coupled_dt1e-3.csv"),
        ("iterative", 1e-10, "vbi2d_qcar_smooth_fulliter_dt1e-3.csv"),
    ],
)
def test_quarter_car_matches_vbi2d(reference, reference_crossing, solver, tol, file):
    ref = reference(file)
    res = simulate_pass(
        reference_crossing, QuarterCar(), SmoothProfile(), solver=solver, tol=tol
    )
    np.testing.assert_allclose(res.time, ref["t_s"], atol=1e-12)
    np.testing.assert_allclose(res.x, ref["x_wheel_m"], atol=1e-9)
    for column, attr in SIGNALS.items():
        err = max_relative_error(getattr(res, attr), ref[column])
        assert err <= 1e-6, (
            f"{solver}: {attr} differs from VBI-2D by {err:.2e} of its peak"
        )


def test_moving_force_matches_vbi2d_and_analytical_series(
    reference, reference_crossing
):
    """Constant force 165 789 N (no interaction): midspan displacement."""
    cross = reference_crossing
    force = np.full(cross.steps - cross.first_on_bridge, -165_789.0)
    w_mid = cross.probe_influence @ force
    fe = reference("vbi2d_movingforce_novbi_dt1e-3.csv")["w_mid_up_m"]
    assert max_relative_error(w_mid, fe) <= 1e-6
    exact = reference("analytical_movingforce_fryba_dt1e-3.csv")[
        "w_mid_up_m_P165789N_50modes"
    ]
    assert max_relative_error(w_mid, exact) <= 2e-3


def test_iterative_paper_tolerance_is_close_but_not_exact(
    reference, reference_crossing
):
    """With the paper's 1 % criterion the iteration stops early; it is still close."""
    ref = reference("vbi2d_qcar_smooth_coupled_dt1e-3.csv")
    res = simulate_pass(
        reference_crossing, QuarterCar(), SmoothProfile(), solver="iterative", tol=0.01
    )
    assert res.iterations >= 2
    assert max_relative_error(res.bridge_displacement, ref["w_under_wheel_up_m"]) < 0.01


def test_iterative_raises_when_it_cannot_converge(reference_crossing):
    with pytest.raises(ConvergenceError, match="did not converge"):
        simulate_pass(
            reference_crossing,
            QuarterCar(),
            SmoothProfile(),
            solver="iterative",
            tol=1e-12,
            max_iterations=2,
        )


def test_unknown_solver_rejected(reference_crossing):
    with pytest.raises(ValueError, match="coupled, iterative"):
        simulate_pass(
            reference_crossing, QuarterCar(), SmoothProfile(), solver="monolithic"
        )


def test_truncated_modes_with_static_correction_match_full_model():
    """The studies' default (20 modes + static correction) against all 200 modes."""
    from bdpd.inversion import apparent_profile
    from bdpd.road import iso8608_profile
    from bdpd.simulation import beam_damage

    road = iso8608_profile(-101, 11, road_class="A", seed=3)
    car = QuarterCar()
    out = {}
    for modes in (None, 20):
        for depth in (0.0, 0.2):
            bridge = beam_bridge(
                span=10, modes=modes, damage=beam_damage(span=10, depth=depth)
            )
            res = simulate_pass(crossing(bridge), car, road)
            ap = apparent_profile(
                res.body_acceleration,
                res.axle_acceleration,
                vehicle=car,
                dt=1e-3,
                true_state=res.initial_state,
            )
            out[modes, depth] = res, ap
    for depth in (0.0, 0.2):
        full, trunc = out[None, depth][0], out[20, depth][0]
        for name in (
            "bridge_displacement",
            "axle_acceleration",
            "body_acceleration",
            "probe_displacement",
        ):
            assert (
                max_relative_error(getattr(trunc, name), getattr(full, name)) < 2e-6
            ), name
    bd = {m: out[m, 0.2][1] - out[m, 0.0][1] for m in (None, 20)}
    assert np.max(np.abs(bd[20] - bd[None])) < 1e-9  # BDPD peak ~3e-4 m
    assert beam_bridge(span=10, modes=20).truncated


# --- time-step convergence against VBI-2D at dt = 0.1 ms ---------------------------


@pytest.fixture(scope="module")
def fine_reference(reference):
    return reference("vbi2d_qcar_smooth_coupled_dt1e-4.csv")


def test_quarter_car_matches_vbi2d_at_a_tenth_of_a_millisecond(
    reference, fine_reference
):
    """The same run at dt = 0.1 ms (4001 samples): the two programs still agree.

    Observed: 1.4e-6 of the peak in the body acceleration (8.6e-8 m s-2), <= 1.6e-7
    in every other signal; the files carry 11 significant digits.
    """
    bridge = beam_bridge(span=10, elements=100, damping_ratio=0.0)
    cross = crossing(bridge, speed=25.0, approach=0.0, dt=1e-4)
    res = simulate_pass(cross, QuarterCar(), SmoothProfile())
    np.testing.assert_allclose(res.time, fine_reference["t_s"], atol=1e-12)
    for column, attr in SIGNALS.items():
        err = max_relative_error(getattr(res, attr), fine_reference[column])
        assert err <= 2e-6, f"{attr} differs from VBI-2D (0.1 ms) by {err:.2e}"
    force = np.full(cross.steps - cross.first_on_bridge, -165_789.0)
    w_mid = cross.probe_influence @ force
    fe = reference("vbi2d_movingforce_novbi_dt1e-4.csv")["w_mid_up_m"]
    assert max_relative_error(w_mid, fe) <= 1e-6
    exact = reference("analytical_movingforce_fryba_dt1e-4.csv")[
        "w_mid_up_m_P165789N_50modes"
    ]
    # 50-mode series vs the 100-element FE: 5.6e-5 at 0.1 ms (1.6e-3 at 1 ms)
    assert max_relative_error(w_mid, exact) <= 2e-4


def test_default_time_step_error_against_the_converged_vbi2d_run(
    fine_reference, reference_crossing
):
    """The studies' 1 ms step against VBI-2D at 0.1 ms (time-step converged).

    Newmark's average acceleration rule is second order: halving dt from 2 ms to
    1 ms to 0.5 ms divides the body-acceleration error by ~4 (observed 3.9, 4.2), and
    the 1 ms error is below the paper's own 1 % convergence criterion (observed: body
    acceleration 0.22 %, axle acceleration 0.69 %, midspan displacement 0.15 %,
    contact force 0.006 % of their peaks).
    """
    bridge = reference_crossing.bridge
    err = {}
    for dt, every in ((2e-3, 20), (1e-3, 10), (5e-4, 5)):
        cross = (
            reference_crossing
            if dt == 1e-3
            else crossing(bridge, speed=25.0, approach=0.0, dt=dt)
        )
        res = simulate_pass(cross, QuarterCar(), SmoothProfile())
        np.testing.assert_allclose(res.time, fine_reference["t_s"][::every], atol=1e-12)
        err[dt] = {
            attr: max_relative_error(getattr(res, attr), fine_reference[col][::every])
            for col, attr in SIGNALS.items()
        }
    body = [err[dt]["body_acceleration"] for dt in (2e-3, 1e-3, 5e-4)]
    for coarse, fine in zip(body[:-1], body[1:], strict=True):
        assert 3.0 < coarse / fine < 5.0, f"not second order: {body}"
    for attr in ("body_acceleration", "axle_acceleration", "probe_displacement"):
        assert err[1e-3][attr] < 0.01, (attr, err[1e-3][attr])
