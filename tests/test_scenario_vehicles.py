"""Vehicle models in scenarios and studies: vehicle.model / file / properties, the
inversion's multipliers per property name, per-contact and axle-averaged BDPD."""

import numpy as np
import pytest

from bdpd.pipeline import targets
from bdpd.scenario import resolve, run_pair, vehicles
from bdpd.study import parse_study
from bdpd.vehicle import ArticulatedTruck, HalfCar, QuarterCar, as_linear, vehicle_file
from bdpd.vehicle.scaling import scaled_vehicle

HALF_CAR_FILE = vehicle_file("half_car")
SHORT = {
    "bridge": {"span": 10.0, "elements": 20, "modes": 10},
    "road": {"approach": 10.0},
    "damage": {"depth": 0.3},
}


def scenario(**sections):
    out = {k: dict(v) for k, v in SHORT.items()}
    for k, v in sections.items():
        out.setdefault(k, {}).update(v)
    return out


@pytest.mark.parametrize("model", ["half_car", "articulated_5axle"])
def test_noise_free_true_model_bdpd_is_the_bridge_displacement_difference(model):
    """AP identity per contact: with the true vehicle, true initial state and no
    noise each contact's BDPD equals the true difference of the (weighted) bridge
    displacement under it; the 5-axle truck's tyre damping leaves the trapezoidal
    rule's first-order error (documented in bdpd.inversion)."""
    r = run_pair(scenario(vehicle={"model": model}, road={"class": "A"}), seed=4)
    assert r.contact_bdpd.shape == (len(r.contact_names), r.x.size)
    peak = np.abs(r.contact_bdpd_true).max()
    assert peak > 1e-4  # a 30 % crack: a few tenths of a millimetre
    err = np.abs(r.contact_bdpd - r.contact_bdpd_true).max()
    tol = 1e-9 if model == "half_car" else 2e-3 * peak
    assert err <= tol
    np.testing.assert_allclose(r.bdpd, r.contact_bdpd.mean(axis=0), rtol=0, atol=0)
    assert r.outputs["bdpd_error"] == pytest.approx(
        np.abs(r.bdpd - r.bdpd_true).max(), abs=1e-15
    )


def test_articulated_contacts_are_axles_and_the_tridem_group():
    r = run_pair(scenario(vehicle={"model": "articulated_5axle"}), seed=1)
    assert r.contact_names == ("axle1", "axle2", "group3-5")


def test_quarter_car_pair_has_no_contacts():
    r = run_pair(scenario(), seed=1)
    assert r.contact_bdpd is None and r.contact_names == ()


def test_axle_average_reduces_sensor_noise():
    """Each axle's sensors carry independent noise, so the axle-averaged BDPD of the
    half car deviates less from its truth than a single axle's (about 1/sqrt(2))."""
    s = scenario(vehicle={"model": "half_car"}, measurement={"snr_db": 50.0})
    single, mean = [], []
    for seed in range(6):
        r = run_pair(s, seed=seed)
        single.append(np.sqrt(np.mean((r.contact_bdpd - r.contact_bdpd_true) ** 2)))
        mean.append(np.sqrt(np.mean((r.bdpd - r.bdpd_true) ** 2)))
    ratio = np.mean(mean) / np.mean(single)
    assert 0.5 < ratio < 0.85, ratio


def test_inversion_multiplier_scales_every_axle_and_never_the_geometry():
    s = resolve(
        scenario(
            vehicle={"model": "half_car"},
            inversion={"suspension_stiffness": 1.1, "tyre_damping": 2.0},
        )
    )
    true, model = vehicles(s)
    assert isinstance(true, HalfCar)
    np.testing.assert_allclose(
        model.suspension_stiffness, 1.1 * np.array(true.suspension_stiffness)
    )
    assert model.axle_mass == true.axle_mass
    assert model.axle_spacing == true.axle_spacing
    assert model.centre_of_gravity == true.centre_of_gravity


def test_articulated_multipliers_reach_every_body_suspension_and_tyre():
    truck = ArticulatedTruck()
    f = {"body_mass": 1.2, "suspension_damping": 0.9, "tyre_stiffness": 1.05}
    t = scaled_vehicle(truck, f)
    assert t.tractor.mass == pytest.approx(1.2 * truck.tractor.mass)
    assert t.trailer.mass == pytest.approx(1.2 * truck.trailer.mass)
    assert t.tractor.pitch_inertia == truck.tractor.pitch_inertia
    for a, b in zip(t.suspensions, truck.suspensions, strict=True):
        assert a.damping == pytest.approx(0.9 * b.damping)
        assert a.stiffness == b.stiffness and a.position == b.position
    np.testing.assert_allclose(t.tyre_stiffness, 1.05 * np.array(truck.tyre_stiffness))
    np.testing.assert_array_equal(
        as_linear(t).axle_spacing, as_linear(truck).axle_spacing
    )
    # the linear model's static loads follow the scaled masses
    assert as_linear(t).weight > as_linear(truck).weight


def test_vehicle_file_and_inline_properties(tmp_path):
    f = tmp_path / "truck.yaml"
    f.write_text(
        "model: half_car\nbody_mass: 9000\nbody_pitch_inertia: 40000\n"
        "axle_mass: [800, 900]\nsuspension_stiffness: [5.0e6, 6.0e6]\n"
        "suspension_damping: [1.0e4, 1.0e4]\ntyre_stiffness: [1.75e6, 1.75e6]\n"
        "axle_spacing: [0.0, 4.0]\ncentre_of_gravity: 2.0\n"
    )
    true, _ = vehicles(resolve({"vehicle": {"model": "half_car", "file": str(f)}}))
    assert true.body_mass == 9000 and true.axle_spacing == (0.0, 4.0)
    inline, _ = vehicles(
        resolve({"vehicle": {"model": "half_car", "properties": {"body_mass": 9000}}})
    )
    assert inline.body_mass == 9000 and inline.axle_mass == HalfCar().axle_mass


