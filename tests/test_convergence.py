"""Time-step convergence of the BDPD (issue 16, item 7).

The 10 m Table 2 beam with a 20 % crack at 0.7 L, the studies' model (20 modes +
static correction, 3 % Rayleigh damping, class A road, 100 m approach, quarter car at
25 m/s), simulated and inverted at dt = 2, 1, 0.5, 0.25 ms. All four share the samples
every 5 cm (the 2 ms spacing), so the curves are compared without interpolation.
Newmark's average acceleration rule (simulation) and the trapezoidal rule
(inversion) are second order; the observed order then gives a Richardson estimate of
the converged BDPD, against which the 1 ms default is judged.

Observed (seed 3): successive max differences 2.75e-6, 7.19e-7, 1.80e-7 m (orders
1.93, 2.00); peak |BDPD| 0.3000 mm; the 1 ms curve is within 9.6e-7 m (0.32 % of the
peak) of the extrapolated one, its peak within 0.03 %.
"""

import numpy as np
import pytest

from bdpd.difference import common_grid, on_grid
from bdpd.inversion import apparent_profile
from bdpd.road import iso8608_profile
from bdpd.simulation import beam_bridge, beam_damage
from bdpd.vbi import crossing, simulate_pass
from bdpd.vehicle import QuarterCar

STEPS = (2e-3, 1e-3, 5e-4, 2.5e-4)


@pytest.fixture(scope="module")
def bdpd_by_step():
    car = QuarterCar()
    road = iso8608_profile(-101, 11, road_class="A", seed=3)
    grid = common_grid(10, spacing=0.05)  # the samples of the 2 ms pass
    bridges = {
        depth: beam_bridge(span=10, modes=20, damage=beam_damage(span=10, depth=depth))
        for depth in (0.0, 0.2)
    }
    out = {}
    for dt in STEPS:
        ap = {}
        for depth, bridge in bridges.items():
            res = simulate_pass(crossing(bridge, dt=dt), car, road)
            a = apparent_profile(
                res.body_acceleration,
                res.axle_acceleration,
                vehicle=car,
                dt=dt,
                true_state=res.initial_state,
            )
            ap[depth] = on_grid(res.x, a, grid)
        out[dt] = ap[0.2] - ap[0.0]
    return out


def test_bdpd_converges_at_second_order(bdpd_by_step):
    d = [
        np.max(np.abs(bdpd_by_step[a] - bdpd_by_step[b]))
        for a, b in zip(STEPS[:-1], STEPS[1:], strict=True)
    ]
    orders = [np.log2(d[k] / d[k + 1]) for k in range(len(d) - 1)]
    for p in orders:
        assert 1.8 < p < 2.2, f"observed orders {orders}, differences {d}"


def test_default_step_within_the_error_its_order_predicts(bdpd_by_step):
    """The 1 ms error against the extrapolated curve, and the bound from the order.

    With order p (observed on the two finest pairs), the converged curve is
    ``B* = B(0.25) + (B(0.25) - B(0.5)) / (2^p - 1)``. Asymptotically the 1 ms error
    is ``|B(1) - B(2)| / (2^p - 1)`` predicted from the two *coarsest* passes alone,
    independently of B*; the measured error must agree with that prediction to 25 %
    (the next term of the expansion), and stay below 1 % of the peak (the paper's
    own convergence criterion, §4).
    """
    b = bdpd_by_step
    p = np.log2(np.max(np.abs(b[1e-3] - b[5e-4])) / np.max(np.abs(b[5e-4] - b[2.5e-4])))
    converged = b[2.5e-4] + (b[2.5e-4] - b[5e-4]) / (2**p - 1)
    peak = np.max(np.abs(converged))
    error = np.max(np.abs(b[1e-3] - converged))
    predicted = np.max(np.abs(b[2e-3] - b[1e-3])) / (2**p - 1)
    assert error == pytest.approx(predicted, rel=0.25)
    assert error / peak < 0.01
    peak_error = abs(np.max(np.abs(b[1e-3])) - peak) / peak
    assert peak_error < 0.01
