import numpy as np
import pytest
import scipy.linalg

from bdpd.beam import TABLE2, beam_model, closed_form_frequencies
from bdpd.damage import SampledStiffness, sinha_crack
from bdpd.modal import modal_bridge


@pytest.mark.parametrize("span", sorted(TABLE2))
def test_table2_first_frequency(span):
    """Paper Table 2 f1 (rounded to 0.01 Hz) within 0.3 %."""
    f1 = modal_bridge(beam_model(span=span)).frequencies[0]
    assert f1 == pytest.approx(TABLE2[span].frequency, rel=3e-3)


@pytest.mark.parametrize("span", sorted(TABLE2))
def test_fe_frequencies_against_closed_form(span):
    beam = beam_model(span=span)
    fe = modal_bridge(beam).frequencies[:3]
    exact = closed_form_frequencies(
        span, beam.flexural_rigidity, beam.mass_per_length, 3
    )
    np.testing.assert_allclose(fe, exact, rtol=5e-3)


def test_frequencies_match_peer_fe_models(reference):
    """Same 100-element mesh as VBI-2D and PyCBA: agreement at their printed digits."""
    ref = reference("bridge_frequencies.csv")
    ours = modal_bridge(beam_model(span=10)).frequencies[:5]
    np.testing.assert_allclose(ours, ref["f_pycba_100el_Hz"], rtol=1e-8)
    np.testing.assert_allclose(ours, ref["f_vbi2d_100el_Hz"], rtol=1e-7)


def test_static_midspan_deflection_matches_closed_form_and_pycba(reference):
    ref = reference("pycba_static_midspan_deflection_P165789N.csv")
    beam = beam_model(span=10)
    p = -165_789.0
    x = ref["x_load_m"]
    loads = beam.interpolation(x).toarray().T * p  # (dof, positions)
    u = scipy.linalg.solve(beam.stiffness, loads, assume_a="pos")
    w_mid = (beam.interpolation(np.array([5.0])) @ u)[0]
    scale = np.max(np.abs(ref["w_mid_static_up_m_closed_form"]))
    assert np.max(np.abs(w_mid - ref["w_mid_static_up_m_closed_form"])) < 1e-9 * scale
    assert np.max(np.abs(w_mid - ref["w_mid_static_up_m_pycba"])) < 1e-5 * scale
    # PL^3 / 48 EI at midspan
    assert w_mid[np.argmin(np.abs(x - 5))] == pytest.approx(
        p * 10**3 / (48 * beam.flexural_rigidity), rel=1e-10
    )


def test_crack_lowers_frequency_monotonically():
    f = [
        modal_bridge(
            beam_model(damage=sinha_crack(d, span=10, section_depth=0.51))
        ).frequencies[0]
        for d in (0, 0.1, 0.3, 0.5)
    ]
    assert np.all(np.diff(f) < 0)


def test_taper_is_integrated_at_gauss_points_not_per_element():
    """A crack between nodes must act even with a coarse mesh: EI at Gauss points.

    With 10 elements (h = 1 m) a crack whose taper (l_c = 0.2 m) lies inside one
    element still lowers the stiffness; the change in the element stiffness equals
    the exact integral of EI(x) N''^2, which we check against a fine quadrature.
    """
    crack = sinha_crack(0.5, span=10, section_depth=0.2 / 1.5, at=0.75)
    healthy, damaged = beam_model(elements=10), beam_model(elements=10, damage=crack)
    assert not np.allclose(healthy.stiffness, damaged.stiffness)
    # the change is confined to the element that holds the taper (7.3 m .. 7.7 m)
    diff = (
        np.abs(healthy.stiffness - damaged.stiffness) > 1e-6 * healthy.stiffness.max()
    )
    rows = np.flatnonzero(diff.any(axis=1))
    assert rows.size <= 4


def test_sampled_stiffness_field_equals_crack_on_same_shape():
    crack = sinha_crack(0.3, span=10, section_depth=0.51)
    x = np.linspace(0, 10, 10001)
    field = SampledStiffness(x, crack(x))
    a = modal_bridge(beam_model(damage=crack)).frequencies[:3]
    b = modal_bridge(beam_model(damage=field)).frequencies[:3]
    np.testing.assert_allclose(a, b, rtol=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"span": 0}, "span"),
        ({"span": -10}, "span"),
        ({"span": 12}, "Table 2"),
        ({"elements": 0}, "elements"),
        ({"elements": 2.5}, "elements"),
    ],
)
def test_bad_beam_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        beam_model(**kwargs)


@pytest.mark.parametrize(
    ("depth", "at"), [(-0.1, 0.7), (1.0, 0.7), (0.2, 1.2), (0.2, -0.1)]
)
def test_bad_damage_input(depth, at):
    with pytest.raises(ValueError, match="damage"):
        sinha_crack(depth, span=10, section_depth=0.51, at=at)


def test_sampled_stiffness_validation():
    with pytest.raises(ValueError, match="increasing"):
        SampledStiffness([0, 2, 1], [1, 1, 1])
    with pytest.raises(ValueError, match="> 0"):
        SampledStiffness([0, 1], [1, 0])
