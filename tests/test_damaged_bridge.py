"""The cheap damaged bridge of the batched path (issue 12 item 1) against the full
build: a crack's family (bdpd.cracked_bridge, bdpd.modal.StiffnessFamily) gives the
same bridge, modes, wheel path and passes as build_bridge + modal_path to round-off."""

import dataclasses

import numpy as np
import pytest

from bdpd.beam import beam_model, stiffness_change
from bdpd.cracked_bridge import cracked_bridges
from bdpd.damage import sinha_crack
from bdpd.modal import lowest_modes, modal_bridge, stiffness_family
from bdpd.road import iso8608_profile
from bdpd.scenario import ModelCache, build_bridge, resolve
from bdpd.vbi.batch import modal_path, simulate_batch
from bdpd.vehicle import QuarterCar

DEPTHS = (0.02, 0.2, 0.37, 0.5, 0.9)


def _scenario(depth, **bridge):
    return resolve(
        {
            "bridge": {"modes": 20, **bridge},
            "damage": {"depth": depth},
            "road": {"approach": 10.0},
        }
    )


def _path_of(s, bridge):
    return modal_path(
        bridge,
        speed=s["vehicle"]["speed"],
        approach=s["road"]["approach"],
        dt=s["measurement"]["dt"],
        acceleration=s["vehicle"]["acceleration"],
        exit=s["road"]["exit"],
    )


def test_stiffness_of_every_depth_is_linear_in_the_loss():
    healthy = beam_model(span=10.0)
    crack = sinha_crack(0.3, span=10.0, section_depth=0.51)
    t, t_full = stiffness_change(healthy, crack.taper)
    assert np.count_nonzero(np.any(t != 0, axis=0)) < 40  # only the crack's DOFs
    for depth in (0.1, 0.5, 0.95):
        c = sinha_crack(depth, span=10.0, section_depth=0.51)
        full = beam_model(span=10.0, damage=c)
        scale = np.abs(full.stiffness).max()
        assert np.abs(full.stiffness - (healthy.stiffness - c.loss * t)).max() < (
            1e-15 * scale
        )
        assert np.abs(
            full.stiffness_full - (healthy.stiffness_full - c.loss * t_full)
        ).max() < (1e-15 * scale)


@pytest.mark.parametrize("depth", (*DEPTHS, 0.99))
def test_family_modes_equal_the_dense_eigen_analysis(depth):
    healthy = beam_model(span=10.0)
    crack = sinha_crack(depth, span=10.0, section_depth=0.51)
    t, _ = stiffness_change(healthy, crack.taper)
    family = stiffness_family(healthy.stiffness, t, healthy.mass, modes=20)
    lam, phi = family.solve(crack.loss)
    ref_lam, ref_phi = lowest_modes(
        beam_model(span=10.0, damage=crack).stiffness, healthy.mass, 20
    )
    # eigenvalues: the dense solver's own round-off is ~3e-10 relative [measured
    # <= 6e-10]; shapes to round-off [<= 2e-11]
    assert np.max(np.abs(lam / ref_lam - 1)) < 2e-9
    phi = phi * np.sign(np.sum(phi * ref_phi, axis=0))
    assert np.abs(phi - ref_phi).max() < 1e-10 * np.abs(ref_phi).max()
    assert np.allclose(phi.T @ healthy.mass @ phi, np.eye(20), atol=1e-12)


@pytest.mark.parametrize("damping", ["refit", "healthy"])
@pytest.mark.parametrize("depth", DEPTHS)
def test_cached_path_equals_the_full_build(depth, damping):
    s = _scenario(depth, damaged_damping=damping)
    cache = ModelCache()
    path = cache.path(s, damaged=True, y=0.0)
    full = build_bridge(s, damaged=True)
    ref = _path_of(s, full)
    b = path.bridge
    assert b.fe.damage == full.fe.damage
    assert b.rayleigh_given == full.rayleigh_given
    assert np.max(np.abs(b.frequencies / full.frequencies - 1)) < 1e-9
    assert np.max(np.abs(b.zeta / full.zeta - 1)) < 1e-9
    assert np.allclose(b.rayleigh, full.rayleigh, rtol=1e-9, atol=0)
    assert np.array_equal(path.x, ref.x)
    assert np.max(np.abs(np.abs(path.phi) - np.abs(ref.phi))) < 1e-10
    # the diagonal is mostly the truncated modes' static flexibility, a difference
    # of two nearly equal terms: relative to the whole static flexibility it is at
    # round-off [measured <= 3e-10 of diag(N K^-1 N^T) for depth <= 0.5]
    static = np.max(np.abs(ref.diagonal))
    assert np.max(np.abs(path.diagonal - ref.diagonal)) < 1e-4 * static
    # the pass: displacement under the wheel to <= 1e-9 of its peak
    car = QuarterCar()
    road = iso8608_profile(-s["road"]["approach"] - 1, 14.0, seed=3)
    r = road.elevation(ref.x)[None]
    got = simulate_batch([path], [car], r).bridge_displacement[0]
    want = simulate_batch([ref], [car], r).bridge_displacement[0]
    assert np.max(np.abs(got - want)) < 1e-9 * np.max(np.abs(want))


