"""The Snakemake workflow run for real on config/smoke.yaml (small, ~30 s per run)."""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

REPO = Path(__file__).resolve().parents[1]
SMOKE = REPO / "config" / "smoke.yaml"
STUDIES = ("smoke_cartesian", "smoke_monte_carlo", "smoke_sobol", "smoke_detection")


def snakemake(workdir, *args, timeout=600, check=True):
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(REPO / "Snakefile"),
        "--directory",
        str(workdir),
        *args,
    ]
    res = subprocess.run(
        cmd, capture_output=True, text=True, timeout=timeout, cwd=workdir
    )
    if check and res.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed:\n{res.stderr[-4000:]}"
        )
    return res


def samples(workdir, study):
    with xr.open_dataset(Path(workdir) / "results" / study / "samples.nc") as ds:
        return ds.load()


def assert_same_samples(a, b):
    for study in STUDIES:
        x, y = samples(a, study), samples(b, study)
        assert set(x.data_vars) == set(y.data_vars)
        for v in x.data_vars:
            np.testing.assert_array_equal(
                x[v].values, y[v].values, err_msg=f"{study}: {v}"
            )


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("smoke_j2")
    snakemake(wd, "-j2", "all", "--configfile", str(SMOKE))
    return wd


def test_smoke_run_builds_every_output(smoke_run):
    for study in STUDIES:
        d = smoke_run / "results" / study
        assert (d / "samples.nc").is_file() and (d / "design.nc").is_file()
        figure = "roc.png" if study == "smoke_detection" else "scatter.png"
        assert (d / "figures" / figure).stat().st_size > 0
    s = samples(smoke_run, "smoke_cartesian")
    assert s.sizes["sample"] == 8 and s.sizes["x"] == 401
    assert int(s.failed.sum()) == 0
    with xr.open_dataset(smoke_run / "results" / "smoke_sobol" / "sobol.nc") as ds:
        assert {"S1", "S1_conf", "ST", "ST_conf"} <= set(ds.data_vars)
    with xr.open_dataset(
        smoke_run / "results" / "smoke_detection" / "detection.nc"
    ) as ds:
        assert ds.pod.dims == ("index", "passes", "depth")
        assert {
            "roc",
            "threshold",
            "false_alarm_rate",
            "min_detectable_depth",
            "pod_low",
        } <= set(ds.data_vars)
    log = (smoke_run / "logs" / "smoke_sobol" / "evaluate_0000.log").read_text()
    assert "8/8 rows done" in log and "rows/s" in log


def test_results_independent_of_jobs_and_chunking(smoke_run, tmp_path):
    j1 = tmp_path / "j1"
    j1.mkdir()
    snakemake(j1, "-j1", "all", "--configfile", str(SMOKE))
    assert_same_samples(smoke_run, j1)
    chunk5 = tmp_path / "chunk5"
    chunk5.mkdir()
    snakemake(
        chunk5, "-j2", "all", "--configfile", str(SMOKE), "--config", "chunk_size=5"
    )
    assert len(list((chunk5 / "results" / "smoke_sobol" / "chunks").glob("*.nc"))) == 7
    assert_same_samples(smoke_run, chunk5)


def test_interrupted_run_resumes_to_the_same_results(smoke_run, tmp_path):
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(REPO / "Snakefile"),
        "--directory",
        str(tmp_path),
        "-j2",
        "all",
        "--configfile",
        str(SMOKE),
    ]
    proc = subprocess.Popen(
        cmd,
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    chunks = tmp_path / "results" / "smoke_sobol" / "chunks"
    deadline = time.time() + 120
    while time.time() < deadline and not (
        chunks.exists() and list(chunks.glob("*.nc"))
    ):
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (tmp_path / "results" / "smoke_sobol" / "samples.nc").exists(), (
        "killed too late"
    )
    # nothing truncated under a final name: every .nc there opens
    for path in (tmp_path / "results").rglob("*.nc"):
        xr.open_dataset(path).close()
    shutil.rmtree(tmp_path / ".snakemake" / "locks", ignore_errors=True)
    snakemake(tmp_path, "-j2", "all", "--configfile", str(SMOKE))
    assert_same_samples(smoke_run, tmp_path)


def test_report_builds(smoke_run):
    snakemake(smoke_run, "--report", "results/report.html", "--configfile", str(SMOKE))
    html = (smoke_run / "results" / "report.html").read_text(errors="replace")
    assert "smoke_sobol" in html and "Sobol" in html


def test_config_change_reruns_only_that_study(smoke_run, tmp_path):
    cfg = yaml.safe_load(SMOKE.read_text())
    cfg["studies"]["smoke_monte_carlo"]["samples"] = 7
    path = tmp_path / "changed.yaml"
    path.write_text(yaml.safe_dump(cfg))
    out = snakemake(smoke_run, "-n", "all", "--configfile", str(path)).stdout
    assert "study=smoke_monte_carlo" in out
    assert "study=smoke_sobol" not in out and "study=smoke_cartesian" not in out
    nothing = snakemake(smoke_run, "-n", "all", "--configfile", str(SMOKE)).stdout
    assert "Nothing to be done" in nothing


def test_lint_and_default_dry_run():
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", "--lint"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    res = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "all"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr[-3000:]
    assert "model evaluations" in res.stderr


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda c: c.update(colour="red"), "colour"),
        (lambda c: c.update(chunk_size="many"), "chunk_size|many"),
        (
            lambda c: c["studies"]["smoke_sobol"].update(n_base=12),
            "n_base must be a power of 2",
        ),
        (
            lambda c: c["studies"]["smoke_sobol"]["factors"].update(
                {"damage.size": {"dist": "uniform", "low": 0, "high": 1}}
            ),
            "damage.size",
        ),
        (
            lambda c: c["studies"]["smoke_monte_carlo"]["factors"].update(
                {"damage.depth": {"dist": "uniform", "low": 0}}
            ),
            "missing high",
        ),
        (lambda c: c["studies"].update(empty={}), "empty"),
    ],
)
def test_bad_config_stops_before_any_job(tmp_path, change, match):
    cfg = yaml.safe_load(SMOKE.read_text())
    change(cfg)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg))
    res = snakemake(tmp_path, "-j1", "all", "--configfile", str(path), check=False)
    assert res.returncode != 0
    assert __import__("re").search(match, res.stderr), res.stderr[-2000:]
    assert not (tmp_path / "results").exists()
