"""Vehicle calibration (issue 13, item 6): ``bdpd calibrate`` and bdpd.calibration.

The measured pass is the simulator's own (bdpd.vbi.rigid_road_pass: the default quarter
car starting at rest 25 m before a 40 m stretch of ISO 8608 class A road, 20 m/s,
1 kHz), with 60 dB noise (bdpd.noise), written as a data logger would (in g, gravity
included, an odometer with a scale error and an offset). The calibration sees only the
record, the known stretch of profile, the weighed masses and wrong initial guesses.
"""

import contextlib
import hashlib
import io
import json

import numpy as np
import pytest
import yaml

from bdpd.calibration import (
    CalibrationError,
    CalibrationPass,
    calibrate,
    check_free,
    linear_vehicle,
    vehicle_document,
)
from bdpd.cli import main
from bdpd.difference import bdpd, common_grid
from bdpd.measurement import measure_pass
from bdpd.noise import add_channel_noise
from bdpd.road import SampledProfile, iso8608_profile
from bdpd.simulation import beam_bridge, beam_damage
from bdpd.vbi import crossing, rigid_road_pass, simulate_axles
from bdpd.vehicle import QuarterCar, load_vehicle, vehicle_from_dict

G = 9.80665
TRUE = QuarterCar()
SPEED, DT, LENGTH, START = 20.0, 0.001, 40.0, -25.0
GUESS = {
    "model": "quarter_car",
    "body_mass": TRUE.body_mass,  # weighed
    "axle_mass": TRUE.axle_mass,
    "suspension_stiffness": 3.0e5,  # true 4.0e5
    "suspension_damping": 1.4e4,  # true 1.0e4
    "tyre_stiffness": 2.2e6,  # true 1.75e6
    "tyre_damping": 0.0,
}
TYRE_DAMPING_BOUND = 10.0
"""|c_t| [N s/m] allowed when the true tyre damping is 0: 1.4e-4 of the tyre's
critical damping 2 sqrt(k_t m_s) = 7.0e4 N s/m (the standard error at 60 dB is
~0.6 N s/m)."""


@pytest.fixture(scope="module")
def road():
    """The road (the vehicle starts 25 m before the known stretch [0, 40] m)."""
    return iso8608_profile(-40.0, 60.0, road_class="A", seed=7)


@pytest.fixture(scope="module")
def known(road):
    keep = (road.x >= 0.0) & (road.x <= LENGTH)
    return SampledProfile(road.x[keep], road.z[keep])


@pytest.fixture(scope="module")
def record(road):
    """Time, true first-axle position and the true accelerations (N, 2) [m/s2]."""
    t = np.arange(0.0, (LENGTH + 30.0) / SPEED, DT)
    x = START + SPEED * t
    _, _, a, _ = rigid_road_pass(TRUE, road, x_first=x, dt=DT, speed=SPEED)
    return t, x, a


def _noisy(a, seed=3):
    return add_channel_noise(a.T.copy(), snr_db=60, seed=seed)


def _pass(t, acc, position):
    return CalibrationPass(
        t, {"body_acceleration": acc[0], "axle_acceleration": acc[1]}, position
    )


@pytest.fixture(scope="module")
def campaign_dir(tmp_path_factory, record, known):
    """Calibration file, profile and pass CSV as a user would have them."""
    d = tmp_path_factory.mktemp("calibration")
    t, x, a = record
    acc = _noisy(a)
    odometer = 100.0 + 1.004 * (x - START)  # scale error 0.4 %
    # the axle is at x = 0 of the profile when the odometer reads 125.1; declared: 125.0
    cols = np.column_stack([t, acc[0] / G + 1.0, acc[1] / G + 1.0, odometer])
    np.savetxt(
        d / "pass.csv",
        cols,
        delimiter=",",
        fmt="%.17g",
        header="time_s,body_acceleration,axle_acceleration,position_m",
        comments="",
    )
    np.savetxt(
        d / "profile.csv",
        np.column_stack([known.x, known.z]),
        delimiter=",",
        fmt="%.17g",
        header="x_m,elevation_m",
        comments="",
    )
    doc = {
        "vehicle": GUESS,
        "profile": "profile.csv",
        "signals": {"units": "g", "gravity_included": True, "gravity": G},
        "passes": [{"file": "pass.csv", "profile_start": 125.0}],
    }
    (d / "calibration.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    return d


@pytest.fixture(scope="module")
def calibration(campaign_dir):
    """``bdpd calibrate``: the vehicle file written and the JSON summary printed."""
    out = campaign_dir / "vehicle.yaml"
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout):
        status = main(
            ["calibrate", str(campaign_dir / "calibration.yaml"), "-o", str(out)]
        )
    assert status == 0
    return out, json.loads(stdout.getvalue())


