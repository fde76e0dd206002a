"""Tests of bdpd.road: ISO 8608 profiles, sampled profiles and carpets."""

import json

import numpy as np
import pytest
from scipy import integrate, signal, special

from bdpd import road

FS = 20.0  # samples per metre for the default 0.05 m spacing
BAND_EDGES = np.geomspace(0.05, 3.0, 15)  # log bands away from the 0.01-4 cycle/m edges


def band_ratios(f, measured, expected, edges=BAND_EDGES):
    """Ratio measured/expected of the band-averaged PSDs in the bands ``edges``."""
    out = []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        m = (f >= lo) & (f < hi)
        out.append(measured[m].mean() / expected[m].mean())
    return np.array(out)


def band_variance(gd_n0=16e-6, n_min=0.01, n_max=4.0):
    """integral_{n_min}^{n_max} G_d(n0) (n/n0)^-2 dn, by hand [m^2]."""
    return gd_n0 * 0.1**2 * (1.0 / n_min - 1.0 / n_max)


# --------------------------------------------------------------------------------------
# 1-D ISO 8608 profiles
# --------------------------------------------------------------------------------------


def test_iso_class_table_and_psd_formula():
    assert road.ISO_CLASSES["A"] == 16e-6
    assert road.ISO_CLASSES["H"] == 262144e-6
    assert list(road.ISO_CLASSES) == list("ABCDEFGH")
    for a, b in zip("ABCDEFG", "BCDEFGH", strict=True):
        assert road.ISO_CLASSES[b] == pytest.approx(4 * road.ISO_CLASSES[a])
    assert road.iso8608_psd(0.1) == pytest.approx(16e-6)
    assert road.iso8608_psd(0.2, road_class="C") == pytest.approx(256e-6 / 4)
    assert road.iso8608_psd(1.0, waviness=3.0) == pytest.approx(16e-6 * 1e-3)
    assert road.iso8608_psd(0.1, gd_n0=5e-6) == pytest.approx(5e-6)


@pytest.mark.parametrize("road_class", ["A", "C"])
def test_profile_psd_matches_iso8608(road_class):
    # Welch with fs = 1/spacing is one-sided, in m^2/(cycle/m): it must equal G_d(n).
    # 100 seeds x 1 km: the band averages scatter by ~2 % (measured max |error|
    # 4.4 % for both classes); a 10 % bound catches any unit or factor-2 error.
    psd = 0
    for s in range(100):
        p = road.iso8608_profile(0.0, 1000.0, road_class=road_class, seed=s)
        f, pxx = signal.welch(p.z, fs=FS, nperseg=4096)
        psd = psd + pxx / 100
    ratios = band_ratios(f[1:], psd[1:], road.iso8608_psd(f[1:], road_class=road_class))
    assert np.all(np.abs(ratios - 1) < 0.10), ratios


def test_psd_level_at_n0_and_rms_are_in_cycles_per_metre():
    # If n were handled as rad/m (cos(n x) instead of cos(2 pi n x)) the spectrum would
    # be shifted by 2 pi in frequency: the level at 0.1 cycle/m would be off by
    # a factor ~(2 pi)^-1 and the rms of the band would change.
    psd = 0
    for s in range(100):
        p = road.iso8608_profile(0.0, 1000.0, seed=s)
        f, pxx = signal.welch(p.z, fs=FS, nperseg=4096)
        psd = psd + pxx / 100
    near = (f > 0.09) & (f < 0.11)
    level = np.mean(psd[near] * (f[near] / 0.1) ** 2)  # G_d(n0) estimate
    assert level == pytest.approx(16e-6, rel=0.10)
    # Class A, 0.01-4 cycle/m: sqrt(16e-6 * 0.01 * (100 - 0.25)) = 3.995 mm.
    ms = [np.mean(road.iso8608_profile(-100, 10, seed=s).z ** 2) for s in range(200)]
    assert np.sqrt(np.mean(ms)) == pytest.approx(3.995e-3, rel=0.05)