@pytest.mark.parametrize(
    "vehicle, inversion, match",
    [
        ({"model": "bus"}, {}, "vehicle.model must be one of"),
        ({"model": "half_car", "body_mass": 9000.0}, {}, "vehicle.body_mass is a"),
        ({"properties": {"body_mass": 1.0}}, {}, "vehicle.properties applies to"),
        (
            {"model": "half_car", "properties": {"axle_mass": [900.0]}},
            {},
            "axle_mass has 1 entries but the vehicle has 2 axles",
        ),
        (
            {"model": "half_car", "properties": {"body_mass": -1.0}},
            {},
            "vehicle.properties.*body_mass",
        ),
        (
            {"model": "half_car", "properties": {"wheels": 3}},
            {},
            "unknown property 'wheels'",
        ),
        ({"model": "half_car", "file": "no/such.yaml"}, {}, "vehicle.file: no such"),
        ({"model": "linear"}, {}, "vehicle.model linear .* needs vehicle.file"),
        ({}, {"body_pitch_inertia": 1.1}, "inversion: .*quarter_car has no"),
        ({"model": "half_car"}, {"tyre_damping": 0.0}, "inversion.tyre_damping"),
    ],
)
def test_bad_vehicle_keys_name_the_key(vehicle, inversion, match):
    with pytest.raises(ValueError, match=match):
        resolve({"vehicle": vehicle, "inversion": inversion})


def test_file_model_must_match_vehicle_model(tmp_path):
    f = tmp_path / "qc.yaml"
    f.write_text(
        "model: quarter_car\nbody_mass: 16200\naxle_mass: 700\n"
        "suspension_stiffness: 4.0e5\nsuspension_damping: 1.0e4\n"
        "tyre_stiffness: 1.75e6\n"
    )
    with pytest.raises(ValueError, match="defines a quarter_car .* vehicle.model is"):
        resolve({"vehicle": {"model": "half_car", "file": str(f)}})
    true, _ = vehicles(resolve({"vehicle": {"file": str(f)}}))
    assert isinstance(true, QuarterCar)


def test_study_level_over_vehicle_models_is_validated_up_front(tmp_path):
    defaults = {"road": {"approach": 10.0}, "vehicle": {"file": None}}
    study = {
        "design": "cartesian",
        "levels": {"vehicle.model": ["quarter_car", "half_car", "lorry"]},
    }
    with pytest.raises(ValueError, match="vehicle.model"):
        parse_study("vehicles", study, defaults)
    f = tmp_path / "v.yaml"
    f.write_text("model: half_car\n")  # lacks every property
    study = {"design": "cartesian", "levels": {"vehicle.file": [str(f)]}}
    with pytest.raises(ValueError, match=r"levels.vehicle.file\[0\].*missing"):
        parse_study("files", study, {"vehicle": {"model": "half_car"}})
    g = tmp_path / "g.yaml"
    g.write_text((HALF_CAR_FILE).read_text())
    h = tmp_path / "h.yaml"
    h.write_text((HALF_CAR_FILE).read_text().replace("10500", "9000"))
    defaults = {"vehicle": {"model": "half_car", "file": str(g)}}
    levels = {"vehicle.file": [str(g), str(h)]}
    spec = parse_study("s", {"design": "cartesian", "levels": levels}, defaults)
    assert targets.vehicle_files(spec, defaults) == sorted([str(g), str(h)])


@pytest.mark.parametrize(
    "measurement",
    [{"chainage_error_sd": 1.0}, {"registration": "approach"}],
)
def test_positioning_errors_are_refused_for_multi_axle_vehicles(measurement):
    """Not implemented for several contacts: refused, never silently ignored."""
    s = {
        "vehicle": {"model": "half_car"},
        "road": {"class": "A", "approach": 100.0},
        "measurement": measurement,
    }
    with pytest.raises(ValueError, match="quarter car only"):
        resolve(s)


@pytest.mark.parametrize(
    "section, match",
    [
        (
            {
                "measurement": {"chainage_error_sd": 1.0},
                "vehicle": {"model": "half_car"},
            },
            "quarter car only",
        ),
        (
            {
                "measurement": {"registration": "approach"},
                "inversion": {
                    "initial_conditions": "zero",
                    "drift_removal": "approach",
                },
            },
            "drift_removal does not combine",
        ),
        (
            {"measurement": {"registration": "approach"}, "road": {"class": "smooth"}},
            "rough road",
        ),
    ],
)
def test_detection_design_refuses_what_its_campaigns_do_not_model(section, match):
    """Positioning errors in a detection design: quarter car, no drift removal, a
    rough road (what resolve refuses for a pair is refused for the design too)."""
    study = {"design": "detection", "depths": [0.0, 0.2], "pairs": 4, **section}
    with pytest.raises(ValueError, match=match):
        parse_study("d", study, {"road": {"approach": 100.0}})


def test_detection_design_takes_positioning_errors_on_the_quarter_car():
    study = {
        "design": "detection",
        "depths": [0.0, 0.2],
        "pairs": 4,
        "measurement": {"chainage_error_sd": 3.0, "registration": "approach"},
        "road": {"exit": 15.0},
    }
    spec = parse_study("d", study, {"road": {"class": "A", "approach": 100.0}})
    assert spec.scenario["measurement"]["registration"] == "approach"
