"""Batched passes (bdpd.vbi.batch, bdpd.scenario.run_pairs) against the per-pass path.

The batched kernel runs the bridge by its modal recurrence, the per-pass path
(bdpd.vbi.simulate_pass) by the influence matrix built from the same recurrence's
impulse responses: the same Newmark solution summed in another order. Bounds below
are a few times the measured round-off (in brackets); a pass's result must not depend
on the other passes of its batch, bit for bit.
"""

import numpy as np
import pytest

from bdpd.inversion import oscillator_response
from bdpd.newmark import LTIIntegrator
from bdpd.road import iso8608_profile
from bdpd.scenario import (
    ModelCache,
    batchable,
    pair_by_passes,
    resolve,
    resolve_changes,
    run_pair,
    run_pairs,
    scenario_carpet,
)
from bdpd.simulation import beam_bridge
from bdpd.vbi import crossing, simulate_pass
from bdpd.vbi.batch import modal_path, simulate_batch
from bdpd.vehicle import QuarterCar


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.mark.parametrize(
    ("modes", "approach", "exit"),
    [(20, 20.0, 0.0), (None, 5.0, 0.0), (20, 0.0, 2.0)],
)
def test_batch_equals_the_influence_matrix_solver(modes, approach, exit):
    bridge = beam_bridge(span=10, elements=40, modes=modes)
    cross = crossing(bridge, approach=approach, exit=exit)
    path = modal_path(bridge, approach=approach, dt=0.001, exit=exit)
    cars = [QuarterCar(), QuarterCar(body_mass=12000.0, tyre_stiffness=1.5e6)]
    roads = [iso8608_profile(-approach - 1, 14.0, seed=s) for s in (1, 2)]
    r = np.stack([road.elevation(cross.x) for road in roads])
    batch = simulate_batch([path, path], cars, r)
    for i in range(2):
        ref = simulate_pass(cross, cars[i], roads[i])
        # bridge displacement under the wheel, contact force [measured <= 5e-14]
        assert _rel(batch.bridge_displacement[i], ref.bridge_displacement) < 1e-12
        assert _rel(batch.contact_force(i), ref.contact_force) < 1e-12
        assert _rel(batch.states[0, i], ref.body_displacement) < 1e-11
        # accelerations: differences of displacements times 4/dt^2 [<= 8e-11]
        assert _rel(batch.body_acceleration[i], ref.body_acceleration) < 1e-9
        assert _rel(batch.axle_acceleration[i], ref.axle_acceleration) < 1e-10


def test_a_pass_does_not_depend_on_its_batch():
    bridge = beam_bridge(span=10, elements=40, modes=20)
    damaged = beam_bridge(span=10, elements=40, modes=20, damping_ratio=0.05)
    paths = [modal_path(b, approach=10.0, dt=0.001) for b in (bridge, damaged)]
    rng = np.random.default_rng(0)
    r = 1e-3 * rng.standard_normal((5, paths[0].steps))
    cars = [QuarterCar(body_mass=m) for m in (15000.0, 16200.0, 17000.0, 16200.0, 9e3)]
    full = simulate_batch([paths[i % 2] for i in range(5)], cars, r)
    for order in ([3], [4, 3], [3, 0, 1]):
        sub = simulate_batch(
            [paths[i % 2] for i in order], [cars[i] for i in order], r[order]
        )
        k = order.index(3)
        assert np.array_equal(sub.states[:, k], full.states[:, 3])


@pytest.mark.parametrize(("c", "k"), [(1e4, 4e5), (0.0, 4e5), (3e4, 1e3)])
def test_oscillator_recurrence_equals_the_diagonalised_newmark(c, k):
    f = 100 * np.cumsum(np.random.default_rng(1).standard_normal(2001))
    integ = LTIIntegrator(np.array([[664.0]]), np.array([[c]]), np.array([[k]]), 1e-3)
    ref, _, _ = integ.response(f[:, None], np.array([1e-3]), np.array([2e-3]))
    u = oscillator_response(
        f, mass=664.0, damping=c, stiffness=k, dt=1e-3, u0=1e-3, v0=2e-3
    )
    assert _rel(u, ref[:, 0]) < 1e-10  # [measured <= 1.2e-11]


