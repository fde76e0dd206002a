"""Pass files (bdpd.recording) and bdpd invert/campaign on them: round trips in both
unit conventions, 500 Hz against 1 kHz, and every bad input the CLI must refuse."""

import json
import math

import numpy as np
import pytest
import xarray as xr
import yaml

from bdpd import campaign as C
from bdpd import healthy_campaigns as H
from bdpd.cli import main
from bdpd.recording import STANDARD_GRAVITY, RecordingWarning, lowpass, read_recording

SPAN = 10.0
STATES = ("baseline", "2026-12", "baseline", "2026-12")


def _manifest(files, *, units="m/s2", gravity=False, extra=None, passes_extra=None):
    d = {
        "name": "t",
        "bridge": {"span": SPAN},
        "signals": {"units": units, "gravity_included": gravity},
        "damage_at": 7.0,
        "calibration": {"wander_sigma": 0.0, "snr_db": None, "road_spacing": 0.01},
        "passes": [
            {"file": f, "state": s, "bridge_start": 0.0, **(passes_extra or {})}
            for f, s in zip(files, STATES, strict=False)
        ],
    }
    d.update(extra or {})
    return d


@pytest.fixture(scope="module")
def simulated():
    """Four noise-free passes (two states, 24-26 m/s, own entry states) at 1 kHz."""
    m = C.manifest_from_dict(_manifest([f"p{i}.csv" for i in range(4)]))
    plans = [
        H.PassPlan(s, v, 0.001, -40.0, SPAN + 2.0)
        for s, v in zip(STATES, (24.0, 26.0, 25.3, 24.6), strict=True)
    ]
    passes = H.simulate_campaign(
        m,
        plans,
        seed=11,
        damage={"depth": 0.2, "at": 0.7},
        damaged_states=("2026-12",),
        lead_ins=(10.0, 25.0, 15.0, 30.0),
    )
    return m, passes, C.analyse_passes(passes, m)


def _write_csv(path, rec, *, units, gravity, step=1):
    scale = STANDARD_GRAVITY if units == "g" else 1.0
    g = STANDARD_GRAVITY if gravity else 0.0
    cols = [
        rec.time,
        *(
            (rec.sensors[k] + g) / scale
            for k in ("body_acceleration", "axle_acceleration")
        ),
        rec.position,
    ]
    rows = np.column_stack(cols)[::step]
    with open(path, "w") as fh:
        fh.write(
            "# logger\ntime_s,body_acceleration,axle_acceleration,position_m,extra\n"
        )
        for r in rows:
            fh.write(",".join(repr(float(v)) for v in r) + ",0\n")


def _run_campaign(tmp_path, d, *extra):
    (tmp_path / "manifest.yaml").write_text(yaml.safe_dump(d))
    out = tmp_path / "campaign.nc"
    code = main(["campaign", str(tmp_path / "manifest.yaml"), "-o", str(out), *extra])
    return code, out


@pytest.mark.parametrize("units,gravity", [("m/s2", False), ("g", True)])
def test_round_trip_at_own_sampling(simulated, tmp_path, units, gravity, capsys):
    m, passes, memory = simulated
    files = []
    for i, p in enumerate(passes):
        files.append(f"p{i}.csv")
        _write_csv(tmp_path / files[-1], p.recording, units=units, gravity=gravity)
    code, out = _run_campaign(tmp_path, _manifest(files, units=units, gravity=gravity))
    assert code == 0, capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        assert ds.bdpd.dims == ("state", "x")
        assert list(ds.state.values) == ["baseline", "2026-12"]
        np.testing.assert_allclose(ds.bdpd.values, memory.bdpd, rtol=0, atol=1e-9)
        np.testing.assert_array_equal(ds.bdpd.values[0], 0.0)
        assert ds.apparent_profile.dims == ("pass", "x_road")
        assert float(ds.bdpd_peak[1]) > 1e-4  # the crack's signature is there
        assert json.loads(ds.attrs["pass_files_sha256"]).keys() == set(files)
    summary = json.loads(capsys.readouterr().out)
    assert summary["states"]["2026-12"]["bdpd_peak"] == pytest.approx(
        float(memory.indicators["bdpd_peak"][1]), abs=1e-9
    )


