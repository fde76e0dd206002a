"""Initial conditions that do not cancel by construction (issue 17 item 4).

A pass with ``road.lead_in`` starts from rest on its own lead-in road and enters the
record in its own state; the inversion either knows that state (``true``, plus the
configured errors), assumes rest (``zero``), or assumes rest and removes the drift
fitted on the approach (``drift_removal: approach``).
"""

import numpy as np
import pytest

from bdpd.scenario import (
    JoinedProfile,
    ModelCache,
    lead_in_road,
    resolve,
    run_pair,
    scenario_carpet,
    scenario_pass,
)

BASE = {
    "bridge": {"elements": 40},
    "road": {"approach": 40.0},
    "damage": {"depth": 0.2},
}


def pair(lead_in=0.0, **inversion):
    s = {**BASE, "road": {**BASE["road"], "lead_in": lead_in}, "inversion": inversion}
    return run_pair(s, seed=3)


def peak(a):
    return float(np.max(np.abs(a)))


def test_lead_in_zero_is_todays_pass_bit_for_bit():
    ref = run_pair(BASE, seed=3)
    assert np.array_equal(pair(0.0).bdpd, ref.bdpd)
    # and today's zero initial conditions cancel exactly (both passes start at rest)
    assert peak(pair(0.0, initial_conditions="zero").bdpd - ref.bdpd) < 1e-15


def test_true_initial_conditions_reproduce_the_ap_identity_after_a_lead_in():
    """AP = road + bridge displacement under the wheel (paper Eq. 9) to <= 1e-9 m
    when the inversion starts from the state the vehicle entered the record in."""
    s = resolve({**BASE, "road": {**BASE["road"], "lead_in": 50.0}})
    carpet = scenario_carpet(s, seed=1)
    m = scenario_pass(
        s,
        which="baseline",
        damaged=False,
        carpet=carpet,
        cache=ModelCache(),
        lead_in_seed=9,
    )
    f = m.forward
    assert f.x[0] == pytest.approx(-40.0)
    assert abs(f.initial_state[2]) > 1e-3  # it enters moving (measured 0.077 m/s)
    assert peak(m.ap - (f.road_profile + f.bridge_displacement)) <= 1e-9


def test_zero_initial_conditions_drift_and_the_approach_removes_it():
    """With a lead-in, 'zero' no longer cancels: the BDPD is off by 0.22 m (the
    velocity error drifts along the record); the approach drift removal brings it
    within 5 % of the true-state BDPD's peak (measured 1.6 %)."""
    true = pair(50.0).bdpd
    zero = pair(50.0, initial_conditions="zero").bdpd
    fixed = pair(50.0, initial_conditions="zero", drift_removal="approach").bdpd
    assert peak(zero - true) > 100 * peak(true)
    assert peak(fixed - true) <= 0.05 * peak(true)


def test_initial_state_errors_add_a_drift_growing_along_the_span():
    """A velocity error dv of the monitoring pass's assumed state integrates to
    dv t in the AP: the BDPD changes by dv (x + approach) / speed, linear in x."""
    dv = 0.01
    base = pair(50.0)
    err = pair(50.0, monitoring_velocity_error=dv)
    change = err.bdpd - base.bdpd
    expected = dv * (err.x + 40.0) / 25.0
    np.testing.assert_allclose(change, expected, rtol=1e-6, atol=1e-12)
    du = 0.003
    off = pair(50.0, baseline_displacement_error=du).bdpd - base.bdpd
    np.testing.assert_allclose(off, -du, rtol=1e-6)


def test_campaign_lead_in_is_exact_superposition():
    """A detection pass with lead-in road j is the cached pass plus the lead-in's
    response: equal to the direct simulation on the joined road."""
    from bdpd.detection import LeadInBank, TrackResponses
    from bdpd.scenario import build_crossing
    from bdpd.vbi import simulate_pass
    from bdpd.vehicle import QuarterCar

    s = resolve({**BASE, "road": {**BASE["road"], "lead_in": 30.0}})
    carpet = scenario_carpet(s, seed=2)
    car = QuarterCar()
    cross = build_crossing(s, damaged=True, track=None)
    longer = {k: dict(v) for k, v in s.items()}
    longer["road"]["approach"] = 70.0
    long_cross = build_crossing(longer, damaged=True, track=None)
    roads = [lead_in_road(s, seed=j) for j in range(2)]
    bank = LeadInBank(long_cross, car, "coupled", 0.01, roads, -40.0, cross.x)
    tr = TrackResponses(cross, car, carpet, "coupled", 0.01, bank)
    y = 1.37
    acc, state = tr.at(y, 1)
    direct = simulate_pass(
        long_cross, car, JoinedProfile(roads[1], carpet.track(y), x_join=-40.0)
    )
    i0 = int(np.searchsorted(direct.x, -40.0 - 1e-9))
    ref = np.stack([direct.body_acceleration, direct.axle_acceleration])[:, i0:]
    assert ref.shape == acc.shape
    assert peak(acc - ref) <= 1e-9 * peak(ref)
    ref_state = (
        direct.body_displacement[i0],
        direct.axle_displacement[i0],
        direct.body_velocity[i0],
        direct.axle_velocity[i0],
    )
    np.testing.assert_allclose(state, ref_state, rtol=1e-9, atol=1e-12)


def test_bad_initial_condition_keys():
    with pytest.raises(ValueError, match="road.lead_in"):
        resolve({"road": {"lead_in": -1.0}})
    with pytest.raises(ValueError, match="inversion.drift_removal"):
        resolve({"inversion": {"drift_removal": "linear"}})
    with pytest.raises(ValueError, match="inversion.drift_removal"):
        resolve(
            {"road": {"approach": 10.0}, "inversion": {"drift_removal": "approach"}}
        )
    with pytest.raises(ValueError, match="inversion.monitoring_velocity_error"):
        resolve({"inversion": {"monitoring_velocity_error": float("nan")}})
