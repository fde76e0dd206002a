# Shared helpers: config validation, study bookkeeping, and what each rule needs.
# Everything here runs when the workflow is parsed, before any job.
import json
import os
import sys
from pathlib import Path

from snakemake.utils import validate

import bdpd
from bdpd.study import n_chunks, n_evaluations, validate_study


if not config:
    raise ValueError(
        "no configuration: run with the default profile (config/config.yaml) or "
        "--configfile config/config.yaml"
    )
validate(config, "../schemas/config.schema.yaml")

try:
    STUDIES = {
        name: validate_study(name, study, config["defaults"])
        for name, study in config["studies"].items()
    }
except ValueError as err:
    raise ValueError(f"invalid config: {err}") from None

CHUNK_SIZE = config["chunk_size"]


def chunk_size(name):
    """Rows per evaluation job of a study: its own chunk_size, else the global one."""
    return STUDIES[name].get("chunk_size", CHUNK_SIZE)


def _code_version():
    """bdpd version plus a hash of its sources: editing bdpd reruns what depends on it."""
    import hashlib

    root = Path(bdpd.__file__).parent
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(path.read_bytes())
    return f"{bdpd.__version__}+{h.hexdigest()[:12]}"


CODE_VERSION = _code_version()

# Every job is single-threaded (threads: 1) and -j sets the parallelism: keep BLAS from
# starting threads of its own in each job (oversubscribed cores run the dense eigen-
# solvers several times slower). Jobs inherit this; a value set by the user wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

for _name, _study in STUDIES.items():
    print(
        f"study {_name}: {_study['design']} design, "
        f"{n_evaluations(_study)} model evaluations in "
        f"{n_chunks(_study, chunk_size(_name))} job(s) of <= {chunk_size(_name)}",
        file=sys.stderr,
    )


wildcard_constraints:
    study="|".join(STUDIES) or "NO_STUDY",
    chunk=r"\d+",


def study_json(wildcards):
    """The study's definition and the defaults it builds on (a rerun trigger)."""
    return json.dumps(
        {"study": STUDIES[wildcards.study], "defaults": config["defaults"]},
        sort_keys=True,
    )


def chunk_files(wildcards):
    n = n_chunks(STUDIES[wildcards.study], chunk_size(wildcards.study))
    return [f"results/{wildcards.study}/chunks/{i:04d}.nc" for i in range(n)]


def chunk_rows(wildcards):
    """[start, stop) of the design rows of one chunk."""
    total = n_evaluations(STUDIES[wildcards.study])
    size = chunk_size(wildcards.study)
    start = int(wildcards.chunk) * size
    return [start, min(start + size, total)]


def studies_of(*designs):
    return [name for name, s in STUDIES.items() if s["design"] in designs]


def study_outputs(name):
    """Final outputs of one study: its dataset, analysis and figures."""
    study = STUDIES[name]
    out = [f"results/{name}/samples.nc"]
    if study["design"] == "detection":
        return out + [
            f"results/{name}/detection.nc",
            f"results/{name}/figures/roc.png",
            f"results/{name}/figures/pod_depth.png",
            f"results/{name}/figures/pod_passes.png",
        ]
    if study["design"] == "sobol":
        out += [
            f"results/{name}/sobol.nc",
            f"results/{name}/figures/sobol_indices.png",
            f"results/{name}/figures/sobol_convergence.png",
        ]
    else:
        out += [f"results/{name}/summary.nc", f"results/{name}/figures/summary.png"]
    if study["model"] == "pair":
        out += [f"results/{name}/figures/bdpd_curves.png"]
    out += [f"results/{name}/figures/scatter.png"]
    return out


def all_outputs():
    return [path for name in STUDIES for path in study_outputs(name)]


def evaluate_runtime(wildcards):
    """Minutes for one chunk: rows x cost per pair (plate ~10x beam), with a floor."""
    study = STUDIES[wildcards.study]
    bridge = {**config["defaults"].get("bridge", {}), **study.get("bridge", {})}
    per_row_s = 1.0 if bridge.get("model", "beam") == "plate" else 0.1
    return max(5, int(3 * chunk_size(wildcards.study) * per_row_s / 60) + 5)


def evaluate_mem_mb(wildcards):
    study = STUDIES[wildcards.study]
    bridge = {**config["defaults"].get("bridge", {}), **study.get("bridge", {})}
    return 4000 if bridge.get("model", "beam") == "plate" else 1500


def study_evaluations(wildcards):
    return n_evaluations(STUDIES[wildcards.study])