@pytest.mark.parametrize(
    ("kwargs", "variance"),
    [
        ({}, band_variance()),
        (
            {"road_class": "C", "n_min": 0.05, "n_max": 2.0},
            band_variance(256e-6, 0.05, 2.0),
        ),
        ({"gd_n0": 40e-6}, band_variance(40e-6)),
    ],
)
def test_profile_rms_matches_band_integral(kwargs, variance):
    # Mean square averaged over 200 seeds (110 m each): Monte-Carlo error ~1.3 % in
    # rms (measured +2.2 % for class A); the bound is 5 %.
    ms = [
        np.mean(road.iso8608_profile(-100, 10, seed=s, **kwargs).z ** 2)
        for s in range(200)
    ]
    assert np.sqrt(np.mean(ms)) == pytest.approx(np.sqrt(variance), rel=0.05)


def test_profile_has_no_energy_outside_band():
    p = road.iso8608_profile(0.0, 500.0, n_min=0.1, n_max=1.0, seed=3)
    spec = np.abs(np.fft.rfft(p.z * np.hanning(p.z.size))) ** 2
    f = np.fft.rfftfreq(p.z.size, d=p.x[1] - p.x[0])
    inside = spec[(f > 0.1) & (f < 1.0)].mean()
    assert spec[f > 1.5].mean() < 1e-6 * inside
    assert spec[(f > 0) & (f < 0.05)].mean() < 1e-2 * inside


def test_profile_grid_and_no_repetition():
    p = road.iso8608_profile(-100.0, 10.0, seed=1)
    assert p.x[0] == -100.0 and p.x[-1] == 10.0
    assert np.allclose(np.diff(p.x), 0.05)
    q = road.iso8608_profile(0.0, 10.03, spacing=0.05, seed=1)
    assert np.diff(q.x).max() <= 0.05 + 1e-12
    # The FFT period is at least twice the covered length and dn <= n_min / 4.
    syn = road._Synthesis(
        -100.0, 10.0, n_min=0.01, n_max=4.0, spacing=0.05, g0=16e-6, w=2.0
    )
    assert syn.m * 0.05 >= 2 * 110.0
    assert syn.freqs[1] <= 0.01 / 4
    # only bins inside [n_min, n_max] are used, and they carry the band variance
    n_used = syn.freqs[syn.band]
    assert n_used.min() >= 0.01 and n_used.max() <= 4.0
    assert np.sum(syn.amplitude**2 / 2) == pytest.approx(band_variance(), rel=1e-12)
    # Over 300 m no shift of 50..250 m reproduces the profile (a repeating profile
    # would give correlation 1 at its period).
    p = road.iso8608_profile(0.0, 300.0, n_min=0.05, seed=2)
    z = p.z - p.z.mean()
    for lag in range(1000, 5001, 20):
        r = np.corrcoef(z[:-lag], z[lag:])[0, 1]
        assert r < 0.9


def test_profile_deterministic_and_seed_dependent():
    a = road.iso8608_profile(-100, 10, seed=42)
    b = road.iso8608_profile(-100, 10, seed=42)
    c = road.iso8608_profile(-100, 10, seed=43)
    assert np.array_equal(a.z, b.z)
    assert not np.allclose(a.z, c.z)
    ss = np.random.SeedSequence(7)
    assert np.array_equal(
        road.iso8608_profile(0, 5, seed=ss).z, road.iso8608_profile(0, 5, seed=ss).z
    )
    g1, g2 = np.random.default_rng(9), np.random.default_rng(9)
    assert np.array_equal(
        road.iso8608_profile(0, 5, seed=g1).z, road.iso8608_profile(0, 5, seed=g2).z
    )