def test_500_hz_within_the_interpolation_target(simulated, tmp_path, capsys):
    """The 1 kHz passes written at 500 Hz: BDPD within 5 % of the crack's peak."""
    m, passes, memory = simulated
    files = []
    for i, p in enumerate(passes):
        files.append(f"p{i}.csv")
        _write_csv(tmp_path / files[-1], p.recording, units="g", gravity=True, step=2)
    code, out = _run_campaign(tmp_path, _manifest(files, units="g", gravity=True))
    assert code == 0, capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        peak = float(memory.indicators["bdpd_peak"][1])
        err = float(np.max(np.abs(ds.bdpd.values[1] - memory.bdpd[1])))
    print(
        f"500 Hz vs 1 kHz: max |dBDPD| = {err * 1e6:.2f} um, {100 * err / peak:.2f} % of the peak {peak * 1e6:.1f} um"
    )
    assert err <= 0.05 * peak


def test_units_and_gravity_warnings(simulated, tmp_path):
    _, passes, _ = simulated
    path = tmp_path / "p.csv"
    _write_csv(path, passes[0].recording, units="g", gravity=True)
    with pytest.warns(RecordingWarning, match="looks like g with gravity included"):
        read_recording(path, units="m/s2", gravity_included=False)
    with pytest.warns(RecordingWarning, match="gravity included"):
        read_recording(path, units="g", gravity_included=False)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rec = read_recording(path, units="g", gravity_included=True)
    np.testing.assert_allclose(
        rec.sensors["axle_acceleration"],
        passes[0].recording.sensors["axle_acceleration"],
        atol=1e-12,
    )


def test_lowpass_is_zero_phase():
    dt = 0.002
    t = np.arange(0, 4, dt)
    slow, fast = np.sin(2 * np.pi * 2 * t), np.sin(2 * np.pi * 150 * t)
    y = lowpass(slow + fast, dt=dt, cutoff_hz=30.0)
    mid = slice(500, -500)
    assert np.max(np.abs(y[mid] - slow[mid])) < 1e-3  # no phase shift, fast part gone
    with pytest.raises(ValueError, match="Nyquist"):
        lowpass(slow, dt=dt, cutoff_hz=300.0)


def test_invert_command(simulated, tmp_path, capsys):
    _, passes, _ = simulated
    _write_csv(tmp_path / "p.csv", passes[0].recording, units="g", gravity=True)
    out = tmp_path / "ap.nc"
    code = main(
        [
            "invert",
            str(tmp_path / "p.csv"),
            "--units",
            "g",
            "--gravity-included",
            "--bridge-start",
            "0",
            "--span",
            "10",
            "-o",
            str(out),
        ]
    )
    assert code == 0, capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        np.testing.assert_allclose(
            ds.apparent_profile.values, passes[0].profile.ap, atol=1e-12
        )
        assert float(ds.x[0]) == pytest.approx(-40.0, abs=0.05)


# -- bad input: exit 2, one line naming the file and column or key, nothing written --


def _good(tmp_path, simulated):
    _, passes, _ = simulated
    files = []
    for i, p in enumerate(passes[:2]):
        files.append(f"p{i}.csv")
        _write_csv(
            tmp_path / files[-1], p.recording, units="m/s2", gravity=False, step=4
        )
    return _manifest(files)


def _edit_csv(path, fn):
    lines = path.read_text().splitlines()
    path.write_text("\n".join(fn(lines)) + "\n")


def _set(lines, row, col, value):
    cells = lines[row].split(",")
    cells[col] = value
    lines[row] = ",".join(cells)
    return lines