def _rows(kind: str, n: int) -> list[dict]:
    """Rows like those of a design of each type (factors as the default config)."""
    rng = np.random.default_rng(5)
    rows = []
    for i in range(n):
        s = {"bridge": {"elements": 40, "modes": 20}, "road": {"approach": 20.0}}
        if kind == "cartesian":
            s["damage"] = {"depth": [0.0, 0.2][i % 2]}
            s["measurement"] = {"snr_db": [None, 60.0][i // 2 % 2]}
        elif kind == "monte_carlo":
            s["inversion"] = {"body_mass": float(rng.normal(1, 0.1))}
            s["wander"] = {"monitoring": float(rng.normal(0, 0.25))}
        else:  # sobol: every factor varied
            s["damage"] = {"depth": float(rng.uniform(0, 0.5))}
            s["inversion"] = {"tyre_stiffness": float(rng.normal(1, 0.1))}
            s["measurement"] = {"snr_db": float(rng.uniform(40, 80))}
            s["wander"] = {"baseline": float(rng.normal(0, 0.25))}
            s["inversion"]["monitoring_velocity_error"] = float(rng.normal(0, 0.05))
            s["inversion"]["baseline_displacement_error"] = float(rng.normal(0, 5e-3))
        rows.append(s)
    return rows


@pytest.mark.parametrize("kind", ["cartesian", "monte_carlo", "sobol"])
def test_run_pairs_equals_the_per_pass_path(kind):
    rows = _rows(kind, 4 if kind == "cartesian" else 3)
    carpet = scenario_carpet(resolve(rows[0]), seed=3)
    cache = ModelCache()
    batch = run_pairs(rows, seeds=list(range(len(rows))), carpet=carpet, cache=cache)
    for i, s in enumerate(rows):
        ref = pair_by_passes(resolve(s), seed=i, carpet=carpet, cache=cache)
        peak = np.max(np.abs(ref.bdpd))
        # round-off of the accelerations carried through the inversion [<= 5.7e-10
        # of the peak; <= 1e-16 m where the BDPD is exactly zero]
        if peak == 0:
            assert np.max(np.abs(batch[i].bdpd)) <= 1e-15
        else:
            assert np.max(np.abs(batch[i].bdpd - ref.bdpd)) <= 1e-9 * peak
        assert np.max(np.abs(batch[i].bdpd_true - ref.bdpd_true)) <= 1e-12 * max(
            np.max(np.abs(ref.bdpd_true)), 1e-3
        )
        assert batch[i].positions == ref.positions
        # the single-pair API is the batch of one, bit for bit
        one = run_pair(s, seed=i, carpet=carpet, cache=cache)
        assert np.array_equal(one.bdpd, batch[i].bdpd)
        assert one.outputs == batch[i].outputs


def _drift_rows() -> list[dict]:
    """Sobol-like rows with drift removal: inversion start errors make the drift."""
    rng = np.random.default_rng(11)
    rows = []
    for _ in range(3):
        rows.append(
            {
                "bridge": {"elements": 40, "modes": 20},
                "road": {"approach": 40.0},
                "damage": {"depth": float(rng.uniform(0, 0.5))},
                "measurement": {"snr_db": float(rng.uniform(40, 80))},
                "wander": {"monitoring": float(rng.normal(0, 0.25))},
                "inversion": {
                    "drift_removal": "approach",
                    "tyre_stiffness": float(rng.normal(1, 0.1)),
                    "baseline_velocity_error": float(rng.normal(0, 0.05)),
                    "monitoring_displacement_error": float(rng.normal(0, 5e-3)),
                    "monitoring_velocity_error": float(rng.normal(0, 0.05)),
                },
            }
        )
    return rows


def test_run_pairs_removes_the_drift_as_the_per_pass_path():
    rows = _drift_rows()
    assert all(batchable(resolve(s)) for s in rows)
    carpet = scenario_carpet(resolve(rows[0]), seed=3)
    cache = ModelCache()
    batch = run_pairs(rows, seeds=[0, 1, 2], carpet=carpet, cache=cache)
    for i, s in enumerate(rows):
        ref = pair_by_passes(resolve(s), seed=i, carpet=carpet, cache=cache)
        peak = np.max(np.abs(ref.bdpd))
        # the forward passes' round-off as in the pairs without drift removal [the
        # drift step is the same function on the same arrays: <= 1.1e-10 measured]
        assert np.max(np.abs(batch[i].bdpd - ref.bdpd)) <= 1e-9 * peak
        assert batch[i].outputs.keys() == ref.outputs.keys()
        # and the drift removal is done: without it the start errors' drift stays
        s_off = {**s, "inversion": {**s["inversion"], "drift_removal": "none"}}
        off = pair_by_passes(resolve(s_off), seed=i, carpet=carpet, cache=cache)
        assert np.max(np.abs(off.bdpd - ref.bdpd)) > 1e-3 * peak


def test_run_pairs_returns_row_errors_in_place():
    rows = [{"road": {"approach": 20.0}}, {"wander": {"baseline": 9.0}}]
    out = run_pairs(rows, seeds=[0, 1], errors=(ValueError,))
    assert not isinstance(out[0], BaseException)
    assert isinstance(out[1], ValueError) and "wander.baseline" in str(out[1])
    with pytest.raises(ValueError, match="wander.baseline"):
        run_pairs(rows, seeds=[0, 1])


@pytest.mark.parametrize("drift", ["none", "approach"])
def test_run_pairs_runs_lead_in_passes_as_the_per_pass_path(drift):
    rows = _drift_rows()
    for s in rows:
        s["road"]["lead_in"] = 15.0
        s["inversion"]["drift_removal"] = drift
    assert all(batchable(resolve(s)) for s in rows)
    carpet = scenario_carpet(resolve(rows[0]), seed=3)
    cache = ModelCache()
    batch = run_pairs(rows, seeds=[0, 1, 2], carpet=carpet, cache=cache)
    for i, s in enumerate(rows):
        ref = pair_by_passes(resolve(s), seed=i, carpet=carpet, cache=cache)
        peak = np.max(np.abs(ref.bdpd))
        # [<= 1.4e-10 of the peak measured, as the pairs without lead-in]
        assert np.max(np.abs(batch[i].bdpd - ref.bdpd)) <= 1e-9 * peak
        assert np.max(np.abs(batch[i].bdpd_true - ref.bdpd_true)) <= 1e-12 * max(
            np.max(np.abs(ref.bdpd_true)), 1e-3
        )
        assert batch[i].contact_lost == ref.contact_lost
        # the lead-in is driven: without it the pass enters the record otherwise
        s_off = {**s, "road": {**s["road"], "lead_in": 0.0}}
        off = run_pairs([s_off], seeds=[i], carpet=carpet, cache=cache)[0]
        assert np.max(np.abs(off.bdpd - ref.bdpd)) > 1e-6 * peak


def test_run_pairs_fails_a_row_off_its_carpet_as_the_per_pass_path():
    short = {"bridge": {"elements": 40, "modes": 20}, "road": {"approach": 20.0}}
    carpet = scenario_carpet(resolve(short), seed=3)  # 20 m of approach
    rows = [short, {**short, "road": {"approach": 30.0}}]
    out = run_pairs(rows, seeds=[0, 1], carpet=carpet, errors=(ValueError,))
    assert not isinstance(out[0], BaseException)
    with pytest.raises(ValueError) as ref:
        pair_by_passes(resolve(rows[1]), seed=1, carpet=carpet)
    assert isinstance(out[1], ValueError) and str(out[1]) == str(ref.value)
    assert "profile range" in str(out[1])


@pytest.mark.parametrize(
    "changes",
    [
        {"damage.depth": 0.3, "wander.monitoring": 0.1},
        {"bridge.span": 20.0, "vehicle.speed": 20},
        {"vehicle.acceleration": 0.5, "road.exit": 1.0},
        {"vehicle.model": "half_car", "inversion.tyre_damping": 1.1},
    ],
)
def test_resolve_changes_equals_resolve(changes):
    base = {"road": {"approach": 20.0}}
    merged = {"road": dict(base["road"])}
    for path, value in changes.items():
        section, key = path.split(".")
        merged.setdefault(section, {})[key] = value
    assert resolve_changes(resolve(base), changes) == resolve(merged)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"damage.depth": 1.5}, "damage.depth"),
        ({"wander.baseline": 5.0}, "wander.baseline"),
        ({"vehicle.acceleration": 0.5}, "road.exit"),
        ({"damage.span": 2}, "damage.span"),
        ({"nope.key": 1}, "nope.key"),
        ({"inversion.body_pitch_inertia": 1.1}, "quarter_car has no"),
        ({"vehicle.model": "half_car", "vehicle.body_mass": 1.0}, "vehicle.body_mass"),
    ],
)
def test_resolve_changes_refuses_what_resolve_refuses(changes, match):
    with pytest.raises(ValueError, match=match):
        resolve_changes(resolve({}), changes)