def test_gd_n0_override_equals_class():
    a = road.iso8608_profile(0, 50, road_class="A", gd_n0=256e-6, seed=5)
    c = road.iso8608_profile(0, 50, road_class="C", seed=5)
    a1 = road.iso8608_profile(0, 50, road_class="A", seed=5)
    assert np.allclose(a.z, c.z, rtol=1e-12, atol=0)
    assert np.allclose(a.z, 4.0 * a1.z, rtol=1e-12, atol=0)
    assert np.array_equal(road.iso8608_profile(0, 50, road_class="c", seed=5).z, c.z)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"road_class": "Z"}, "A, B, C, D, E, F, G, H"),
        ({"road_class": 1}, "road_class"),
        ({"gd_n0": -1e-6}, "gd_n0"),
        ({"gd_n0": float("nan")}, "gd_n0"),
        ({"waviness": 0.0}, "waviness"),
        ({"n_min": 0.0}, "n_min"),
        ({"n_min": 1.0, "n_max": 0.5}, "n_max"),
        ({"n_max": float("inf")}, "n_max"),
        ({"spacing": 0.2}, "spacing"),
        ({"spacing": -0.05}, "spacing"),
        ({"seed": None}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"seed": "1"}, "seed"),
        ({"seed": True}, "seed"),
        ({"seed": -3}, "seed"),
    ],
)
def test_profile_bad_input(kwargs, match):
    args = {"seed": 0} | kwargs
    with pytest.raises(ValueError, match=match):
        road.iso8608_profile(0.0, 10.0, **args)


def test_profile_bad_range():
    with pytest.raises(ValueError, match="x_end"):
        road.iso8608_profile(10.0, 0.0, seed=0)
    with pytest.raises(ValueError, match="x_start"):
        road.iso8608_profile(float("nan"), 0.0, seed=0)
    with pytest.raises(ValueError, match="n "):
        road.iso8608_psd([0.0, 1.0])


# --------------------------------------------------------------------------------------
# Smooth and sampled profiles
# --------------------------------------------------------------------------------------


def test_smooth_and_sampled_profiles():
    assert isinstance(road.SmoothProfile(), road.RoadProfile)
    assert np.array_equal(road.SmoothProfile().elevation(np.array([-5.0, 3.0])), [0, 0])
    p = road.SampledProfile([0.0, 1.0, 3.0], [0.0, 1.0, -1.0])
    assert isinstance(p, road.RoadProfile)
    assert np.allclose(p.elevation(np.array([0.5, 2.0, 3.0])), [0.5, 0.0, -1.0])
    assert p.elevation(np.array([[0.0, 1.0]])).shape == (1, 2)
    with pytest.raises(ValueError):
        p.x[0] = 5.0  # read-only


@pytest.mark.parametrize(
    ("x", "z", "match"),
    [
        ([0.0], [0.0], "at least two"),
        ([0.0, 0.0, 1.0], [0, 0, 0], "strictly increasing"),
        ([1.0, 0.0], [0, 0], "strictly increasing"),
        ([0.0, np.nan], [0, 0], "NaN"),
        ([0.0, 1.0], [0, np.inf], "NaN or inf"),
        ([0.0, 1.0], [0, 0, 0], "same length"),
    ],
)
def test_sampled_profile_bad_input(x, z, match):
    with pytest.raises(ValueError, match=match):
        road.SampledProfile(x, z)


def test_sampled_profile_refuses_outside_range():
    p = road.SampledProfile([-100.0, 10.0], [0.0, 0.0])
    with pytest.raises(ValueError, match=r"\[-100, 10\]"):
        p.elevation(np.array([0.0, 10.5]))
    with pytest.raises(ValueError, match="NaN"):
        p.elevation(np.array([np.nan]))
    with pytest.raises(ValueError, match="NaN"):
        road.SmoothProfile().elevation(np.array([np.inf]))


# --------------------------------------------------------------------------------------
# Coherence models and carpets
# --------------------------------------------------------------------------------------


def test_cebon_coherence_values():
    rho = road.cebon_isotropic_coherence
    assert rho(1.0, 0.0) == 1.0
    z = 1.0
    assert rho(z / (2 * np.pi), 1.0) == pytest.approx(z * special.kv(1, z))
    assert rho(1.0 / (2 * np.pi), 1.0) == pytest.approx(0.601907, rel=1e-5)  # K1(1)
    assert np.all(np.diff(rho(np.linspace(0.01, 4, 50), 0.3)) < 0)  # decreasing in n


