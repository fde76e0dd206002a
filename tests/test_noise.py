"""Tests of bdpd.noise: white noise at a given SNR."""

import math

import numpy as np
import pytest

from bdpd import noise


def realised_snr_db(clean, noisy):
    return 10 * np.log10(np.mean(clean**2) / np.mean((noisy - clean) ** 2))


@pytest.fixture(scope="module")
def long_signal():
    t = np.arange(1_000_000) * 1e-3
    return (
        0.3 * np.sin(2 * np.pi * 1.7 * t) + 0.05 * np.sin(2 * np.pi * 23.0 * t) + 0.01
    )


@pytest.mark.parametrize("snr", [60.0, 20.0, 0.0, -6.0])
def test_realised_snr(long_signal, snr):
    # 1e6 samples: the noise power estimate scatters by sqrt(2/N) = 0.14 %, 0.006 dB.
    noisy = noise.add_noise(long_signal, snr_db=snr, seed=1)
    assert abs(realised_snr_db(long_signal, noisy) - snr) < 0.1
    # white and zero mean
    e = noisy - long_signal
    assert abs(e.mean()) < 5 * e.std() / 1e3
    r1 = np.corrcoef(e[:-1], e[1:])[0, 1]
    assert abs(r1) < 5e-3


def test_noise_std_formula():
    x = np.array([3.0, -4.0, 0.0, 0.0])  # rms = 2.5
    assert noise.noise_std(x, snr_db=20.0) == pytest.approx(0.25)
    assert noise.noise_std(x, snr_db=60.0) == pytest.approx(2.5e-3)
    assert noise.noise_std(x, snr_db=None) == 0.0


def test_no_noise_returns_copy():
    x = np.linspace(-1.0, 1.0, 11)
    for snr in (None, math.inf, float("inf"), np.inf):
        y = noise.add_noise(x, snr_db=snr, seed=0)
        assert np.array_equal(y, x) and y is not x
        y[0] = 99.0
        assert x[0] == -1.0
    d = {"a": x, "b": 2 * x}
    out = noise.add_channel_noise(d, snr_db=None, seed=0)
    assert out.keys() == d.keys() and np.array_equal(out["b"], 2 * x)
    assert out["a"] is not x
    assert np.array_equal(
        noise.add_channel_noise(np.vstack([x, x]), snr_db=None, seed=0)[1], x
    )
    assert np.array_equal(
        noise.add_noise(np.zeros(5), snr_db=10.0, seed=0), np.zeros(5)
    )


def test_deterministic():
    x = np.sin(np.arange(1000.0))
    a = noise.add_noise(x, snr_db=30, seed=4)
    assert np.array_equal(a, noise.add_noise(x, snr_db=30, seed=4))
    assert not np.array_equal(a, noise.add_noise(x, snr_db=30, seed=5))
    ss = np.random.SeedSequence(8)
    c1 = noise.add_channel_noise({"a": x, "b": x}, snr_db=30, seed=ss)
    c2 = noise.add_channel_noise({"a": x, "b": x}, snr_db=30, seed=ss)
    assert all(np.array_equal(c1[k], c2[k]) for k in c1)
    m1 = noise.add_channel_noise(np.vstack([x, x]), snr_db=30, seed=8)
    assert np.array_equal(m1[0], c1["a"]) and np.array_equal(m1[1], c1["b"])


def test_channels_independent_and_each_at_its_snr():
    n = 200_000
    t = np.arange(n) * 1e-3
    body = np.sin(2 * np.pi * 0.7 * t)
    axle = 20.0 * np.sin(2 * np.pi * 8.8 * t)
    out = noise.add_channel_noise(
        {"body": body, "axle": axle, "copy": body}, snr_db=40, seed=3
    )
    e = {k: out[k] - s for k, s in (("body", body), ("axle", axle), ("copy", body))}
    # each channel at its own SNR (sigma_n from its own rms)
    for k, s in (("body", body), ("axle", axle)):
        assert abs(realised_snr_db(s, out[k]) - 40) < 0.1
    # independent: correlation of the noises ~ 0 (SE 1/sqrt(n) = 0.0022)
    for a, b in (("body", "axle"), ("body", "copy"), ("axle", "copy")):
        r = np.corrcoef(e[a], e[b])[0, 1]
        assert abs(r) < 0.01, (a, b, r)
    arr = noise.add_channel_noise(np.vstack([body, body]), snr_db=40, seed=3)
    assert abs(np.corrcoef(arr[0] - body, arr[1] - body)[0, 1]) < 0.01


def test_dict_channels_may_differ_in_length():
    out = noise.add_channel_noise(
        {"a": np.ones(10), "b": np.ones(3)}, snr_db=10, seed=0
    )
    assert out["a"].shape == (10,) and out["b"].shape == (3,)


@pytest.mark.parametrize(
    "snr", ["60", "60 dB", True, False, float("nan"), -math.inf, [60]]
)
def test_bad_snr(snr):
    with pytest.raises(ValueError, match="snr_db"):
        noise.add_noise(np.ones(4), snr_db=snr, seed=0)
    with pytest.raises(ValueError, match="snr_db"):
        noise.add_channel_noise({"a": np.ones(4)}, snr_db=snr, seed=0)


def test_bad_signal_and_seed():
    with pytest.raises(ValueError, match="signal"):
        noise.add_noise(np.array([1.0, np.nan]), snr_db=60, seed=0)
    with pytest.raises(ValueError, match="add_channel_noise"):
        noise.add_noise(np.ones((2, 3)), snr_db=60, seed=0)
    with pytest.raises(ValueError, match="signals"):
        noise.add_channel_noise(np.ones(3), snr_db=60, seed=0)
    with pytest.raises(ValueError, match=r"signals\['b'\]"):
        noise.add_channel_noise(
            {"a": np.ones(3), "b": [1.0, np.inf]}, snr_db=60, seed=0
        )
    for seed in (None, 1.0, "1", -1):
        with pytest.raises(ValueError, match="seed"):
            noise.add_noise(np.ones(3), snr_db=60, seed=seed)
        with pytest.raises(ValueError, match="seed"):
            noise.add_channel_noise({"a": np.ones(3)}, snr_db=60, seed=seed)