def test_plate_paths_at_any_track_equal_the_exact_crossing():
    """Issue 12 item 3: a plate's path at a new transverse position samples the
    modes (and the static flexibility of the others) along the track, no crossing
    build; against the crossing built for that track [measured <= 3e-14]."""
    from bdpd.plate import plate_damage
    from bdpd.simulation import plate_bridge

    damage = plate_damage(0.3, span=10.0, at=0.7, band="third-1")
    bridge = plate_bridge(elements_x=10, elements_y=4, modes=20, damage=damage)
    from bdpd.vbi.batch import static_flexibility

    flex = static_flexibility(bridge)
    car = QuarterCar()
    road = iso8608_profile(-11.0, 14.0, seed=4)
    for y in (0.7, 1.3, 2.05):
        path = modal_path(bridge, approach=10.0, dt=0.001, track=y, flexibility=flex)
        ref = simulate_pass(crossing(bridge, approach=10.0, track=y), car, road)
        batch = simulate_batch([path], [car], road.elevation(path.x)[None])
        assert _rel(batch.bridge_displacement[0], ref.bridge_displacement) < 1e-6
        assert _rel(batch.bridge_displacement[0], ref.bridge_displacement) < 1e-12


def test_plate_pair_with_wander_builds_each_bridge_once():
    s = {
        "bridge": {"model": "plate", "elements": 10, "elements_y": 4},
        "road": {"approach": 10.0},
        "damage": {"depth": 0.2},
    }
    rows = []
    for yb, ym in ((0.0, 0.1), (-0.2, 0.3)):
        rows.append({**s, "wander": {"baseline": yb, "monitoring": ym}})
    cache = ModelCache()
    carpet = scenario_carpet(resolve(s), seed=1)
    out = run_pairs(rows, seeds=[0, 1], carpet=carpet, cache=cache)
    assert len(cache._bridges) == 2  # healthy and damaged, whatever the tracks
    for i, row in enumerate(rows):
        ref = pair_by_passes(resolve(row), seed=i, carpet=carpet)
        peak = np.max(np.abs(ref.bdpd))
        assert np.max(np.abs(out[i].bdpd - ref.bdpd)) <= 1e-9 * peak


def test_cost_model_plate_wander_rebuilds_no_bridge():
    """The cost model follows the batched kernel: a plate's wheel track changes
    only its path (no bridge per row), a crack depth per row one bridge."""
    from bdpd.pipeline import resources
    from bdpd.study import parse_study

    defaults = {"bridge": {"model": "plate", "elements": 20}}
    wander = {"wander.monitoring": {"dist": "blab_litzka"}}
    depth = {"damage.depth": {"dist": "uniform", "low": 0.0, "high": 0.5}}
    plate_w, plate_d = (
        parse_study(
            "s", {"design": "monte_carlo", "samples": 8, "factors": f}, defaults
        )
        for f in (wander, depth)
    )
    assert resources.crossings_rebuilt(plate_w, "plate") == 0
    assert resources.crossings_rebuilt(plate_d, "plate") == 1
    w, d = (resources.evaluation_cost(s, defaults) for s in (plate_w, plate_d))
    assert w.per_row_s < d.per_row_s
