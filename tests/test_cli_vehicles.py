"""``bdpd simulate --vehicle FILE`` and ``bdpd diff`` of multi-axle passes (issue 14).

Shipped half car and 5-axle truck through the CLI in-process: dataset layout and
units, the apparent-profile identity per axle (and per tridem group) in the written
file, the axle-averaged BDPD, the quarter car unchanged, and every bad vehicle file
refused with one line naming the option and key, exit status 2, no output file.
"""

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from bdpd.cli import main
from bdpd.dataset import pass_dataset
from bdpd.difference import on_grid
from bdpd.inversion import apparent_profile
from bdpd.road import iso8608_profile
from bdpd.simulation import beam_bridge
from bdpd.vbi import crossing
from bdpd.vbi.single import simulate_pass as single_pass
from bdpd.vehicle import QuarterCar, vehicle_file

# short runs: 10 m beam, 12 m approach, 1 ms steps
RUN = ["--span", "10", "--approach", "12", "--speed", "25"]


def _load(path: Path) -> dict:
    return yaml.safe_load(path.read_text().replace("e6", "e+6").replace("e4", "e+4"))


def _write(tmp_path: Path, name: str, d: dict) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(d))
    return path


def _simulate(tmp_path, out: str, *extra: str) -> xr.Dataset:
    path = tmp_path / out
    assert main(["simulate", *RUN, *extra, "-o", str(path)]) == 0
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def _diff(tmp_path, base: str, mon: str, out: str) -> xr.Dataset:
    path = tmp_path / out
    args = ["diff", str(tmp_path / base), str(tmp_path / mon), "-o", str(path)]
    assert main(args) == 0
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


@pytest.fixture(scope="module")
def truck_undamped(tmp_path_factory) -> Path:
    """The shipped 5-axle truck without tyre damping (for the exact AP identity)."""
    d = _load(vehicle_file("articulated_5axle"))
    d.pop("tyre_damping")
    return _write(tmp_path_factory.mktemp("truck"), "truck", d)


@pytest.fixture(scope="module")
def passes(tmp_path_factory, truck_undamped):
    """Healthy and cracked passes of the half car and the truck on a class A road."""
    tmp = tmp_path_factory.mktemp("passes")
    out = {}
    for name, path in (
        ("half_car", vehicle_file("half_car")),
        ("truck", truck_undamped),
    ):
        road = ["--road", "iso", "--road-class", "A", "--seed", "3"]
        veh = ["--vehicle", str(path)]
        h = _simulate(tmp, f"{name}_h.nc", *veh, *road)
        d = _simulate(tmp, f"{name}_d.nc", *veh, *road, "--damage", "0.3")
        b = _diff(tmp, f"{name}_h.nc", f"{name}_d.nc", f"{name}_b.nc")
        out[name] = (h, d, b)
    return tmp, out


