"""The Snakemake workflow run for real.

One shared run (``workflow_run``, tests/conftest.py: the four ``smoke_*`` studies of
config/smoke.yaml, one per design type, or the whole smoke run when the session has
it) and a few small runs of the workflow-test config (``workflow_test_config``),
compared with it bit for bit. The whole smoke config, and its report, run in .ci/run.
"""

import os
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr
from conftest import (
    REPO,
    STUDIES,
    copy_run,
    samples_targets,
    smoke_config,
    snakemake,
    workflow_test_config,
    write_config,
)


def samples(workdir, study):
    with xr.open_dataset(workdir / "results" / study / "samples.nc") as ds:
        return ds.load()


def assert_same_samples(a, b, studies=STUDIES):
    for study in studies:
        x, y = samples(a, study), samples(b, study)
        assert set(x.data_vars) == set(y.data_vars)
        for v in x.data_vars:
            np.testing.assert_array_equal(
                x[v].values, y[v].values, err_msg=f"{study}: {v}"
            )


def test_run_builds_every_output(workflow_run):
    for study in STUDIES:
        d = workflow_run / "results" / study
        assert (d / "samples.nc").is_file() and (d / "design.nc").is_file()
        figure = "roc.png" if study == "smoke_detection" else "scatter.png"
        assert (d / "figures" / figure).stat().st_size > 0
    s = samples(workflow_run, "smoke_cartesian")
    assert s.sizes["sample"] == 8 and s.sizes["x"] == 401
    assert int(s.failed.sum()) == 0
    with xr.open_dataset(workflow_run / "results" / "smoke_sobol" / "sobol.nc") as ds:
        assert {"S1", "S1_conf", "ST", "ST_conf"} <= set(ds.data_vars)
    with xr.open_dataset(
        workflow_run / "results" / "smoke_detection" / "detection.nc"
    ) as ds:
        assert ds.pod.dims == ("detector", "passes", "depth")
        assert {
            "roc",
            "threshold",
            "false_alarm_rate",
            "false_alarm_rate_low",
            "min_detectable_depth",
            "pod_low",
            "position_error",
            "depth_error",
        } <= set(ds.data_vars)
        assert ds.threshold.dims == ("detector", "passes")
    log = (workflow_run / "logs" / "smoke_sobol" / "evaluate_0000.log").read_text()
    assert "8/8 rows done" in log and "rows/s" in log


def test_no_row_of_the_smoke_run_failed(smoke_run):
    """Rows that raise are recorded (NaN, ``failed``, ``error``) rather than stopping a
    study: in the smoke config none may (e.g. the multi-axle rows of smoke_vehicles on
    the study's carpet, which must cover their wheelbase)."""
    files = sorted((smoke_run / "results").glob("*/samples.nc"))
    assert any(f.parent.name == "smoke_vehicles" for f in files)
    for f in files:
        with xr.open_dataset(f) as ds:
            errors = sorted({str(e) for e in ds.error.values if str(e)})
            assert int(ds.failed.sum()) == 0, f"{f.parent.name}: {errors[:3]}"


def test_results_independent_of_jobs_and_chunking(workflow_run, chunked_run):
    # chunked_run: -j1 and chunks of 5 rows; workflow_run: -j2, chunks of 8 (and
    # possibly the other studies of config/smoke.yaml beside these)
    assert (
        len(list((chunked_run / "results" / "smoke_sobol" / "chunks").glob("*.nc")))
        == 7
    )
    assert (
        len(list((workflow_run / "results" / "smoke_sobol" / "chunks").glob("*.nc")))
        == 4
    )
    assert_same_samples(workflow_run, chunked_run)


def test_interrupted_run_resumes_to_the_same_results(workflow_run, tmp_path):
    # two studies (pairs of passes; campaigns), killed after the first Sobol chunk
    studies = ("smoke_sobol", "smoke_detection")
    config = workflow_test_config(tmp_path / "workflow.yaml")
    wd = tmp_path / "run"
    wd.mkdir()
    args = ["-j2", *samples_targets(studies), "--configfile", str(config)]
    cmd = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
    proc = subprocess.Popen(
        [*cmd, "--directory", str(wd), *args],
        cwd=wd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    chunks = wd / "results" / "smoke_sobol" / "chunks"
    deadline = time.time() + 300
    while time.time() < deadline and not (
        chunks.exists() and list(chunks.glob("*.nc"))
    ):
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert list(chunks.glob("*.nc")), "no chunk written in 300 s"
    assert not (wd / "results" / "smoke_sobol" / "samples.nc").exists(), (
        "killed too late"
    )
    # nothing truncated under a final name: every .nc there opens
    for path in (wd / "results").rglob("*.nc"):
        xr.open_dataset(path).close()
    shutil.rmtree(wd / ".snakemake" / "locks", ignore_errors=True)
    snakemake(wd, *args)
    assert_same_samples(workflow_run, wd, studies)


def test_report_builds(workflow_run, tmp_path):
    run = copy_run(workflow_run, tmp_path / "run")
    config = workflow_test_config(tmp_path / "workflow.yaml")
    snakemake(run, "--report", "results/report.html", "--configfile", config)
    html = (run / "results" / "report.html").read_text(errors="replace")
    assert "smoke_sobol" in html and "Sobol" in html


def test_config_change_reruns_only_that_study(workflow_run, tmp_path):
    run = copy_run(workflow_run, tmp_path / "run")
    config = workflow_test_config(tmp_path / "workflow.yaml")
    nothing = snakemake(run, "-n", "all", "--configfile", config).stdout
    assert "Nothing to be done" in nothing
    cfg = smoke_config()
    cfg["studies"] = {k: cfg["studies"][k] for k in STUDIES}
    cfg["studies"]["smoke_monte_carlo"]["samples"] = 7
    changed = write_config(tmp_path / "changed.yaml", cfg)
    out = snakemake(run, "-n", "all", "--configfile", changed).stdout
    assert "study=smoke_monte_carlo" in out
    assert "study=smoke_sobol" not in out and "study=smoke_cartesian" not in out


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
    cfg = smoke_config()
    change(cfg)
    path = write_config(tmp_path / "bad.yaml", cfg)
    res = snakemake(tmp_path, "-j1", "all", "--configfile", path, check=False)
    assert res.returncode != 0
    assert re.search(match, res.stderr), res.stderr[-2000:]
    assert not (tmp_path / "results").exists()