@pytest.fixture(scope="module")
def calibrated(calibration):
    return calibration[0]


def test_calibrate_recovers_the_vehicle_within_2_percent(calibration):
    calibrated, summary = calibration
    text = calibrated.read_text()
    assert text.startswith("# Calibrated by bdpd")
    for name in ("calibration.yaml", "profile.csv", "pass.csv"):  # provenance
        digest = hashlib.sha256((calibrated.parent / name).read_bytes()).hexdigest()
        assert f"# sha256 {digest} {name}" in text
    vehicle = load_vehicle(calibrated)
    lin = vehicle.linear()
    m, c, k = lin.mass, lin.damping, lin.stiffness
    assert m[0, 0] == TRUE.body_mass and m[1, 1] == TRUE.axle_mass  # as weighed
    errors = {
        "suspension_stiffness": k[0, 0] / TRUE.suspension_stiffness - 1,
        "suspension_damping": c[0, 0] / TRUE.suspension_damping - 1,
        "tyre_stiffness": lin.tyre_stiffness[0] / TRUE.tyre_stiffness - 1,
    }
    for name, err in errors.items():
        assert abs(err) < 0.02, (name, err)
    tyre_damping = summary["estimates"]["tyre_damping"]
    assert abs(tyre_damping["value"]) <= TYRE_DAMPING_BOUND
    # written as a quarter_car (no tyre damping) only if not significantly > 0
    dropped = tyre_damping["value"] <= 2 * tyre_damping["standard_error"]
    assert isinstance(vehicle, QuarterCar) == dropped
    assert lin.tyre_damping[0] == (0.0 if dropped else tyre_damping["value"])
    # far better than the target at 60 dB: the forward model is the simulator's own
    assert max(abs(e) for e in errors.values()) < 1e-3


def test_calibrate_prints_estimates_with_standard_errors(calibration):
    summary = calibration[1]
    est = summary["estimates"]
    assert set(est) == {
        "suspension_stiffness",
        "suspension_damping",
        "tyre_stiffness",
        "tyre_damping",
    }
    truth = {
        "suspension_stiffness": TRUE.suspension_stiffness,
        "suspension_damping": TRUE.suspension_damping,
        "tyre_stiffness": TRUE.tyre_stiffness,
    }
    for name, value in truth.items():
        e = est[name]
        assert e["standard_error"] > 0
        # the error is a few standard errors at most (a Monte Carlo of the standard
        # errors is in benchmarks/bench_calibration.py)
        assert abs(e["value"] - value) < 5 * e["standard_error"], (name, e)
    # registration: odometer 1.004 x the distance, axle at x = 0 at 125.1 (declared
    # 125.0): s = c + offset + factor (position - c), c = 20 m the profile's centre
    reg = summary["passes"][0]
    factor, offset = reg["speed_factor"], reg["position_offset_m"]
    factor_true = 1 / 1.004
    offset_true = -20.0 * (1 - factor_true) - 0.1 * factor_true
    assert abs(factor["value"] - factor_true) < 5 * factor["standard_error"]
    assert abs(offset["value"] - offset_true) < 5 * offset["standard_error"]


def test_calibrated_vehicle_runs_bdpd_simulate_and_invert(
    calibrated, campaign_dir, tmp_path
):
    out = tmp_path / "pass.nc"
    args = ["simulate", "--vehicle", str(calibrated), "--approach", "5", "-o", str(out)]
    assert main(args) == 0
    assert out.stat().st_size > 0
    ap = tmp_path / "ap.nc"
    pass_file = str(campaign_dir / "pass.csv")
    args = ["invert", pass_file, "--vehicle", str(calibrated), "--units", "g"]
    assert main([*args, "--gravity-included", "-o", str(ap)]) == 0
    assert ap.stat().st_size > 0