@pytest.mark.parametrize(
    "name, axles, spacing, ap_dim, ap_names, offsets",
    [
        ("half_car", 2, [0.0, 5.0], "axle", ["axle1", "axle2"], [0.0, 5.0]),
        (
            "truck",
            5,
            [0.0, 3.0, 9.6, 10.7, 11.8],
            "ap_contact",
            ["axle1", "axle2", "group3-5"],
            [0.0, 3.0, 10.7],
        ),
    ],
)
def test_multi_axle_pass_layout(
    passes, name, axles, spacing, ap_dim, ap_names, offsets
):
    _, out = passes
    h, _, _ = out[name]
    assert h.sizes["axle"] == axles
    np.testing.assert_allclose(h.axle_spacing.values, spacing, atol=1e-12)
    assert h.axle_spacing.attrs["units"] == "m"
    for v in (
        "body_acceleration",
        "axle_acceleration",
        "contact_force",
        "bridge_displacement",
        "road_profile",
    ):
        assert h[v].dims == ("time", "axle"), v
    assert h.apparent_profile.dims == ("time", ap_dim)
    assert h.attrs["ap_dimension"] == ap_dim
    assert list(h.ap_name.values) == ap_names
    np.testing.assert_allclose(h.ap_offset.values, offsets, atol=1e-12)
    units = {
        "body_acceleration": "m s-2",
        "axle_acceleration": "m s-2",
        "contact_force": "N",
        "bridge_displacement": "m",
        "road_profile": "m",
        "apparent_profile": "m",
        "x": "m",
        "time": "s",
    }
    for v, u in units.items():
        assert h[v].attrs["units"] == u, v
    for v in h.data_vars:
        assert "units" in h[v].attrs and "long_name" in h[v].attrs, v
    # x is the first axle's position: it starts at -approach and the record ends
    # when the last axle leaves the bridge
    assert h.x.values[0] == pytest.approx(-12.0)
    assert h.x.values[-1] - spacing[-1] == pytest.approx(10.0, abs=25 * 1e-3)
    # body acceleration above each axle = that sensor's reading
    for k in range(axles):
        np.testing.assert_array_equal(
            h.body_acceleration.values[:, k],
            h.sensor_acceleration.sel(sensor=f"body_above_axle{k + 1}").values,
        )
    # at rest on the approach: the static axle loads add up to the weight
    assert -h.contact_force.values[0].sum() > 0
    assert json.loads(h.attrs["inputs"])["vehicle"]["model"] == h.attrs["vehicle_model"]


@pytest.mark.parametrize("name", ["half_car", "truck"])
def test_ap_identity_per_axle_in_file(passes, name):
    """Noise-free, no tyre damping: AP = (weighted) r + w_b to round-off."""
    _, out = passes
    for ds in out[name][:2]:
        truth = (ds.road_profile + ds.bridge_displacement).values
        if "ap_weight" in ds:
            truth = truth @ ds.ap_weight.values.T
        assert np.max(np.abs(truth)) > 1e-3  # a real road, not a flat one
        assert np.max(np.abs(ds.apparent_profile.values - truth)) <= 1e-9
    if name == "truck":  # the tridem: stiffness-weighted mean of its three tyres
        w = out[name][0].ap_weight.values
        np.testing.assert_allclose(w[2], [0, 0, 1 / 3, 1 / 3, 1 / 3], atol=1e-12)
        assert "rigid axle group" in out[name][0].apparent_profile.attrs["comment"]


@pytest.mark.parametrize("name", ["half_car", "truck"])
def test_axle_averaged_bdpd(passes, name):
    _, out = passes
    h, _, b = out[name]
    ap_dim = h.attrs["ap_dimension"]
    assert b.bdpd.dims == (ap_dim, "x")
    assert b.bdpd_mean.dims == ("x",)
    np.testing.assert_allclose(
        b.bdpd_mean.values, b.bdpd.values.mean(axis=0), rtol=0, atol=1e-18
    )
    # the indicators are those of the average
    assert float(b.bdpd_peak) == pytest.approx(np.max(np.abs(b.bdpd_mean.values)))
    assert float(b.bdpd_at_damage) == pytest.approx(
        np.interp(7.0, b.x.values, b.bdpd_mean.values)
    )
    assert b.bdpd_axle_peak.dims == (ap_dim,)
    for c in range(b.sizes[ap_dim]):
        assert float(b.bdpd_axle_peak[c]) == pytest.approx(
            np.max(np.abs(b.bdpd.values[c]))
        )
    # a visible crack signature, equal to the true one (noise-free, no tyre damping)
    assert float(b.bdpd_peak) > 1e-5 and float(b.bdpd_axle_peak.min()) > 1e-5
    assert float(b.bdpd_error) < 1e-9
    assert float(b.bdpd_axle_error.max()) < 1e-9
    # each axle's BDPD equals its own difference taken by hand from the passes
    d = out[name][1]
    c = b.sizes[ap_dim] - 1
    off = float(h.ap_offset[c])
    by_hand = on_grid(
        d.x.values - off, d.apparent_profile.values[:, c], b.x.values
    ) - on_grid(h.x.values - off, h.apparent_profile.values[:, c], b.x.values)
    np.testing.assert_allclose(b.bdpd.values[c], by_hand, rtol=0, atol=1e-15)