BAD = {
    "missing column": (
        lambda p: _edit_csv(
            p,
            lambda ls: [ls[0], ls[1].replace("axle_acceleration", "axle_acc")] + ls[2:],
        ),
        None,
        "missing column.*axle_acceleration",
    ),
    "NaN": (
        lambda p: _edit_csv(p, lambda ls: _set(ls, 50, 1, "nan")),
        None,
        "line .*body_acceleration is NaN or inf",
    ),
    "inf": (
        lambda p: _edit_csv(p, lambda ls: _set(ls, 50, 2, "inf")),
        None,
        "axle_acceleration is NaN or inf",
    ),
    "non-monotonic time": (
        lambda p: _edit_csv(p, lambda ls: _set(ls, 50, 0, "0.0")),
        None,
        "time_s must be strictly increasing",
    ),
    "non-uniform time": (
        lambda p: _edit_csv(p, lambda ls: ls[:50] + ls[51:]),
        None,
        "time_s is not uniform",
    ),
    "position short of the bridge": (
        None,
        lambda d: d["passes"][0].update(bridge_start=5.0),
        "does not cover|not the bridge",
    ),
    "missing pass file": (
        None,
        lambda d: d["passes"][0].update(file="nope.csv"),
        "nope.csv: no such pass file",
    ),
    "unknown reference": (
        None,
        lambda d: d.update(reference="2025-01"),
        "reference '2025-01'",
    ),
    "unknown key": (
        None,
        lambda d: d["signals"].update(unit="g"),
        "unknown key signals.unit",
    ),
    "wrong type": (
        None,
        lambda d: d.update(processing={"skip_s": "half"}),
        "processing.skip_s must be a number",
    ),
    "pass key wrong type": (
        None,
        lambda d: d["passes"][1].update(bridge_start=[1]),
        r"passes\[1\].bridge_start",
    ),
    "undeclared units": (
        None,
        lambda d: d["signals"].pop("units"),
        "units of the accelerations are not declared",
    ),
    "unknown units": (
        None,
        lambda d: d["signals"].update(units="mg"),
        "signals.units must be one of m/s2, g",
    ),
    "unknown alignment": (
        None,
        lambda d: d.update(alignment={"method": "xcorr"}),
        "alignment.method",
    ),
    "unknown top-level key": (
        None,
        lambda d: d.update(passes_dir="x"),
        "unknown key passes_dir",
    ),
    "state as mapping": (
        None,
        lambda d: d["passes"][0].update(state={"a": 1}),
        r"passes\[0\].state",
    ),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_exits_2_and_writes_nothing(simulated, tmp_path, capsys, case):
    d = _good(tmp_path, simulated)
    edit_file, edit_manifest, match = BAD[case]
    if edit_file:
        edit_file(tmp_path / "p0.csv")
    if edit_manifest:
        edit_manifest(d)
    capsys.readouterr()
    code, out = _run_campaign(tmp_path, d)
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1, err
    assert err.startswith("bdpd: error:")
    import re

    assert re.search(match, err), err
    assert not out.exists()
    if edit_file:
        assert "p0.csv" in err


def test_dates_stay_strings(simulated, tmp_path, capsys):
    d = _good(tmp_path, simulated)
    d["passes"][1]["state"] = "2026-06-01"
    (tmp_path / "manifest.yaml").write_text(
        yaml.safe_dump(d).replace("'2026-06-01'", "2026-06-01")
    )
    m = C.load_manifest(tmp_path / "manifest.yaml")
    assert m.states == ("baseline", "2026-06-01")


def test_p_value_and_threshold_agree():
    sims = np.arange(1.0, 100.0)  # N = 99
    thr = H.threshold_of(sims, 0.05)  # m = 5: the 5th largest
    assert thr == 95.0
    for obs in (94.5, 95.0, 95.5, 120.0):
        assert (H.p_value(obs, sims) <= 0.05) == (obs > thr)
    assert H.p_value(1000.0, sims) == pytest.approx(1 / 100)
    assert math.isclose(H.p_value(0.0, sims), 1.0)
    with pytest.raises(ValueError, match="too few"):
        H.threshold_of(np.arange(10.0), 0.05)


# -- multi-axle: body_acceleration_K / axle_acceleration_K and netCDF passes --------


def test_half_car_campaign_matches_bdpd_diff(tmp_path, capsys):
    """Half-car passes from `bdpd simulate` (smooth road: the true initial state is
    zero) as netCDF and as CSV with _K columns: the campaign's per-axle BDPD equals
    `bdpd diff`'s to 1e-12 m."""
    from bdpd.vehicle import vehicle_file

    veh = str(vehicle_file("half_car"))
    common = ["--vehicle", veh, "--approach", "20", "--exit", "8", "--dt", "0.002"]
    assert main(["simulate", *common, "-o", str(tmp_path / "h.nc")]) == 0
    assert (
        main(["simulate", *common, "--damage", "0.2", "-o", str(tmp_path / "d.nc")])
        == 0
    )
    assert (
        main(
            [
                "diff",
                str(tmp_path / "h.nc"),
                str(tmp_path / "d.nc"),
                "-o",
                str(tmp_path / "b.nc"),
            ]
        )
        == 0
    )
    with xr.open_dataset(tmp_path / "d.nc") as ds:  # the damaged pass as a logger CSV
        sens = [str(s) for s in ds.sensor.values]
        cols = {"time_s": ds.time.values, "position_m": ds.x.values + 20.0}
        for k in (1, 2):
            cols[f"body_acceleration_{k}"] = (
                ds.sensor_acceleration.values[:, sens.index(f"body_above_axle{k}")]
                + STANDARD_GRAVITY
            ) / STANDARD_GRAVITY
            cols[f"axle_acceleration_{k}"] = (
                ds.sensor_acceleration.values[:, sens.index(f"axle{k}")]
                + STANDARD_GRAVITY
            ) / STANDARD_GRAVITY
    with open(tmp_path / "d.csv", "w") as fh:
        fh.write(",".join(cols) + "\n")
        for row in zip(*cols.values(), strict=True):
            fh.write(",".join(repr(float(v)) for v in row) + "\n")
    d = {
        "name": "half",
        "bridge": {"span": 10.0},
        "vehicle": veh,
        "signals": {"units": "g", "gravity_included": True},
        "processing": {"drift_removal": "none"},
        "passes": [
            {"file": "h.nc", "state": "baseline"},
            {"file": "d.csv", "state": "cracked", "bridge_start": 20.0},
        ],
    }
    capsys.readouterr()
    code, out = _run_campaign(tmp_path, d)
    assert code == 0, capsys.readouterr().err
    with xr.open_dataset(out) as c, xr.open_dataset(tmp_path / "b.nc") as b:
        assert c.apparent_profile.dims == ("pass", "x_road", "axle")
        assert list(c.axle.values) == ["axle1", "axle2"]
        np.testing.assert_allclose(
            c.bdpd_axle.values[1], b.bdpd.values, rtol=0, atol=1e-12
        )
        np.testing.assert_allclose(
            c.bdpd.values[1], b.bdpd_mean.values, rtol=0, atol=1e-12
        )
        assert float(c.bdpd_peak[1]) > 1e-4
    # calibration of a multi-axle campaign is refused, naming what is missing
    out.unlink()
    code, out = _run_campaign(tmp_path, d, "--calibrate", "19")
    assert (
        code == 2 and "quarter car only" in capsys.readouterr().err and not out.exists()
    )


def test_too_few_calibration_campaigns_refused_before_any_work(
    simulated, tmp_path, capsys
):
    d = _good(tmp_path, simulated)
    capsys.readouterr()
    code, out = _run_campaign(tmp_path, d, "--calibrate", "10")
    err = capsys.readouterr().err
    assert code == 2 and "too few" in err and "need at least 19" in err
    assert not out.exists()


def test_accelerating_pass_maps_time_to_position(tmp_path, capsys):
    """A pass accelerating at 1.5 m/s2 (position_m from the odometer) against one at
    constant speed: the CSV round trip gives the in-memory BDPD to 1e-9 m."""
    from bdpd import scenario as sc
    from bdpd.recording import Recording

    carpet = sc.scenario_carpet(
        sc.resolve({"road": {"approach": 70.0, "exit": 5.0}}), seed=4
    )
    cache = sc.ModelCache()
    recs = []
    for acc, damaged in ((0.0, False), (1.5, True)):
        s = sc.resolve(
            {
                "road": {"approach": 60.0, "exit": 2.0},
                "vehicle": {"acceleration": acc},
                "measurement": {"dt": 0.002},
                "damage": {"depth": 0.2 if damaged else 0.0},
            }
        )
        res = cache.forward(
            s,
            damaged=damaged,
            y=sc.wheel_position(s, "baseline"),
            carpet=carpet,
            vehicle=sc.vehicles(s)[0],
        )
        recs.append(
            Recording(
                path="sim",
                time=res.time,
                dt=0.002,
                sensors={
                    "body_acceleration": res.body_acceleration,
                    "axle_acceleration": res.axle_acceleration,
                },
                position=res.x + 60.0,
                speed=None,
            )
        )
    assert np.ptp(np.diff(recs[1].position)) > 1e-3  # it really accelerates
    d = _manifest(["c.csv", "a.csv"], units="g", gravity=True)
    d["passes"] = [
        {"file": "c.csv", "state": "baseline", "bridge_start": 60.0},
        {"file": "a.csv", "state": "later", "bridge_start": 60.0},
    ]
    m = C.manifest_from_dict(d)
    memory = C.analyse_passes(
        [
            C._pass(n, st, r, r.position - 60.0, m)
            for n, st, r in zip(("c", "a"), ("baseline", "later"), recs, strict=True)
        ],
        m,
    )
    for name, r in zip(("c.csv", "a.csv"), recs, strict=True):
        _write_csv(tmp_path / name, r, units="g", gravity=True)
    code, out = _run_campaign(tmp_path, d)
    assert code == 0, capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        np.testing.assert_allclose(ds.bdpd.values, memory.bdpd, rtol=0, atol=1e-9)
        assert float(ds.bdpd_peak[1]) > 1e-4
