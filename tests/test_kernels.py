"""The compiled kernels (bdpd.vbi.kernels) against independent implementations.

* the general kernel (d DOFs, c contacts) against the multi-axle coupled solver of
  bdpd.vbi.axles (influence of every axle on every other through the bridge, static
  flexibility of the truncated modes) and against the quarter car's own kernel;
* the grid spline against scipy's CubicSpline (bdpd.difference.on_grid);
* the compiled inversion against its numpy formulation (trapezoidal cumulative sums
  and the stroke oscillator's lfilter recurrence, bdpd.inversion.oscillator_response).

Bounds are a few times the measured round-off (in brackets).
"""

import numpy as np
import pytest

from bdpd.difference import on_grid
from bdpd.inversion import apparent_profile, oscillator_response
from bdpd.road import iso8608_profile
from bdpd.simulation import beam_bridge
from bdpd.vbi import axle_crossing, simulate_axles
from bdpd.vbi.batch import modal_path, simulate_batch
from bdpd.vbi.kernels import GridSpline, coupled_passes, vehicle_step
from bdpd.vehicle import HalfCar, QuarterCar
from bdpd.vehicle.linear import as_linear


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.fixture(scope="module")
def road():
    return iso8608_profile(-40.0, 25.0, road_class="A", seed=7)


def test_general_kernel_equals_the_multi_axle_solver(road):
    """A half car (two contacts, four DOFs) over a 20-mode beam: the general kernel
    with the crossing's cross-flexibility per step equals simulate_axles' coupled
    solver [measured: w 9.5e-14, displacements 8.8e-13, accelerations 1e-12 of their
    peaks]."""
    bridge = beam_bridge(span=10, elements=40, modes=20)
    car = HalfCar()
    lin = as_linear(car)
    cross = axle_crossing(bridge, lin.axle_spacing, approach=20.0)
    ref = simulate_axles(cross, car, road)
    m, c, k = lin.full_matrices()
    arrays = vehicle_step(
        m, c, k, lin.tyre_map, lin.tyre_stiffness, lin.static_loads, cross.dt
    )
    r = road.elevation(cross.x.ravel()).reshape(cross.x.shape)
    u0 = np.linalg.solve(k, lin.tyre_map.T @ (lin.tyre_stiffness * r[0]))
    d, na = lin.dofs, lin.axles
    out = np.empty((3 * d + na, 1, cross.steps))
    forces = np.empty((1, cross.steps, na))
    modal = np.empty((1, cross.steps - cross.start, 2, cross.shapes.shape[2]))
    w, h0 = cross.step
    coupled_passes(
        out,
        forces,
        modal,
        np.concatenate([u0, np.zeros(d)])[None],
        np.ascontiguousarray(np.hstack([r, np.zeros_like(r)]))[None],
        cross.dt,
        np.zeros(1, dtype=np.int64),
        *(np.ascontiguousarray(a[None]) for a in arrays),
        np.zeros(1, dtype=np.int64),
        cross.start,
        np.ascontiguousarray(cross.rows[None]),
        np.ascontiguousarray(np.concatenate([cross.gu, cross.gd], axis=1)[None]),
        np.ones((1, cross.steps - cross.start, na), dtype=bool),
        np.ascontiguousarray(w[None]),
        np.ascontiguousarray(h0[None]),
        True,
    )
    assert _rel(out[3 * d :, 0].T, ref.bridge_displacement) < 1e-12
    assert _rel(out[:d, 0].T, ref.displacement) < 5e-12
    assert _rel(out[2 * d : 3 * d, 0].T, ref.acceleration) < 1e-11
    assert _rel(forces[0], ref.contact_force) < 1e-12
    # both axles load the bridge under the other: a real c x c coupling
    assert np.abs(cross.gu[:, 0, 1]).max() > 0


BOUNDS = (5e-12, 5e-12, 1e-11, 1e-11, 5e-10, 5e-12, 1e-13)
"""Of u_b, u_a, v_b, v_a, a_b, a_a, w_b [measured: 7e-13, 1.2e-13, 2.1e-12, 1.3e-13,
3.1e-11, 5.4e-13, 1e-14]: the general kernel records the Newmark recurrence's
``a = 4/dt^2 du - 4/dt v - a``, whose round-off walks (as in test_batch), the
quarter-car kernel the equation of motion's."""


def test_general_kernel_equals_the_quarter_car_kernel(road):
    """The same quarter-car passes through the general loops and the scalar kernel
    used by simulate_batch (the same Newmark step in another order of operations)."""
    bridge = beam_bridge(span=10, elements=40, modes=20)
    path = modal_path(bridge, approach=20.0, dt=0.001, exit=3.0)
    cars = [QuarterCar(), QuarterCar(body_mass=9000.0, suspension_damping=2e4)]
    r = np.stack([road.elevation(path.x), 0.5 * road.elevation(path.x + 0.3)])
    batch = simulate_batch([path, path], cars, r)
    for i, car in enumerate(cars):
        m, c, k = car.matrices()
        arrays = vehicle_step(
            m, c, k, [[0.0, 1.0]], [car.tyre_stiffness], [car.weight], path.dt
        )
        out = np.empty((7, 1, path.steps))
        coupled_passes(
            out,
            np.empty((1, path.steps, 1)),
            np.empty((1, path.samples_on_bridge, 2, path.phi.shape[1])),
            np.array([[r[i, 0], r[i, 0], 0.0, 0.0]]),
            np.ascontiguousarray(np.stack([r[i], np.zeros_like(r[i])], axis=1)[None]),
            path.dt,
            np.zeros(1, dtype=np.int64),
            *(np.ascontiguousarray(a[None]) for a in arrays),
            np.zeros(1, dtype=np.int64),
            path.first_on_bridge,
            np.ascontiguousarray(
                np.stack([path.phi, np.zeros_like(path.phi)], axis=1)[None]
            ),
            np.ascontiguousarray(
                np.stack([path.diagonal, np.zeros_like(path.diagonal)], axis=1)[
                    None, :, :, None
                ]
            ),
            np.ones((1, path.samples_on_bridge, 1), dtype=bool),
            np.ascontiguousarray(path.step[None]),
            np.ascontiguousarray(path.h0[None]),
            False,
        )
        for row, bound in enumerate(BOUNDS):
            assert _rel(out[row, 0], batch.states[row, i]) < bound, row


