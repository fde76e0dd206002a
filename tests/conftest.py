"""Shared fixtures: the paper's reference data, and one smoke run of the workflow."""

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

# One BLAS thread per process, as the workflow's jobs run (workflow/rules/common.smk):
# on 2 cores shared with the background workflow runs, threaded BLAS makes the small
# eigenproblems 10-40x slower. Set before numpy loads; a value set by the user wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import yaml  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DATA = Path(__file__).parent / "data"
SMOKE = REPO / "config" / "smoke.yaml"


def read_reference(name: str) -> dict[str, np.ndarray]:
    """Columns of a CSV in tests/data (copied from shared/reference, see its README)."""
    arr = np.genfromtxt(DATA / name, delimiter=",", names=True)
    return {k: np.asarray(arr[k]) for k in arr.dtype.names}


@pytest.fixture(scope="session")
def reference():
    return read_reference


# --- the workflow ----------------------------------------------------------------------


def snakemake(workdir, *args, timeout=900, check=True) -> subprocess.CompletedProcess:
    """``python -m snakemake -s Snakefile --directory WORKDIR ARGS`` in WORKDIR.

    With ``check``, a non-zero exit fails the test with the end of Snakemake's stderr.
    """
    cmd = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
    cmd += ["--directory", str(workdir), *map(str, args)]
    res = subprocess.run(
        cmd, capture_output=True, text=True, timeout=timeout, cwd=workdir
    )
    if check and res.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(map(str, args))} failed:\n{res.stderr[-4000:]}"
        )
    return res


def smoke_config() -> dict:
    """config/smoke.yaml as a dict (a fresh copy each call)."""
    return yaml.safe_load(SMOKE.read_text())


def write_config(path: Path, cfg: dict) -> Path:
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def workflow_test_config(path: Path) -> Path:
    """The workflow-test config, written to ``path``: config/smoke.yaml without its
    paper_* studies, i.e. one tiny study per design type (cartesian, Monte Carlo,
    Sobol, detection) with the same seed and defaults. Each study's results do not
    depend on the other studies of a config, so they equal those of ``smoke_run``.
    """
    cfg = smoke_config()
    cfg["studies"] = {
        k: v for k, v in cfg["studies"].items() if not k.startswith("paper_")
    }
    return write_config(path, cfg)


STUDIES = ("smoke_cartesian", "smoke_monte_carlo", "smoke_sobol", "smoke_detection")


def samples_targets(studies=STUDIES) -> list[str]:
    return [f"results/{s}/samples.nc" for s in studies]


class BackgroundRun:
    """A Snakemake run started in the background (its own process group), so that
    it overlaps with the unit tests; ``result()`` waits for it."""

    def __init__(self, workdir: Path, *args):
        self.workdir = workdir
        self.log = workdir.parent / f"{workdir.name}.log"
        cmd = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
        cmd += ["--directory", str(workdir), *map(str, args)]
        self.cmd = cmd
        with open(self.log, "w") as log:
            self.proc = subprocess.Popen(
                cmd,
                cwd=workdir,
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )

    def result(self, timeout=900) -> Path:
        try:
            code = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.stop()
            raise AssertionError(
                f"{' '.join(self.cmd)}: no result in {timeout} s"
            ) from None
        if code != 0:
            tail = self.log.read_text(errors="replace")[-4000:]
            raise AssertionError(f"{' '.join(self.cmd)} failed ({code}):\n{tail}")
        return self.workdir

    def stop(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()


RUN_FIXTURES = ("smoke_run", "workflow_run", "chunked_run")


def pytest_collection_modifyitems(config, items):
    """Tests that wait for a background run go last (in their order), so that the
    unit tests run while the workflow does."""

    def waits(item):
        return any(f in getattr(item, "fixturenames", ()) for f in RUN_FIXTURES)

    items[:] = [i for i in items if not waits(i)] + [i for i in items if waits(i)]


@pytest.fixture(scope="session", autouse=True)
def _workflow_runs(request, tmp_path_factory):
    """Start, at the beginning of the session, the shared workflow runs that the
    collected tests ask for (fixtures below), so that they run while the unit tests
    do; stop whatever is still running at the end."""
    wanted = set()
    for item in request.session.items:
        wanted.update(getattr(item, "fixturenames", ()))
    runs = {}

    def start(name, *args):
        wd = tmp_path_factory.mktemp(name)
        runs[name] = BackgroundRun(wd, *args)

    if "smoke_run" in wanted:
        start("smoke_run", "-j2", "all", "--configfile", SMOKE)
    elif "workflow_run" in wanted:
        cfg = workflow_test_config(tmp_path_factory.mktemp("config") / "workflow.yaml")
        start("workflow_run", "-j2", "all", "--configfile", cfg)
    if "chunked_run" in wanted:
        cfg = workflow_test_config(tmp_path_factory.mktemp("config") / "workflow.yaml")
        start(
            "chunked_run",
            "-j1",
            *samples_targets(),
            "--configfile",
            cfg,
            "--config",
            "chunk_size=5",
        )
    yield runs
    for run in runs.values():
        run.stop()


@pytest.fixture(scope="session")
def smoke_run(_workflow_runs) -> Path:
    """Work directory of one finished ``snakemake -j2 all --configfile
    config/smoke.yaml`` (every study, its figures, the paper figures), started in the
    background when the session starts and shared by every test that asks for it.

    Read-only: a test that writes there (a report, a rerun, a changed file) works on a
    copy, ``copy_run(smoke_run, tmp_path / "run")``.
    """
    return _workflow_runs["smoke_run"].result()


@pytest.fixture(scope="session")
def workflow_run(_workflow_runs) -> Path:
    """Work directory of a finished ``snakemake -j2 all`` that holds at least the
    studies of the workflow-test config (``STUDIES``: one per design type), with the
    results that config/smoke.yaml gives them: ``smoke_run`` when the session has
    tests that ask for it (one run serves both), else a run of the workflow-test
    config alone. Read-only, as ``smoke_run``.
    """
    run = _workflow_runs.get("smoke_run") or _workflow_runs["workflow_run"]
    return run.result()


@pytest.fixture(scope="session")
def chunked_run(_workflow_runs) -> Path:
    """The workflow-test config's samples, made with ``-j1`` and ``chunk_size: 5``
    (``workflow_run``: ``-j2``, chunks of 8): started in the background too."""
    return _workflow_runs["chunked_run"].result()


def copy_run(src: Path, dest: Path) -> Path:
    """A copy of a finished run (``results/``, ``logs/`` and Snakemake's metadata in
    ``.snakemake/``, with their modification times) that Snakemake sees as up to date.
    """
    shutil.copytree(src, dest, symlinks=True)
    return dest
