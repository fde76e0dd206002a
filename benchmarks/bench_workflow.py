"""Benchmark: wall time of ``snakemake -j2 all`` and where the time goes.

Runs the workflow on a config (default: config/config.yaml) in a fresh temporary
directory and reports

* the wall time of the run,
* evaluations (pairs of passes / campaigns) per second per core inside ``bdpd``, from
  each evaluation job's log (rows / time between its first and last row),
* the share of the evaluation jobs' wall time (Snakemake ``benchmark:`` files) spent
  outside ``bdpd``: interpreter start, imports, Snakemake's script set-up, I/O,
* the jobs and their summed wall seconds per rule (from the Snakemake log), and the
  load average at the end (the machine may be shared).

Usage: ``python benchmarks/bench_workflow.py [--configfile config/config.yaml] [-j 2]``.
"""

import argparse
import csv
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", default=str(REPO / "config" / "config.yaml"))
    parser.add_argument("-j", "--jobs", type=int, default=2)
    parser.add_argument(
        "--keep", help="run in this directory instead of a temporary one"
    )
    args = parser.parse_args()
    workdir = Path(args.keep or tempfile.mkdtemp(prefix="bdpd-bench-"))
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(REPO / "Snakefile"),
        "--directory",
        str(workdir),
        f"-j{args.jobs}",
        "all",
        "--configfile",
        args.configfile,
    ]
    t0 = time.perf_counter()
    subprocess.run(
        cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    wall = time.perf_counter() - t0
    rows = inside = job_wall = 0.0
    per_study: dict[str, list[float]] = {}
    pattern = re.compile(r"(\d+)/(\d+) rows done, ([\d.]+) rows/s")
    for log in sorted((workdir / "logs").glob("*/evaluate_*.log")):
        last = None
        for line in log.read_text().splitlines():
            m = pattern.search(line)
            if m:
                last = m
        if last:
            n, rate = float(last.group(1)), float(last.group(3))
            rows += n
            inside += n / rate
            st = per_study.setdefault(log.parent.name, [0.0, 0.0])
            st[0] += n
            st[1] += n / rate
        bench = log.with_name(log.name.replace(".log", ".benchmark.tsv"))
        if bench.is_file():
            with bench.open() as fh:
                job_wall += float(next(csv.DictReader(fh, delimiter="\t"))["s"])
    per_rule = job_seconds_per_rule(workdir)
    result = {
        "config": args.configfile,
        "wall_s": round(wall, 1),
        "evaluations": int(rows),
        "evaluations_per_s_per_core": round(rows / inside, 1),
        "evaluations_per_s_on_cores": round(rows / wall, 1),
        "evaluation_jobs_wall_s": round(job_wall, 1),
        "share_outside_bdpd_in_evaluation_jobs": round(1 - inside / job_wall, 3)
        if job_wall
        else None,
        "per_study_evaluations_per_s_per_core": {
            k: round(v[0] / v[1], 1) for k, v in per_study.items()
        },
        "job_seconds_per_rule": per_rule,
        "load_average_1min_at_end": round(os.getloadavg()[0], 2),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
        "workdir": str(workdir),
    }
    print(json.dumps(result, indent=2))


def job_seconds_per_rule(workdir: Path) -> dict[str, list]:
    """[jobs, summed wall seconds] per rule, from the run's Snakemake log (job start
    and "Finished jobid" timestamps, 1 s resolution): where the run's time goes."""
    logs = sorted((workdir / ".snakemake" / "log").glob("*.snakemake.log"))
    if not logs:
        return {}
    stamp = re.compile(r"^\[(\w{3} \w{3} +\d+ [\d:]+ \d{4})\]")
    started: dict[str, tuple[datetime.datetime, str]] = {}
    now = rule = None
    out: dict[str, list] = {}
    for line in logs[-1].read_text().splitlines():
        if m := stamp.match(line):
            now = datetime.datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
        elif m := re.match(r"(?:local)?rule (\w+):", line):
            rule = m.group(1)
        elif m := re.match(r"\s+jobid: (\d+)", line):
            started[m.group(1)] = (now, rule)
        elif m := re.search(r"Finished jobid: (\d+)", line):
            t0, name = started.pop(m.group(1), (None, None))
            if t0 is not None:
                entry = out.setdefault(name, [0, 0.0])
                entry[0] += 1
                entry[1] += (now - t0).total_seconds()
    return dict(sorted(out.items(), key=lambda kv: -kv[1][1]))


if __name__ == "__main__":
    main()
