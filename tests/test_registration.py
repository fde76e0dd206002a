"""Registration of passes along the road (issue 18): bdpd.registration.

Simulated passes (bdpd.scenario.scenario_pass, the studies' own pass path) over a
class A road with a 60 m approach, 60 dB noise; the pass to register is given
declared positions ``e + k * x_true`` (a bridge start declared ``e`` metres off, an
odometer reading ``k`` times the distance), the reference pass its true positions, so
the truth of the registration is ``shift = e``, ``scale = k``.
"""

import numpy as np
import pytest

from bdpd import scenario as sc
from bdpd.difference import bdpd
from bdpd.registration import Registration, register, road_mask

SPAN = 10.0
GRID = np.linspace(0.0, SPAN, 401)


def _passes(road_class: str = "A", *, exit: float = 0.0, seed: int = 1, **over):
    s = sc.resolve(
        {
            "road": {"class": road_class, "approach": 60.0, "exit": exit},
            "measurement": {"snr_db": 60.0},
            "damage": {"depth": 0.2},
            **over,
        }
    )
    cache = sc.ModelCache()
    road, nb, nm = sc._pair_seed(seed).spawn(3)
    carpet = sc.scenario_carpet(s, seed=road)

    def one(which, damaged, noise):
        return sc.scenario_pass(
            s,
            which=which,
            damaged=damaged,
            carpet=carpet,
            cache=cache,
            noise_seed=noise,
        )

    return (
        one("baseline", False, nb),
        one("monitoring", True, nm),
        one("monitoring", False, nm),
    )


@pytest.fixture(scope="module")
def class_a():
    """(baseline, damaged monitoring, healthy monitoring) on class A, approach only."""
    return _passes()


@pytest.fixture(scope="module")
def class_a_exit():
    """The same with 20 m of road recorded after the bridge."""
    return _passes(exit=20.0)


@pytest.mark.parametrize("offset", [-5.0, 3.3, 5.0])
def test_declared_offsets_are_registered_to_a_tenth_of_a_millimetre(class_a, offset):
    ref, mon, _ = class_a
    reg = register(ref.forward.x, ref.ap, offset + mon.forward.x, mon.ap, span=SPAN)
    assert not reg.flagged, reg.reason
    assert reg.scale == 1.0
    # the issue asks for about 1 mm (a residual delta leaves ~delta x slope in the
    # BDPD); the estimate is within 0.1 mm
    assert abs(reg.shift - offset) < 1e-4
    assert reg.correlation > 0.99
    assert reg.sharpness > 0.5
    assert reg.significance > 10


def test_bdpd_after_registration_matches_the_correctly_positioned_one(class_a):
    ref, mon, _ = class_a
    truth = bdpd(ref.forward.x, ref.ap, mon.forward.x, mon.ap, grid=GRID)
    peak = np.max(np.abs(truth))
    assert peak > 2e-4  # the 20 % crack's BDPD (~0.3 mm) is there
    for offset in (-5.0, 5.0):
        declared = offset + mon.forward.x
        reg = register(ref.forward.x, ref.ap, declared, mon.ap, span=SPAN)
        registered = bdpd(
            ref.forward.x, ref.ap, reg.to_reference(declared), mon.ap, grid=GRID
        )
        assert np.max(np.abs(registered - truth)) < 0.05 * peak
        if declared[-1] >= SPAN:  # unregistered, the road's profile swamps the crack
            raw = bdpd(ref.forward.x, ref.ap, declared, mon.ap, grid=GRID)
            assert np.max(np.abs(raw - truth)) > 5 * peak