def test_campaign_with_calibrated_vehicle_matches_true_vehicle(calibrated):
    """10 m beam, 20 % crack, class A road, 60 dB: BDPD with the calibrated inversion
    vehicle within 5 % of the BDPD peak of the true one (same passes and noise)."""
    calibrated_vehicle = load_vehicle(calibrated)
    road = iso8608_profile(-21.0, 11.0, road_class="A", seed=11)
    passes = {}
    for name, depth in (("healthy", 0.0), ("damaged", 0.2)):
        damage = beam_damage(span=10, depth=depth)
        cross = crossing(beam_bridge(span=10, damage=damage), speed=25, approach=20)
        passes[name] = (cross, simulate_axles(cross, TRUE, road))
    grid = common_grid(10.0)

    def campaign(vehicle):
        aps = []
        for seed, (cross, res) in zip((1, 2), passes.values(), strict=True):
            m = measure_pass(
                res, dt=cross.dt, inversion_vehicle=vehicle, snr_db=60, noise_seed=seed
            )
            aps.append((res.x[:, 0], m.ap[:, 0]))
        return bdpd(*aps[0], *aps[1], grid=grid)

    truth = campaign(TRUE)
    peak = np.max(np.abs(truth))
    assert peak > 1e-4  # the 20 % crack's BDPD (~0.3 mm)
    # measured: 2e-5 of the peak (a 10 % error in k_s alone gives 8 %)
    assert np.max(np.abs(campaign(calibrated_vehicle) - truth)) <= 0.05 * peak
    # the initial guesses (k_s -25 %, c_s +40 %, k_t +26 %) would not do (31 %)
    guess = QuarterCar(**{k: v for k, v in _props().items() if k != "tyre_damping"})
    assert np.max(np.abs(campaign(guess) - truth)) > 0.05 * peak


def test_vehicle_document_is_a_vehicle_file_of_the_same_car():
    props = _props() | {"tyre_damping": 0.0}
    doc = vehicle_document("quarter_car", props)
    assert doc["model"] == "quarter_car" and "tyre_damping" not in doc
    assert vehicle_from_dict(doc) == QuarterCar(
        **{k: v for k, v in props.items() if k != "tyre_damping"}
    )
    props["tyre_damping"] = 350.0  # the quarter_car file has no tyre damping
    doc = vehicle_document("quarter_car", props)
    assert doc["model"] == "linear"
    lin, ref = vehicle_from_dict(doc).linear(), linear_vehicle("quarter_car", props)
    for a, b in zip(lin.full_matrices(), ref.full_matrices(), strict=True):
        np.testing.assert_array_equal(a, b)
    assert lin.tyre_damping.tolist() == [350.0]
    assert set(lin.sensors) == {"axle1", "body_above_axle1"}


def test_noise_free_pass_is_fitted_exactly(record, known):
    """The forward model is the simulator's: a noise-free pass gives the truth."""
    t, x, a = record
    res = calibrate([_pass(t, a.T, x)], known, _props())
    for name, est in res.estimates.items():
        true = getattr(TRUE, name, 0.0)
        assert est.value == pytest.approx(true, rel=1e-6, abs=1e-2), name
    fit = res.passes[0]
    assert fit.position_offset.value == pytest.approx(0.0, abs=1e-6)
    assert fit.speed_factor.value == pytest.approx(1.0, abs=1e-9)


def _props() -> dict:
    return {k: v for k, v in GUESS.items() if k != "model"}


def test_misplaced_profile_biases_the_stiffnesses_unless_fitted(record, known):
    """5 cm of misplacement: a tyre-stiffness bias of several percent if the position
    is taken as registered; fitting the position removes it."""
    t, x, a = record
    p = _pass(t, _noisy(a), x + 0.05)
    fixed = calibrate([p], known, _props(), fit_position=False, fit_speed=False)
    fitted = calibrate([p], known, _props(), fit_speed=False)
    bias = fixed.estimates["tyre_stiffness"].value / TRUE.tyre_stiffness - 1
    assert abs(bias) > 0.02
    assert fitted.estimates["tyre_stiffness"].value == pytest.approx(
        TRUE.tyre_stiffness, rel=1e-3
    )
    assert fitted.passes[0].position_offset.value == pytest.approx(-0.05, abs=1e-4)


def test_scaling_every_mass_damping_and_stiffness_leaves_the_response(record, road):
    """Why every mass cannot be free: the response to a known profile is the same."""
    t, x, a = record
    props = _props() | {
        k: getattr(TRUE, k)
        for k in ("suspension_stiffness", "suspension_damping", "tyre_stiffness")
    }
    scaled = linear_vehicle(
        "quarter_car", {k: 1.37 * v for k, v in props.items()} | {"tyre_damping": 0}
    )
    _, _, b, _ = rigid_road_pass(scaled, road, x_first=x, dt=DT, speed=SPEED)
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * np.max(np.abs(a)))
    with pytest.raises(ValueError, match="every mass is free"):
        check_free("quarter_car", ["body_mass", "axle_mass", "tyre_stiffness"])
    check_free("quarter_car", ["axle_mass", "tyre_stiffness"])  # one mass: fine


