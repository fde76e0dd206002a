import numpy as np
import pytest

from bdpd.vehicle import QuarterCar


def test_default_frequencies_match_closed_form_and_reference():
    car = QuarterCar()
    # closed form of the 2-DOF eigenproblem det(K - w^2 M) = 0
    mb, ms, kb, ks = (
        car.body_mass,
        car.axle_mass,
        car.suspension_stiffness,
        car.tyre_stiffness,
    )
    a = mb * ms
    b = -(mb * (kb + ks) + ms * kb)
    c = kb * ks
    w2 = np.sort(np.roots([a, b, c]))
    np.testing.assert_allclose(car.frequencies(), np.sqrt(w2) / (2 * np.pi), rtol=1e-12)
    # VBI-2D's reported values for the same vehicle (shared/reference/README.md)
    np.testing.assert_allclose(car.frequencies(), [0.71296, 8.8271], rtol=2e-5)


def test_static_wheel_load():
    assert QuarterCar().weight == pytest.approx(165_789.0)


def test_scaled_multiplies_one_property():
    car = QuarterCar().scaled(body_mass=1.1, tyre_stiffness=0.9)
    assert car.body_mass == pytest.approx(16_200 * 1.1)
    assert car.tyre_stiffness == pytest.approx(1.75e6 * 0.9)
    assert car.axle_mass == 700.0


@pytest.mark.parametrize(
    "kwargs",
    [
        {"body_mass": 0},
        {"axle_mass": -1},
        {"tyre_stiffness": float("nan")},
        {"suspension_damping": -1.0},
        {"body_mass": "heavy"},
    ],
)
def test_bad_properties_rejected(kwargs):
    with pytest.raises(ValueError, match=next(iter(kwargs))):
        QuarterCar(**kwargs)


def test_scaled_rejects_unknown_and_non_positive():
    with pytest.raises(ValueError, match="allowed"):
        QuarterCar().scaled(mass=1.0)
    with pytest.raises(ValueError, match="multiplier"):
        QuarterCar().scaled(body_mass=0.0)