@pytest.mark.parametrize("fixture", ["class_a", "class_a_exit"])
def test_odometer_two_percent_long_with_scale(request, fixture):
    ref, mon, _ = request.getfixturevalue(fixture)
    truth = bdpd(ref.forward.x, ref.ap, mon.forward.x, mon.ap, grid=GRID)
    declared = -4.0 + 1.02 * mon.forward.x
    reg = register(ref.forward.x, ref.ap, declared, mon.ap, span=SPAN, scale=True)
    assert not reg.flagged, reg.reason
    assert abs(reg.shift + 4.0) < 2.5e-4
    assert abs(reg.scale - 1.02) < 1e-5
    registered = bdpd(
        ref.forward.x, ref.ap, reg.to_reference(declared), mon.ap, grid=GRID
    )
    assert np.max(np.abs(registered - truth)) < 0.05 * np.max(np.abs(truth))
    # without scale the same pass cannot be matched to a millimetre
    fixed = register(ref.forward.x, ref.ap, declared, mon.ap, span=SPAN)
    assert fixed.flagged or abs(fixed.shift + 4.0) > 1e-3


def test_registration_is_relative_to_the_reference_pass(class_a):
    ref, mon, _ = class_a
    reg = register(2.0 + ref.forward.x, ref.ap, -3.0 + mon.forward.x, mon.ap, span=SPAN)
    assert abs(reg.shift - (-3.0 - 2.0)) < 1e-4


def test_the_span_is_never_looked_at(class_a):
    ref, damaged, healthy = class_a
    declared = 4.0 + damaged.forward.x
    opts = {"span": SPAN, "max_shift": 8.0}
    reg = register(ref.forward.x, ref.ap, declared, damaged.ap, **opts)
    road_p = road_mask(declared, span=SPAN, guard=8.0)
    road_r = road_mask(ref.forward.x, span=SPAN, guard=8.0)
    # the same pass with another span AP: the healthy bridge's (the damage removed;
    # the noise's sigma follows each pass's rms, so the road part is kept as it is),
    # and a 5 mm bump on the declared span of both passes, widened by the guard
    for ap_ref, ap in (
        (ref.ap, np.where(road_p, damaged.ap, healthy.ap)),
        (ref.ap + np.where(road_r, 0.0, 5e-3), damaged.ap + np.where(road_p, 0, 5e-3)),
    ):
        assert np.any(np.abs(ap - damaged.ap) > 1e-4)
        other = register(ref.forward.x, ap_ref, declared, ap, **opts)
        assert other == reg  # bit for bit: shift, scale and quality
    # ... while changing the road does move it
    moved = damaged.ap + np.where(declared < -20.0, 1e-3 * np.sin(declared), 0.0)
    assert register(ref.forward.x, ref.ap, declared, moved, **opts) != reg


def test_a_smooth_road_is_flagged_and_refused():
    ref, mon, _ = _passes("smooth")
    reg = register(ref.forward.x, ref.ap, 2.0 + mon.forward.x, mon.ap, span=SPAN)
    assert reg.flagged
    assert "too smooth" in reg.reason
    assert np.isnan(reg.shift)
    with pytest.raises(ValueError, match="registration of pass 2 is ambiguous"):
        reg.to_reference(mon.forward.x, name="pass 2")


@pytest.mark.parametrize("seed", [7, 9])
def test_an_unrelated_road_is_flagged(class_a, seed):
    ref, _, _ = class_a
    _, other, _ = _passes(seed=seed)  # another carpet: nothing in common
    reg = register(ref.forward.x, ref.ap, other.forward.x, other.ap, span=SPAN)
    assert reg.flagged
    assert "does not stand out" in reg.reason  # seed 9 by chance correlates 0.29
    assert reg.significance < 4.0


def test_wheel_paths_far_apart_are_flagged():
    ref, mon, _ = _passes(wander={"monitoring": 0.8})
    reg = register(ref.forward.x, ref.ap, 2.0 + mon.forward.x, mon.ap, span=SPAN)
    assert reg.flagged


