"""Checks of the CI cluster stage (.ci/slurm_stage.sh) on two finished runs of one config.

    python .ci/check_slurm_run.py LOCAL_DIR SLURM_DIR

1. Every evaluation job of SLURM_DIR ran as a SLURM job: its log's first line records a
   numeric ``SLURM_JOB_ID``, its chunk's netCDF attribute ``slurm_job_id`` holds the same
   id, the ids are distinct, and slurmctld knows each one as a COMPLETED job whose
   comment names that chunk (``scontrol show job``; finished jobs stay visible for
   MinJobAge, 3600 s on the CI cluster). LOCAL_DIR's logs must say ``SLURM_JOB_ID=none``.
2. The results are the same bit for bit: both runs made the same files under
   ``results/``; every netCDF file has the same dimensions, coordinates, variables,
   dtypes, attributes and the same bytes in every array (the SLURM job id attribute
   excepted), and every other file (PNG figures) is byte-identical. SVG files are
   compared after removing what matplotlib makes different in every process: the
   <dc:date> timestamp and the random salt of its clip-path/marker/image ids (ids are
   renumbered in order of appearance).

Exits 1 with one line per problem, 0 with a summary line.
"""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

JOB_ATTRS = {"slurm_job_id"}  # the only attribute allowed to differ between the runs


def first_line(path: Path) -> str:
    with path.open() as fh:
        return fh.readline().strip()


def job_id_of_log(path: Path) -> str | None:
    m = re.search(r"SLURM_JOB_ID=(\S+)", first_line(path))
    return m.group(1) if m else None


def scontrol(job_id: str) -> dict:
    try:
        out = subprocess.run(
            ["scontrol", "show", "job", "-o", job_id],
            capture_output=True,
            text=True,
            timeout=15,
        )
    except subprocess.TimeoutExpired:
        return {}
    if out.returncode != 0:
        return {}
    return dict(
        f.split("=", 1)
        for f in out.stdout.split()
        if "=" in f and not f.startswith("=")
    )


def check_slurm_jobs(local: Path, slurm: Path, problems: list[str]) -> int:
    logs = sorted(slurm.glob("logs/*/evaluate_*.log"))
    if not logs:
        problems.append(f"{slurm}: no evaluation logs (logs/*/evaluate_*.log)")
    for nc in sorted(slurm.glob("results/*/chunks/*.nc")):
        log = slurm / "logs" / nc.parent.parent.name / f"evaluate_{nc.stem}.log"
        if not log.is_file():
            problems.append(f"{nc}: no evaluation log {log}")
    seen = {}
    for log in logs:
        study, chunk = log.parent.name, log.stem.removeprefix("evaluate_")
        job = job_id_of_log(log)
        if job is None or not job.isdigit():
            problems.append(
                f"{log}: first line {first_line(log)!r} has no SLURM_JOB_ID"
            )
            continue
        if job in seen:
            problems.append(f"{log}: SLURM job {job} also ran {seen[job]}")
        seen[job] = log
        nc = slurm / "results" / study / "chunks" / f"{chunk}.nc"
        with xr.open_dataset(nc) as ds:
            attr = str(ds.attrs.get("slurm_job_id", ""))
        if attr != job:
            problems.append(f"{nc}: slurm_job_id {attr!r}, log says {job}")
        info = scontrol(job)
        if not info:
            problems.append(f"{log}: slurmctld does not know SLURM job {job}")
            continue
        if info.get("JobState") != "COMPLETED":
            problems.append(f"SLURM job {job} ({log}): state {info.get('JobState')}")
        if chunk not in info.get("Comment", "") or "rule_evaluate" not in info.get(
            "Comment", ""
        ):
            problems.append(
                f"SLURM job {job}: comment {info.get('Comment')!r} does not name "
                f"rule evaluate, chunk {chunk}"
            )
    for log in sorted(local.glob("logs/*/evaluate_*.log")):
        if job_id_of_log(log) != "none":
            problems.append(f"{log}: the local run should log SLURM_JOB_ID=none")
    return len(seen)


SVG_ID = re.compile(r"\b(?:p|m|image)[0-9a-f]{10}\b")


def svg_text(path: Path) -> str:
    """An SVG without matplotlib's timestamp, its ids renumbered by first appearance."""
    text = re.sub(r"<dc:date>[^<]*</dc:date>", "<dc:date/>", path.read_text())
    ids: dict[str, str] = {}
    return SVG_ID.sub(lambda m: ids.setdefault(m.group(0), f"id{len(ids)}"), text)


def same_netcdf(a: Path, b: Path, problems: list[str]) -> None:
    with (
        xr.open_dataset(a, decode_cf=False) as x,
        xr.open_dataset(b, decode_cf=False) as y,
    ):
        if dict(x.sizes) != dict(y.sizes):
            problems.append(f"{b}: dimensions {dict(y.sizes)} != {dict(x.sizes)}")
            return
        ax = {k: v for k, v in x.attrs.items() if k not in JOB_ATTRS}
        ay = {k: v for k, v in y.attrs.items() if k not in JOB_ATTRS}
        if repr(ax) != repr(ay):
            diff = sorted(k for k in ax.keys() | ay.keys() if ax.get(k) != ay.get(k))
            problems.append(f"{b}: global attributes differ: {', '.join(diff)}")
        names_x, names_y = set(x.variables), set(y.variables)
        if names_x != names_y:
            problems.append(
                f"{b}: variables {sorted(names_x ^ names_y)} in one run only"
            )
        for name in sorted(names_x & names_y):
            vx, vy = x.variables[name], y.variables[name]
            if vx.dims != vy.dims or vx.dtype != vy.dtype:
                problems.append(f"{b}: {name}: dims/dtype differ")
            elif repr(vx.attrs) != repr(vy.attrs):
                problems.append(f"{b}: {name}: attributes differ")
            else:
                dx, dy = np.asarray(vx.values), np.asarray(vy.values)
                if dx.dtype.kind == "O":
                    equal = dx.tolist() == dy.tolist()
                else:
                    equal = dx.tobytes() == dy.tobytes()
                if not equal:
                    problems.append(f"{b}: {name}: values differ")


def check_results(local: Path, slurm: Path, problems: list[str]) -> int:
    files_l = {
        p.relative_to(local) for p in (local / "results").rglob("*") if p.is_file()
    }
    files_s = {
        p.relative_to(slurm) for p in (slurm / "results").rglob("*") if p.is_file()
    }
    for rel in sorted(files_l ^ files_s):
        problems.append(f"{rel}: made by one run only")
    if not files_l:
        problems.append(f"{local}: no results")
    for rel in sorted(files_l & files_s):
        a, b = local / rel, slurm / rel
        if rel.suffix == ".nc":
            same_netcdf(a, b, problems)
        elif rel.suffix == ".svg":
            if svg_text(a) != svg_text(b):
                problems.append(f"{b}: differs from {a} (beyond date and ids)")
        elif a.read_bytes() != b.read_bytes():
            problems.append(f"{b}: bytes differ from {a}")
    return len(files_l & files_s)


def main(argv: list[str]) -> int:
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    local, slurm = Path(argv[1]), Path(argv[2])
    problems: list[str] = []
    jobs = check_slurm_jobs(local, slurm, problems)
    files = check_results(local, slurm, problems)
    for p in problems:
        print(f"check_slurm_run: {p}", file=sys.stderr)
    if problems:
        return 1
    print(
        f"check_slurm_run: {jobs} evaluation jobs ran as distinct COMPLETED SLURM jobs; "
        f"{files} result files identical to the local run"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