def test_diff_refuses_different_vehicles(passes, tmp_path, capsys):
    tmp, _ = passes
    _simulate(tmp_path, "qc.nc")
    half = _load(vehicle_file("half_car"))
    half["body_mass"] = 12000
    _simulate(tmp_path, "half2.nc", "--vehicle", str(_write(tmp_path, "h2", half)))
    capsys.readouterr()
    for a, b in (
        (tmp / "half_car_h.nc", tmp / "truck_d.nc"),
        (tmp / "half_car_h.nc", tmp_path / "qc.nc"),
        (tmp_path / "qc.nc", tmp / "half_car_d.nc"),
        (tmp / "half_car_h.nc", tmp_path / "half2.nc"),
    ):
        out = tmp_path / "refused.nc"
        assert main(["diff", str(a), str(b), "-o", str(out)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "same vehicle" in err[0], err
        assert not out.exists()


def test_quarter_car_dataset_unchanged(tmp_path):
    """The default CLI pass is main's single-contact path, variable for variable.

    Built here from the unchanged pieces (``bdpd.vbi.single.simulate_pass``,
    ``bdpd.inversion.apparent_profile``, ``pass_dataset``) and compared bit for bit;
    ``--vehicle quarter_car.yaml`` gives the same file.
    """
    road = ["--road", "iso", "--seed", "2"]
    cli = _simulate(tmp_path, "qc.nc", *road)
    from_file = _simulate(
        tmp_path, "qc_file.nc", *road, "--vehicle", str(vehicle_file("quarter_car"))
    )
    cross = crossing(beam_bridge(span=10), speed=25, approach=12)
    res = single_pass(cross, QuarterCar(), iso8608_profile(-13, 11, seed=2))
    ap = apparent_profile(
        res.body_acceleration,
        res.axle_acceleration,
        vehicle=QuarterCar(),
        dt=cross.dt,
        true_state=res.initial_state,
    )
    ref = pass_dataset(res, ap)
    assert set(cli.dims) == {"time"}
    assert set(cli.variables) == set(ref.variables)
    for v in ref.variables:
        assert cli[v].dims == ref[v].dims, v
        np.testing.assert_array_equal(cli[v].values, ref[v].values, err_msg=v)
        assert cli[v].attrs.get("units") == ref[v].attrs.get("units"), v
    for v in cli.variables:
        np.testing.assert_array_equal(cli[v].values, from_file[v].values, err_msg=v)
    assert "axle" not in cli.dims and "vehicle_model" not in cli.attrs


def _half(**changes) -> dict:
    d = _load(vehicle_file("half_car"))
    for k, v in changes.items():
        if v is None:
            d.pop(k)
        else:
            d[k] = v
    return d


def _linear(**changes) -> dict:
    d = _load(vehicle_file("linear_quarter_car"))
    d.update(changes)
    return d


BAD_VEHICLES = {
    "unknown model": ({"model": "tricycle", "body_mass": 1.0}, "model"),
    "missing property": (_half(body_pitch_inertia=None), "body_pitch_inertia"),
    "extra property": (_half(colour="red"), "colour"),
    "list length": (_half(axle_mass=[900.0]), "axle_mass"),
    "non-positive mass": (_half(body_mass=0.0), "body_mass"),
    "non-positive stiffness": (
        _half(tyre_stiffness=[1.75e6, -1.0]),
        "tyre_stiffness",
    ),
    "spacing not increasing": (_half(axle_spacing=[0.0, 0.0]), "axle_spacing"),
    "cg outside wheelbase": (_half(centre_of_gravity=6.0), "centre_of_gravity"),
    "mass not SPD": (_linear(mass=[[16200, 0], [0, -700]]), "mass"),
}


@pytest.mark.parametrize("case", sorted(BAD_VEHICLES))
def test_bad_vehicle_file(tmp_path, capsys, case):
    d, key = BAD_VEHICLES[case]
    path = _write(tmp_path, "bad", d)
    out = tmp_path / "out.nc"
    assert main(["simulate", *RUN, "--vehicle", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("--vehicle: ") and key in err[0], err[0]
    assert not out.exists()


@pytest.mark.parametrize("content", [None, "model: [half_car\n"])
def test_unreadable_vehicle_file(tmp_path, capsys, content):
    path = tmp_path / "v.yaml"
    if content is not None:
        path.write_text(content)
    out = tmp_path / "out.nc"
    assert main(["simulate", *RUN, "--vehicle", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("--vehicle: "), err
    assert not out.exists()


def test_road_covers_every_axle(tmp_path, capsys):
    """ISO road: [-(approach + wheelbase) - 1, L + wheelbase + exit + 1]; a road
    file must cover [-(approach + wheelbase), L + wheelbase + exit]."""
    truck = vehicle_file("articulated_5axle")
    ds = _simulate(tmp_path, "t.nc", "--vehicle", str(truck), "--road", "iso")
    road = json.loads(ds.attrs["inputs"])["road"]
    text = json.dumps(road)
    assert np.isfinite(ds.road_profile.values).all()
    assert np.any(ds.road_profile.values[:, -1] != 0), text
    # a road file long enough for the quarter car but not for the last axle
    x = np.arange(-13.0, 11.0 + 1e-9, 0.05)
    csv = tmp_path / "road.csv"
    csv.write_text("x_m,elevation_m\n" + "".join(f"{v},0.0\n" for v in x))
    args = ["--road", "file", "--road-file", str(csv)]
    assert main(["simulate", *RUN, *args, "-o", str(tmp_path / "ok.nc")]) == 0
    out = tmp_path / "short.nc"
    capsys.readouterr()
    assert main(["simulate", *RUN, *args, "--vehicle", str(truck), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("--road-file: "), err
    assert "[-23.8, 21.8]" in err[0], err[0]
    assert not out.exists()


def test_measure_pass_multi_axle_noise_per_channel():
    """Each sensor channel: its own sigma (own rms) and own child stream, in order."""
    from bdpd.measurement import measure_pass
    from bdpd.noise import add_channel_noise
    from bdpd.vbi import simulate_pass
    from bdpd.vehicle import load_vehicle

    truck = load_vehicle(vehicle_file("articulated_5axle"))
    cross = crossing(beam_bridge(span=10), speed=25, approach=5)
    res = simulate_pass(cross, truck, iso8608_profile(-18, 23, seed=1))
    clean = res.sensor_accelerations()
    m = measure_pass(res, dt=cross.dt, snr_db=20, noise_seed=7)
    expected = add_channel_noise(clean, snr_db=20, seed=7)
    assert list(m.accelerations) == list(clean)
    for name in clean:
        np.testing.assert_array_equal(m.accelerations[name], expected[name])
        noise = m.accelerations[name] - clean[name]
        rms = np.sqrt(np.mean(clean[name] ** 2))
        assert 0.05 * rms < np.std(noise) < 0.2 * rms  # 20 dB: sigma = 0.1 rms
    np.testing.assert_array_equal(
        m.body_acceleration[:, 0], m.accelerations["body_above_axle1"]
    )
    assert m.ap.shape == (res.time.size, 3) and m.profiles.names[-1] == "group3-5"
    ref = measure_pass(res, dt=cross.dt)  # noise-free: the exact inversion
    assert np.max(np.abs(m.ap - ref.ap)) > 0
    with pytest.raises(ValueError, match="snr_db must be None"):
        measure_pass(res, dt=cross.dt, snr_db=20, accelerations=clean)