def test_a_depth_does_not_depend_on_what_was_solved_before():
    depths = (0.31, 0.07, 0.45)
    first = [ModelCache().path(_scenario(d), damaged=True, y=0.0) for d in depths]
    cache = ModelCache()
    for d in (0.2, *reversed(depths)):
        cache.path(_scenario(d), damaged=True, y=0.0)
    again = [cache.path(_scenario(d), damaged=True, y=0.0) for d in depths]
    for a, b in zip(first, again, strict=True):
        assert np.array_equal(a.phi, b.phi)
        assert np.array_equal(a.diagonal, b.diagonal)
        assert np.array_equal(a.bridge.omega, b.bridge.omega)


def test_continuous_beam_crack_in_its_second_span():
    s = resolve(
        {
            "bridge": {"modes": 20, "supports": [0.0, 10.0, 20.0], "elements": 100},
            "damage": {"depth": 0.4, "span": 2, "at": 0.3},
            "road": {"approach": 10.0},
        }
    )
    path = ModelCache().path(s, damaged=True, y=0.0)
    full = build_bridge(s, damaged=True)
    assert path.bridge.fe.damage == full.fe.damage
    assert np.max(np.abs(path.bridge.frequencies / full.frequencies - 1)) < 1e-9
    ref = _path_of(s, full)
    car = QuarterCar()
    r = iso8608_profile(-11.0, 24.0, seed=4).elevation(ref.x)[None]
    got = simulate_batch([path], [car], r).bridge_displacement[0]
    want = simulate_batch([ref], [car], r).bridge_displacement[0]
    assert np.max(np.abs(got - want)) < 1e-9 * np.max(np.abs(want))


def test_family_refuses_what_it_cannot_do():
    healthy = modal_bridge(beam_model(span=10.0), modes=20)
    crack = sinha_crack(0.3, span=10.0, section_depth=0.51)
    with pytest.raises(ValueError, match="damaged_damping"):
        cracked_bridges(healthy, crack, damaged_damping="mean")
    with pytest.raises(ValueError, match="SinhaCrack"):
        cracked_bridges(healthy, lambda x: 1.0 + 0 * x)
    fe = healthy.fe
    t, _ = stiffness_change(fe, crack.taper)
    with pytest.raises(ValueError, match="modes"):
        stiffness_family(fe.stiffness, t, fe.mass, modes=fe.stiffness.shape[0] + 1)


@pytest.mark.parametrize("depth", (0.1, 0.5))
def test_a_poor_reduced_basis_still_gives_the_exact_modes(depth):
    # the healthy modes alone as the basis: the start is ~0.1-0.6 off, so the
    # Rayleigh-quotient steps repeat (depth 0.1: three steps) or the dense solver
    # takes over (0.5: after three steps); either way exact
    healthy = beam_model(span=10.0)
    crack = sinha_crack(depth, span=10.0, section_depth=0.51)
    t, _ = stiffness_change(healthy, crack.taper)
    family = stiffness_family(healthy.stiffness, t, healthy.mass, modes=20)
    basis = lowest_modes(healthy.stiffness, healthy.mass, 20)[1]
    poor = dataclasses.replace(
        family,
        basis=basis,
        basis_stiffness=basis.T @ healthy.stiffness @ basis,
        basis_change=basis.T @ t @ basis,
    )
    lam, phi = poor.solve(crack.loss)
    ref_lam, ref_phi = lowest_modes(
        healthy.stiffness - crack.loss * t, healthy.mass, 20
    )
    assert np.max(np.abs(lam / ref_lam - 1)) < 2e-9
    phi = phi * np.sign(np.sum(phi * ref_phi, axis=0))
    assert np.abs(phi - ref_phi).max() < 1e-10 * np.abs(ref_phi).max()
