"""Damping of the damaged bridge (issue 16, item 8): ``bridge.damaged_damping``.

``refit`` (default) fits Rayleigh alpha, beta again on the damaged bridge's modes 1
and 2; ``healthy`` keeps the healthy bridge's alpha, beta, so C = alpha M + beta
K_damaged: still proportional damping, diagonal in the damaged bridge's modes.
"""

import numpy as np
import pytest

from bdpd.modal import modal_bridge
from bdpd.scenario import bridge_fe, build_crossing, resolve, run_pair


def scenario(choice, depth=0.5):
    return resolve({"bridge": {"damaged_damping": choice}, "damage": {"depth": depth}})


@pytest.fixture(scope="module")
def bridges():
    """Healthy bridge, damaged with kept and with refitted coefficients (50 %)."""
    return {
        name: build_crossing(scenario(choice), damaged=damaged, track=None).bridge
        for name, choice, damaged in (
            ("healthy", "healthy", False),
            ("kept", "healthy", True),
            ("refit", "refit", True),
        )
    }


def test_healthy_choice_keeps_the_healthy_coefficients(bridges):
    healthy, kept, refit = bridges["healthy"], bridges["kept"], bridges["refit"]
    assert kept.rayleigh == healthy.rayleigh
    assert refit.rayleigh != healthy.rayleigh
    # refit: 3 % on the damaged bridge's own first two modes
    np.testing.assert_allclose(refit.zeta[:2], 0.03, rtol=1e-12)
    # the crack lowers omega_1 and omega_2; zeta(omega) = alpha/(2 omega) + beta
    # omega/2 is 3 % at the healthy omega_1, omega_2 and below 3 % between them, so
    # the damaged mode 1 (below the healthy omega_1) gets more, mode 2 less
    assert np.all(kept.omega[:2] < healthy.omega[:2])
    assert kept.omega[1] > healthy.omega[0]
    assert kept.zeta[0] > 0.03 > kept.zeta[1]
    alpha, beta = healthy.rayleigh
    np.testing.assert_allclose(
        kept.zeta, alpha / (2 * kept.omega) + beta * kept.omega / 2, rtol=1e-14
    )


def test_healthy_choice_is_proportional_damping_of_the_damaged_bridge(bridges):
    """Phi^T (alpha M + beta K_damaged) Phi = diag(2 zeta omega): the modal solution
    (one decoupled oscillator per mode) is exact for the kept coefficients."""
    bridge = bridges["kept"]
    fe = bridge.fe
    alpha, beta = bridge.rayleigh
    c = alpha * fe.mass + beta * fe.stiffness
    modal = bridge.shapes.T @ c @ bridge.shapes
    scale = np.max(np.abs(modal))
    np.testing.assert_allclose(
        np.diag(modal), 2 * bridge.zeta * bridge.omega, rtol=1e-7
    )
    off = modal - np.diag(np.diag(modal))
    assert np.max(np.abs(off)) < 1e-7 * scale  # eigensolver accuracy


def test_healthy_bridge_and_default_unchanged():
    """The key only changes the damaged bridge; refit is the default."""
    assert resolve({})["bridge"]["damaged_damping"] == "refit"
    a = build_crossing(scenario("refit"), damaged=False, track=None)
    b = build_crossing(scenario("healthy"), damaged=False, track=None)
    assert a.bridge.rayleigh == b.bridge.rayleigh
    np.testing.assert_array_equal(a.influence, b.influence)
    refit = modal_bridge(bridge_fe(scenario("refit"), damaged=True), modes=20)
    assert (
        refit.rayleigh
        == build_crossing(scenario("refit"), damaged=True, track=None).bridge.rayleigh
    )


def test_bdpd_difference_between_the_choices_is_small():
    """10 m beam, 20 % crack: the damping choice moves the BDPD by 0.71 % of its peak
    (0.0021 of 0.30 mm; 0.81 % at 50 %; the same with the default 100 elements and
    100 m approach): a dynamic effect, far below the damage signal. Bounds: below 2 %
    (well under the 5 % crack's 18 %), not zero."""
    out = {
        c: run_pair(scenario(c, depth=0.2), seed=20161).bdpd
        for c in ("refit", "healthy")
    }
    peak = np.max(np.abs(out["refit"]))
    diff = np.max(np.abs(out["healthy"] - out["refit"]))
    assert 1e-3 * peak < diff < 0.02 * peak


def test_bad_choice_rejected():
    with pytest.raises(ValueError, match=r"bridge\.damaged_damping.*refit, healthy"):
        resolve({"bridge": {"damaged_damping": "fitted"}})