def test_two_passes_are_fitted_jointly(record, road, known):
    """A second pass at 14 m/s from another start: one vehicle, two registrations;
    the joint fit is more precise than the first pass alone."""
    t, x, a = record
    t2 = np.arange(0.0, 80.0 / 14.0, DT)
    x2 = -35.0 + 14.0 * t2
    _, _, a2, _ = rigid_road_pass(TRUE, road, x_first=x2, dt=DT, speed=14.0)
    first = _pass(t, _noisy(a), x + 0.04)
    second = _pass(t2, _noisy(a2, seed=4), 0.99 * x2 - 0.02)
    joint = calibrate([first, second], known, _props())
    alone = calibrate([first], known, _props())
    for name in ("suspension_stiffness", "suspension_damping", "tyre_stiffness"):
        est = joint.estimates[name]
        assert est.value == pytest.approx(getattr(TRUE, name), rel=1e-3), name
        assert est.standard_error < alone.estimates[name].standard_error
    offsets = [p.position_offset.value for p in joint.passes]
    factors = [p.speed_factor.value for p in joint.passes]
    assert factors == pytest.approx([1.0, 1 / 0.99], abs=1e-5)
    assert offsets[0] == pytest.approx(-0.04, abs=1e-4)
    # s = c + offset + factor (0.99 x - 0.02 - c) = x with c = 20 m, factor 1/0.99
    assert offsets[1] == pytest.approx((0.02 + 20.0) / 0.99 - 20.0, abs=1e-4)


def test_one_mass_may_be_freed(record, known):
    """With the body mass weighed, a wrong axle mass (+15 %) is fitted too."""
    t, x, a = record
    props = _props() | {"axle_mass": 1.15 * TRUE.axle_mass}
    free = ["axle_mass", "suspension_stiffness", "suspension_damping", "tyre_stiffness"]
    res = calibrate([_pass(t, _noisy(a), x)], known, props, free=free)
    for name in free:
        assert res.estimates[name].value == pytest.approx(
            getattr(TRUE, name), rel=1e-3
        ), name
    assert res.properties["body_mass"] == TRUE.body_mass


def test_a_fit_that_does_not_converge_is_an_error(record, known):
    t, x, a = record
    with pytest.raises(CalibrationError, match="did not converge"):
        calibrate([_pass(t, _noisy(a), x)], known, _props(), max_evaluations=2)


# -- bad input: one line, exit status 2, nothing written ------------------------------