def test_isotropic_coherence_matches_integral_of_2d_psd():
    # gamma(n, b) = int S(sqrt(n^2+m^2)) cos(2 pi m b) dm / int S dm, S ~ k^-(w+1).
    for w in (2.0, 3.0, 1.5):
        for n, b in ((0.1, 0.3), (1.0, 0.2), (0.5, 1.0)):

            def s2d(m, n=n, w=w):
                return (n * n + m * m) ** (-(w + 1) / 2)

            num = integrate.quad(s2d, 0, np.inf, weight="cos", wvar=2 * np.pi * b)[0]
            den = integrate.quad(s2d, 0, np.inf)[0]
            got = road.isotropic_coherence(n, b, waviness=w)
            assert got == pytest.approx(num / den, rel=1e-6, abs=1e-9)


def test_registry_and_simple_models():
    assert set(road.COHERENCE_MODELS) >= {"cebon_isotropic", "fully_correlated"}
    assert road.COHERENCE_MODELS["cebon_isotropic"] is road.cebon_isotropic_coherence
    assert np.array_equal(
        road.uncorrelated_coherence(1.0, np.array([0.0, 0.1])), [1, 0]
    )
    c = road.iso8608_carpet(0, 20, lane_width=1.0, coherence="fully_correlated", seed=1)
    assert np.abs(c.z - c.z[0]).max() < 1e-4 * c.z.std()
    c = road.iso8608_carpet(
        0,
        200,
        lane_width=1.0,
        n_tracks=3,
        n_min=0.2,
        coherence=road.uncorrelated_coherence,
        seed=1,
    )
    # ~1500 degrees of freedom: sample correlation of independent tracks ~ +-0.03
    assert abs(np.corrcoef(c.z[0], c.z[1])[0, 1]) < 0.15


@pytest.fixture(scope="module")
def narrow_carpets():
    """24 carpets, 1 km x 1 m, tracks every 0.1 m (class A)."""
    return [
        road.iso8608_carpet(0.0, 1000.0, lane_width=1.0, n_tracks=11, seed=s)
        for s in range(24)
    ]


def test_carpet_tracks_have_iso_psd(narrow_carpets):
    # Gaussian amplitudes, so a single track scatters more than a random-phase
    # profile. Bands a factor 1.8 wide: the standard error of a band average over 24
    # seeds is <= 3.5 % (from 40 other seeds), so 15 % per track is > 4 sigma; the
    # average over the 11 tracks must be within 10 %. Measured max band errors:
    # 3.2 %, 2.1 %, 1.5 % for tracks 0, 5, 10 and 1.6 % for the track average.
    edges = np.geomspace(0.05, 3.0, 8)
    psd = 0
    for c in narrow_carpets:
        f, pxx = signal.welch(c.z, fs=FS, nperseg=2048, axis=-1)
        psd = psd + pxx / len(narrow_carpets)
    expected = road.iso8608_psd(f[1:])
    for track in (0, 5, 10):
        ratios = band_ratios(f[1:], psd[track, 1:], expected, edges)
        assert np.all(np.abs(ratios - 1) < 0.15), (track, ratios)
    ratios = band_ratios(f[1:], psd[:, 1:].mean(0), expected, edges)
    assert np.all(np.abs(ratios - 1) < 0.10), ratios