@pytest.mark.parametrize("kind", ["paper", "other_spacing", "accelerating"])
def test_grid_spline_equals_on_grid(kind):
    """GridSpline (factorised once, compiled substitution per row) against
    on_grid's scipy CubicSpline [measured <= 2e-16 of the peak]."""
    rng = np.random.default_rng(3)
    t = np.arange(4401) * 0.001
    x = {
        "paper": -100.0 + 25.0 * t,
        "other_spacing": -90.0 + 23.7 * t,
        "accelerating": -95.0 + 20.0 * t + 0.5 * 2.0 * t**2,
    }[kind]
    grid = np.linspace(0.0, 10.0, 401)
    values = 1e-3 * np.cumsum(rng.standard_normal((3, x.size)), axis=1)
    out = GridSpline(x, grid)(values)
    for row in range(3):
        ref = on_grid(x, values[row], grid)
        assert _rel(out[row], ref) < 2e-15


def test_grid_spline_refuses_what_on_grid_refuses():
    grid = np.linspace(0.0, 10.0, 401)
    with pytest.raises(ValueError, match="not the bridge"):
        GridSpline(np.linspace(-5.0, 8.0, 100), grid)
    with pytest.raises(ValueError):
        GridSpline(np.linspace(12.0, -2.0, 100), grid)


def _numpy_ap(ab, aa, car, dt, state):
    """The numpy formulation of apparent_profile (before the compiled loop)."""
    ub0, us0, vb0, vs0 = state
    mb, ms = car.body_mass, car.axle_mass
    mt = mb + ms
    f = mb * ab + ms * aa
    acc = f / mt
    z0 = (mb * ub0 + ms * us0) / mt
    zd0 = (mb * vb0 + ms * vs0) / mt
    mean_acc = 0.5 * (acc[:-1] + acc[1:])
    vel = np.concatenate([[zd0], zd0 + dt * np.cumsum(mean_acc)])
    z = np.concatenate([[z0], z0 + np.cumsum(dt * vel[:-1] + 0.5 * dt**2 * mean_acc)])
    d = oscillator_response(
        -(mb / mt) * f,
        mass=mb * ms / mt,
        damping=car.suspension_damping,
        stiffness=car.suspension_stiffness,
        dt=dt,
        u0=ub0 - us0,
        v0=vb0 - vs0,
    )
    return z - (mb / mt) * d + f / car.tyre_stiffness


@pytest.mark.parametrize("n", [2, 3, 4401])
def test_compiled_inversion_equals_the_numpy_formulation(road, n):
    bridge = beam_bridge(span=10, elements=40, modes=20)
    path = modal_path(bridge, approach=100.0, dt=0.001)
    car = QuarterCar()
    batch = simulate_batch([path], [car], road_with(road, path.x)[None])
    ab, aa = batch.body_acceleration[0, :n], batch.axle_acceleration[0, :n]
    model = QuarterCar(body_mass=15500.0, tyre_stiffness=1.6e6)
    state = (1e-3, 2e-3, 0.01, -0.02)
    ap = apparent_profile(
        ab, aa, vehicle=model, dt=0.001, initial_conditions="true", true_state=state
    )
    ref = _numpy_ap(ab, aa, model, 0.001, state)
    assert np.max(np.abs(ap - ref)) <= 1e-12 * np.max(np.abs(ref))  # [0: bit for bit]


def road_with(road, x):
    """Road elevation at ``x``, the approach beyond the fixture's start held flat."""
    return road.elevation(np.maximum(x, -39.0))


def test_kernel_flags_contact_loss_and_non_finite_passes():
    """The quarter-car kernel's per-pass flags equal what the states say: a tensile
    contact_force somewhere (a rough road here) and a non-finite state (an
    elevation that overflows the response)."""
    path = modal_path(
        beam_bridge(span=10, elements=40, modes=20), approach=20.0, dt=0.001, exit=2.0
    )
    rng = np.random.default_rng(0)
    r = np.stack(
        [
            1e-3 * rng.standard_normal(path.steps),
            0.05 * rng.standard_normal(path.steps),
            np.zeros(path.steps),
        ]
    )
    r[2, 5] = 1e308
    b = simulate_batch([path] * 3, [QuarterCar()] * 3, r)
    assert list(b.finite) == list(np.isfinite(b.states).all(axis=(0, 2)))
    assert list(b.finite) == [True, True, False]
    for i in range(2):
        assert b.contact_lost[i] == bool(np.any(b.contact_force(i) > 0))
    assert list(b.contact_lost[:2]) == [False, True]