def test_a_shift_at_or_beyond_max_shift_is_flagged(class_a):
    ref, mon, _ = class_a
    at = register(
        ref.forward.x, ref.ap, 5.0 + mon.forward.x, mon.ap, span=SPAN, max_shift=5.0
    )
    assert at.flagged
    assert "at the bound max_shift = 5 m" in at.reason
    beyond = register(
        ref.forward.x, ref.ap, 7.0 + mon.forward.x, mon.ap, span=SPAN, max_shift=5.0
    )
    assert beyond.flagged  # the true position is not searched: no match at all


def test_the_reference_itself_is_the_identity(class_a):
    ref, _, _ = class_a
    reg = register(ref.forward.x, ref.ap, ref.forward.x, ref.ap, span=SPAN)
    assert abs(reg.shift) < 1e-9 and reg.correlation > 1 - 1e-9
    ident = Registration.identity()
    assert np.array_equal(ident.to_reference(ref.forward.x), ref.forward.x)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"max_shift": 0.0}, "max_shift must be > 0"),
        ({"max_shift": -1.0}, "max_shift must be > 0"),
        ({"max_shift": float("nan")}, "max_shift must be finite"),
        ({"max_scale": 1.5}, "max_scale must be in"),
        ({"span": 0.0}, "span must be > 0"),
        ({"degree": 1.5}, "degree must be an integer"),
        ({"guard": -1.0}, "guard must be >= 0"),
    ],
)
def test_bad_arguments_are_refused_naming_them(class_a, kwargs, message):
    ref, mon, _ = class_a
    args = {"span": SPAN, **kwargs}
    with pytest.raises(ValueError, match=message):
        register(ref.forward.x, ref.ap, mon.forward.x, mon.ap, **args)


def test_bad_arrays_are_refused(class_a):
    ref, mon, _ = class_a
    ap = mon.ap.copy()
    ap[10] = np.nan
    with pytest.raises(ValueError, match="pass AP contains NaN"):
        register(ref.forward.x, ref.ap, mon.forward.x, ap, span=SPAN)
    with pytest.raises(ValueError, match="same length"):
        register(ref.forward.x, ref.ap, mon.forward.x, mon.ap[:-1], span=SPAN)
    with pytest.raises(ValueError, match="reference positions"):
        register(ref.forward.x[::-1], ref.ap, mon.forward.x, mon.ap, span=SPAN)


# ------------------------------------------------- the simulation studies' pass path

PAIR = {
    "road": {"class": "A", "approach": 60.0, "exit": 15.0},
    "measurement": {"snr_db": 60.0},
    "damage": {"depth": 0.2},
}


def _pair(seed=3, **measurement):
    s = {**PAIR, "measurement": {**PAIR["measurement"], **measurement}}
    return sc.run_pair(s, seed=seed)


@pytest.fixture(scope="module")
def clean_pair():
    """The pair of PAIR at the default keys (no positioning error), pass by pass as
    the pairs with positioning errors run (the batched kernel of a default pair
    agrees with it to round-off, tests/test_batch.py)."""
    return sc.pair_by_passes(sc.resolve(PAIR), seed=3)


def test_default_keys_draw_nothing_and_register_nothing(clean_pair):
    s = sc.resolve(PAIR)
    assert s["measurement"]["chainage_error_sd"] == 0.0
    assert s["measurement"]["registration"] == "none"
    assert sc.chainage_errors(s, seed=np.random.SeedSequence(3)) is None
    assert clean_pair.chainage is None and clean_pair.registration is None
    same = _pair(chainage_error_sd=0.0, chainage_scale_sd=0.0, registration="none")
    assert np.array_equal(_pair().bdpd, same.bdpd)
    peak = np.max(np.abs(clean_pair.bdpd))
    assert np.max(np.abs(clean_pair.bdpd - same.bdpd)) <= 1e-9 * peak