def _edited(campaign_dir, tmp_path, edit):
    doc = yaml.safe_load((campaign_dir / "calibration.yaml").read_text())
    edit(doc)
    for name in ("pass.csv", "profile.csv"):
        (tmp_path / name).write_bytes((campaign_dir / name).read_bytes())
    path = tmp_path / "calibration.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def _set(path, value):
    def edit(doc):
        *keys, last = path
        d = doc
        for k in keys:
            d = d[k]
        if value is KeyError:
            del d[last]
        else:
            d[last] = value

    return edit


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            _set(("free",), ["body_mass", "axle_mass", "suspension_stiffness"]),
            "every mass is free",
        ),
        (_set(("fit",), {"max_evaluations": 2}), "did not converge"),
        (_set(("signals", "units"), KeyError), "signals: missing key 'units'"),
        (_set(("signals", "units"), "mg"), "signals.units must be one of m/s2, g"),
        (_set(("passes", 0, "file"), "nowhere.csv"), "nowhere.csv: no such file"),
        (_set(("passes", 0, "profile_start"), "x"), "passes[0].profile_start"),
        (_set(("passes", 0, "profile_start"), 300.0), "pass.csv: only 0 samples"),
        (_set(("passes", 0, "speed"), 20.0), "passes[0].speed"),
        (
            _set(("registration",), {"fit_positions": True}),
            "unknown key 'fit_positions'",
        ),
        (_set(("fit_speed",), True), "unknown key 'fit_speed'"),
        (_set(("free",), ["tyre_mass"]), "free: unknown or not fittable 'tyre_mass'"),
        (_set(("vehicle", "model"), "half_car"), "vehicle: vehicle model half_car"),
        (_set(("signals", "gravity_included"), "yes"), "gravity_included must be true"),
        (_set(("signals", "lowpass_hz"), 20.0), "signals.lowpass_hz must be null"),
        (_set(("vehicle",), "linear.yaml"), "linear.yaml: no such file"),
        (_set(("vehicle", "model"), "linear"), "model must be quarter_car or half_car"),
    ],
)
def test_bad_calibration_file(campaign_dir, tmp_path, capsys, edit, message):
    path = _edited(campaign_dir, tmp_path, edit)
    out = tmp_path / "vehicle.yaml"
    assert main(["calibrate", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not out.exists()


def test_calibration_file_not_yaml(tmp_path, capsys):
    path = tmp_path / "calibration.yaml"
    path.write_text("vehicle: [unclosed\npasses: {\n")
    out = tmp_path / "vehicle.yaml"
    assert main(["calibrate", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not valid YAML" in err[0], err
    assert not out.exists()
    assert main(["calibrate", str(tmp_path / "none.yaml"), "-o", str(out)]) == 2
    assert "none.yaml: no such file" in capsys.readouterr().err


def test_bad_pass_file(campaign_dir, tmp_path, capsys):
    path = _edited(campaign_dir, tmp_path, lambda doc: None)
    out = tmp_path / "vehicle.yaml"
    lines = (tmp_path / "pass.csv").read_text().splitlines()
    cases = {
        "missing column": (
            [lines[0].replace("axle_acceleration", "axle_acc"), *lines[1:]],
            "missing column(s) axle_acceleration",
        ),
        "nan": (
            [
                *lines[:5],
                lines[5].replace(lines[5].split(",")[1], "nan", 1),
                *lines[6:],
            ],
            "line 6: column body_acceleration is NaN or inf",
        ),
        "time": (
            [lines[0], lines[2], lines[1], *lines[3:]],
            "time_s must be strictly increasing",
        ),
    }
    for name, (content, message) in cases.items():
        (tmp_path / "pass.csv").write_text("\n".join(content) + "\n")
        assert main(["calibrate", str(path), "-o", str(out)]) == 2, name
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0], (name, err)
        assert not out.exists()


def test_half_car_calibration_through_the_cli(tmp_path, road, known):
    """Two axles (VBI-2D's truck): both suspensions and tyres within 2 %, from a
    60 dB pass in m/s2 without gravity, position from speed_mps."""
    from bdpd.vehicle import HalfCar

    car = HalfCar()
    t = np.arange(0.0, 60.0 / SPEED, DT)
    x = -15.0 + SPEED * t
    _, _, a, _ = rigid_road_pass(car, road, x_first=x, dt=DT, speed=SPEED)
    sensors = {nm: a @ row for nm, row in car.linear().sensors.items()}
    noisy = add_channel_noise(sensors, snr_db=60, seed=9)
    names = {f"axle_acceleration_{k}": f"axle{k}" for k in (1, 2)}
    names |= {f"body_acceleration_{k}": f"body_above_axle{k}" for k in (1, 2)}
    speed = np.full_like(t, SPEED * 0.997)  # a speedometer reading 0.3 % low
    cols = np.column_stack([t, *(noisy[s] for s in names.values()), speed])
    header = ",".join(["time_s", *names, "speed_mps"])
    np.savetxt(tmp_path / "pass.csv", cols, delimiter=",", fmt="%.17g", header=header)
    (tmp_path / "pass.csv").write_text(
        (tmp_path / "pass.csv").read_text().removeprefix("# ")
    )
    np.savetxt(
        tmp_path / "profile.csv",
        np.column_stack([known.x, known.z]),
        delimiter=",",
        fmt="%.17g",
        header="x_m,elevation_m",
        comments="",
    )
    props = car.describe_properties()
    guess = props | {
        "suspension_stiffness": [4.5e6, 7.5e6],
        "suspension_damping": [1.3e4, 0.8e4],
        "tyre_stiffness": [2.1e6, 1.5e6],
    }
    doc = {
        "vehicle": {"model": "half_car", **guess},
        "profile": "profile.csv",
        "signals": {"units": "m/s2", "gravity_included": False},
        "passes": [{"file": "pass.csv", "profile_start": 15.0 * 0.997}],
    }
    (tmp_path / "calibration.yaml").write_text(yaml.safe_dump(doc))
    out = tmp_path / "truck.yaml"
    assert main(["calibrate", str(tmp_path / "calibration.yaml"), "-o", str(out)]) == 0
    fitted = load_vehicle(out)
    assert isinstance(fitted, HalfCar)
    for name in ("suspension_stiffness", "suspension_damping", "tyre_stiffness"):
        np.testing.assert_allclose(getattr(fitted, name), props[name], rtol=0.02)
        np.testing.assert_allclose(getattr(fitted, name), props[name], rtol=1e-3)
    assert max(fitted.tyre_damping) <= TYRE_DAMPING_BOUND
    assert fitted.axle_mass == car.axle_mass and fitted.body_mass == car.body_mass