@pytest.mark.parametrize("lag", [1, 3, 10])  # 0.1, 0.3 and 1.0 m apart
def test_carpet_coherence_matches_cebon(narrow_carpets, lag):
    # Coherency estimate Re(sum G_xy) / sqrt(sum G_xx sum G_yy), summed over seeds,
    # all track pairs at this separation and the bins of each log band.
    # Tolerance 0.05 absolute: the statistical error of the estimate is about
    # (1 - gamma^2) / sqrt(K) with K ~ 1e3 independent segment-bins per band (<= 0.03)
    # and the Hann-window smoothing of a coherence that varies slowly with n adds
    # < 0.01. Measured max errors (24 seeds): 0.007, 0.010, 0.023 at 0.1, 0.3, 1 m.
    gxy = gxx = gyy = 0
    for c in narrow_carpets:
        for i in range(c.y.size - lag):
            f, g = signal.csd(c.z[i], c.z[i + lag], fs=FS, nperseg=2048)
            _, px = signal.welch(c.z[i], fs=FS, nperseg=2048)
            _, py = signal.welch(c.z[i + lag], fs=FS, nperseg=2048)
            gxy, gxx, gyy = gxy + g, gxx + px, gyy + py
    b = narrow_carpets[0].y[lag] - narrow_carpets[0].y[0]
    assert b == pytest.approx(0.1 * lag)
    for lo, hi in zip(BAND_EDGES[:-1], BAND_EDGES[1:], strict=True):
        m = (f >= lo) & (f < hi)
        est = np.real(gxy[m].sum()) / np.sqrt(gxx[m].sum() * gyy[m].sum())
        model = road.cebon_isotropic_coherence(f[m], b).mean()
        assert abs(est - model) < 0.05, (lo, hi, est, model)
        # the cross-spectrum is real (no phase between parallel tracks)
        assert abs(np.imag(gxy[m].sum())) / np.sqrt(gxx[m].sum() * gyy[m].sum()) < 0.05
    # magnitude-squared coherence from scipy.signal.coherence agrees with gamma^2
    f, msc = signal.coherence(narrow_carpets[0].z[0], narrow_carpets[0].z[lag], fs=FS)
    m = (f > 0.2) & (f < 0.4)
    assert np.mean(msc[m]) == pytest.approx(
        np.mean(road.cebon_isotropic_coherence(f[m], b) ** 2), abs=0.1
    )


def test_tracks_a_few_decimetres_apart_differ_by_about_a_millimetre():
    # Default carpet (class A, 3.6 m lane, 73 tracks, 110 m). Theory:
    # sqrt(2 int G_d (1 - gamma(n, 0.3)) dn) = 0.914 mm; measured mean over 10 seeds
    # 0.92 mm (single seeds 0.84-0.98 mm); 0.2 m apart: 0.73 mm, 0.5 m: 1.19 mm.
    theory = np.sqrt(
        integrate.quad(
            lambda n: (
                2 * road.iso8608_psd(n) * (1 - road.cebon_isotropic_coherence(n, 0.3))
            ),
            0.01,
            4.0,
            limit=200,
        )[0]
    )
    assert theory == pytest.approx(0.914e-3, rel=0.01)
    ms = []
    for s in range(10):
        c = road.iso8608_carpet(-100.0, 10.0, seed=s)
        d = c.track(1.0).z - c.track(1.3).z
        rms = np.sqrt(np.mean(d**2))
        assert 2e-4 < rms < 5e-3
        ms.append(rms**2)
    assert np.sqrt(np.mean(ms)) == pytest.approx(theory, rel=0.15)


def test_carpet_interpolation_and_grid():
    c = road.iso8608_carpet(-10.0, 10.0, seed=4)
    assert c.y.size == 73 and c.y[0] == 0.0 and c.y[-1] == 3.6
    assert c.z.shape == (73, c.x.size)
    j = 20
    assert np.array_equal(c.track(c.y[j]).z, c.z[j])
    mid = 0.5 * (c.y[j] + c.y[j + 1])
    assert np.allclose(c.track(mid).z, 0.5 * (c.z[j] + c.z[j + 1]))
    assert np.array_equal(c.track(3.6).z, c.z[-1])
    assert np.array_equal(c.track(0.0).z, c.z[0])
    assert isinstance(c.track(1.0), road.SampledProfile)


def test_carpet_deterministic():
    a = road.iso8608_carpet(0, 20, lane_width=1.0, seed=11)
    b = road.iso8608_carpet(0, 20, lane_width=1.0, seed=11)
    c = road.iso8608_carpet(0, 20, lane_width=1.0, seed=12)
    assert np.array_equal(a.z, b.z)
    assert not np.allclose(a.z, c.z)