def test_chainage_errors_and_their_registration_in_run_pair(clean_pair):
    clean = clean_pair
    raw = _pair(chainage_error_sd=3.0)
    reg = _pair(chainage_error_sd=3.0, registration="approach")
    (e_b, e_m), (k_b, k_m) = raw.chainage
    assert raw.chainage == reg.chainage and (k_b, k_m) == (0.0, 0.0)
    assert abs(e_m - e_b) > 1.0  # this seed's passes are metres apart
    # the road and noise streams are untouched: the truth is the same
    assert np.array_equal(raw.bdpd_true, clean.bdpd_true)
    peak = np.max(np.abs(clean.bdpd_true))
    # unregistered, the road's profile swamps the crack
    assert raw.outputs["bdpd_error"] > 5 * peak
    # registered: the relative shift to 0.1 mm, and the BDPD is the clean one moved
    # by the reference's own error along the span (the truth is 0 off the span)
    assert abs(reg.registration.shift - (e_m - e_b)) < 1e-4
    moved = np.interp(reg.x - e_b, reg.x, reg.bdpd_true, left=0.0, right=0.0)
    clean_error = clean.outputs["bdpd_error"]
    assert np.max(np.abs(reg.bdpd - moved)) < clean_error + 0.05 * peak


def test_scale_errors_need_approach_scale():
    res = _pair(
        chainage_error_sd=2.0, chainage_scale_sd=0.01, registration="approach_scale"
    )
    (e_b, e_m), (k_b, k_m) = res.chainage
    assert abs(k_m - k_b) > 1e-3
    assert abs(res.registration.scale - (1 + k_m) / (1 + k_b)) < 1e-5
    expected = e_m - e_b * (1 + k_m) / (1 + k_b)
    assert abs(res.registration.shift - expected) < 2.5e-4


@pytest.mark.parametrize(
    ("over", "message"),
    [
        ({"registration": "gnss"}, "measurement.registration"),
        ({"registration_max_shift": 0.0}, "measurement.registration_max_shift"),
        ({"registration_max_shift": -2.0}, "measurement.registration_max_shift"),
        ({"chainage_error_sd": -1.0}, "measurement.chainage_error_sd"),
        ({"chainage_scale_sd": 0.5}, "measurement.chainage_scale_sd"),
        (
            {"registration": "approach", "registration_max_shift": 25.0},
            "lengthen road.approach",
        ),
    ],
)
def test_bad_keys_are_refused_naming_them(over, message):
    s = {**PAIR, "measurement": {**PAIR["measurement"], **over}}
    with pytest.raises(ValueError, match=message):
        sc.resolve(s)


def test_registration_on_a_smooth_road_is_refused():
    with pytest.raises(ValueError, match="road.class smooth"):
        sc.resolve(
            {"road": {"class": "smooth"}, "measurement": {"registration": "approach"}}
        )


def test_an_ambiguous_registration_fails_the_pair():
    with pytest.raises(ValueError, match="registration is ambiguous"):
        _pair(
            seed=3,
            chainage_error_sd=40.0,
            registration="approach",
            registration_max_shift=2.0,
        )


# ------------------------------------------- campaigns: the manifest's alignment


@pytest.fixture(scope="module")
def example_campaign(tmp_path_factory):
    """The example campaign (examples/make_example_campaign.py: 500 Hz CSV in g with
    gravity, biases, own entry states, zero initial conditions) and its manifest."""
    import subprocess
    import sys
    from pathlib import Path

    import yaml

    out = tmp_path_factory.mktemp("example")
    script = Path(__file__).parents[1] / "examples" / "make_example_campaign.py"
    subprocess.run([sys.executable, str(script), str(out)], check=True)
    return out, yaml.safe_load((out / "manifest.yaml").read_text())


OFFSETS = (0.0, 3.0, -2.5, 4.0, -3.5, 2.0, 1.5, -4.5)
"""Added to each pass's declared bridge_start (the reference pass's kept)."""


def _campaign(out, raw, *, offsets=None, **alignment):
    import copy

    from bdpd import campaign

    d = copy.deepcopy(raw)
    for p, o in zip(d["passes"], offsets or [0.0] * len(d["passes"]), strict=True):
        p["bridge_start"] += o
    d["alignment"] = alignment or {"method": "none"}
    return campaign.analyse(campaign.manifest_from_dict(d, base=out))


def test_campaign_alignment_undoes_declared_offsets(example_campaign):
    out, raw = example_campaign
    declared = _campaign(out, raw)  # the example's bridge starts (to 1 mm) as is
    peak = np.max(np.abs(declared.bdpd[1]))
    assert peak > 2e-4  # the 20 % crack
    wrong = _campaign(out, raw, offsets=OFFSETS)
    assert np.max(np.abs(wrong.bdpd[1] - declared.bdpd[1])) > 5 * peak
    correct = _campaign(out, raw, method="approach")
    aligned = _campaign(out, raw, offsets=OFFSETS, method="approach")
    # an offset o in bridge_start is found as a shift of -o (relative to the
    # reference; to 0.5 mm: the road compared differs, as the cut is at the declared
    # positions) ...
    for r0, r, o in zip(
        correct.registrations, aligned.registrations, OFFSETS, strict=True
    ):
        assert abs(r0.shift) < 1.5e-3  # the example's own rounding and transients
        assert abs((r.shift - r0.shift) + o) < 5e-4
    # ... and the BDPD is that of the correctly declared passes
    assert np.max(np.abs(aligned.bdpd[1] - declared.bdpd[1])) < 0.05 * peak


def test_bdpd_campaign_writes_the_registration(example_campaign, tmp_path, capsys):
    import copy

    import xarray as xr
    import yaml

    from bdpd.cli import main

    out, raw = example_campaign
    d = copy.deepcopy(raw)
    for p, o in zip(d["passes"], OFFSETS, strict=True):
        p["bridge_start"] += o
        p["file"] = str(out / p["file"])
    d["alignment"] = {"method": "approach", "max_shift": 10.0, "scale": False}
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(d))
    nc = tmp_path / "campaign.nc"
    assert main(["campaign", str(tmp_path / "m.yaml"), "-o", str(nc)]) == 0
    capsys.readouterr()
    with xr.open_dataset(nc) as ds:
        assert ds["shift"].dims == ("pass",) and ds["scale"].dims == ("pass",)
        np.testing.assert_allclose(ds["shift"].values, -np.array(OFFSETS), atol=1.5e-3)
        np.testing.assert_array_equal(ds["scale"].values, 1.0)
        assert np.isnan(ds.registration_significance.values[0])  # the reference
        assert np.all(ds.registration_significance.values[1:] > 6)
        assert ds.declared_apparent_profile.dims == ("pass", "x_road")
    # a bad key: exit 2, one line naming it, nothing written
    d["alignment"]["max_shift"] = 0.0
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(d))
    bad = tmp_path / "bad.nc"
    assert main(["campaign", str(tmp_path / "m.yaml"), "-o", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "alignment.max_shift" in err and len(err.splitlines()) == 1
    assert not bad.exists()


@pytest.mark.parametrize(
    ("alignment", "message"),
    [
        ({"method": "gnss"}, "alignment.method must be one of none, approach"),
        ({"method": "approach", "max_shift": -1.0}, "alignment.max_shift must be > 0"),
        (
            {"method": "approach", "scale": "yes"},
            "alignment.scale must be true or false",
        ),
        ({"method": "approach", "skip_s": -0.1}, "alignment.skip_s must be >= 0"),
        ({"method": "approach", "shift": 2.0}, "unknown key alignment.shift"),
    ],
)
def test_bad_alignment_keys_are_refused_naming_them(
    example_campaign, alignment, message
):
    from bdpd import campaign

    out, raw = example_campaign
    with pytest.raises(ValueError, match=message):
        campaign.manifest_from_dict({**raw, "alignment": alignment}, base=out)