def test_carpet_of_the_paper_case():
    # the carpet a paper-case crossing draws (100 m approach, 10 m bridge; its build
    # time is in benchmarks/bench_road.py)
    c = road.iso8608_carpet(-100.0, 10.0, seed=0)
    assert c.y.size == 73 and c.z.shape == (73, c.x.size)
    assert c.x[0] <= -100.0 and c.x[-1] >= 10.0
    assert np.all(np.isfinite(c.z)) and np.all(c.z.std(axis=1) > 0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"lane_width": 0.0}, "lane_width"),
        ({"lane_width": -3.6}, "lane_width"),
        ({"lane_width": float("nan")}, "lane_width"),
        ({"n_tracks": 1}, "n_tracks"),
        ({"n_tracks": 2.5}, "n_tracks"),
        ({"coherence": "anisotropic"}, "cebon_isotropic"),
        ({"coherence": lambda n, b: np.full(np.broadcast(n, b).shape, 0.5)}, "gamma"),
        ({"coherence": lambda n, b: np.where(b > 0, -0.9, 1.0)}, "semi-definite"),
        ({"coherence": lambda n, b: np.where(b > 0, np.nan, 1.0)}, "NaN"),
        ({"road_class": "I"}, "A-H"),
    ],
)
def test_carpet_bad_input(kwargs, match):
    args = {"seed": 0, "lane_width": 1.0, "n_tracks": 3} | kwargs
    with pytest.raises(ValueError, match=match):
        road.iso8608_carpet(0.0, 10.0, **args)


def test_carpet_track_outside_lane():
    c = road.iso8608_carpet(0.0, 10.0, lane_width=3.6, n_tracks=5, seed=0)
    for y in (-0.01, 3.61):
        with pytest.raises(ValueError, match=r"lane \[0, 3.6\]"):
            c.track(y)
    with pytest.raises(ValueError, match="y"):
        c.track(float("nan"))
    with pytest.raises(ValueError, match="y"):
        c.track("1.0")


def test_carpet_track_elevations_equal_each_track_bit_for_bit():
    c = road.iso8608_carpet(-20.0, 10.0, lane_width=3.6, n_tracks=7, seed=2)
    ys = [0.0, 0.6, 1.234, 3.6, 2.9999]  # on grid tracks, between, at the edges
    x = np.linspace(-19.5, 10.0, 777)
    z = c.track_elevations(ys, x)
    assert z.shape == (5, 777)
    for y, zk in zip(ys, z, strict=True):
        assert np.array_equal(zk, c.track(y).elevation(x))
    for y in (-0.01, 3.61):  # the errors of track and elevation
        with pytest.raises(ValueError, match=r"lane \[0, 3.6\]"):
            c.track_elevations([1.0, y], x)
    with pytest.raises(ValueError, match="y"):
        c.track_elevations([float("nan")], x)
    with pytest.raises(ValueError, match="profile range"):
        c.track_elevations([1.0], np.array([-21.0, 0.0]))
    with pytest.raises(ValueError, match="x"):
        c.track_elevations([1.0], np.array([0.0, np.inf]))


def test_carpet_constructor_checks():
    with pytest.raises(ValueError, match="shape"):
        road.Carpet([0.0, 1.0], [0.0, 1.0, 2.0], np.zeros((2, 2)))
    with pytest.raises(ValueError, match="carpet y"):
        road.Carpet([0.0, 1.0], [1.0, 0.0], np.zeros((2, 2)))


def test_describe_is_json_provenance():
    p = road.iso8608_profile(-100.0, 10.0, road_class="c", seed=3)
    d = json.loads(json.dumps(p.describe()))
    assert d["kind"] == "iso8608" and d["road_class"] == "C" and d["seed"] == 3
    assert d["gd_n0"] == 256e-6 and d["x_start"] == -100.0 and d["samples"] == 2201
    assert (
        road.iso8608_profile(0, 5, gd_n0=3e-5, seed=1).describe()["road_class"] is None
    )
    c = road.iso8608_carpet(0.0, 10.0, lane_width=1.0, seed=np.random.SeedSequence(5))
    t = json.loads(json.dumps(c.track(0.33).describe()))
    assert t["kind"] == "carpet_track" and t["y"] == 0.33
    assert t["carpet"]["coherence"] == "cebon_isotropic"
    assert t["carpet"]["seed"] == {"entropy": 5, "spawn_key": []}
    assert road.SmoothProfile().describe() == {"kind": "smooth"}
    assert road.SampledProfile([0, 1], [0, 0]).describe()["kind"] == "sampled"
    with pytest.raises(ValueError, match="info"):
        road.SampledProfile([0, 1], [0, 0], info={"bad": object()})
