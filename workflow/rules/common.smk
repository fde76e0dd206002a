# Shared helpers: config validation, wildcard constraints, and one-line input functions
# calling bdpd.pipeline (targets: what each study builds; resources: what each job asks
# a cluster for). Everything here runs when the workflow is parsed, before any job.
import json
import os
import sys

from snakemake.utils import validate

from bdpd.pipeline import resources, targets
from bdpd.pipeline.resources import MIN_MEM_MB, MIN_RUNTIME
from bdpd.pipeline.versions import code_version
from bdpd.study import parse_study

if not config:
    raise ValueError(
        "no configuration: run with the default profile (config/config.yaml) or "
        "--configfile config/config.yaml"
    )
validate(config, "../schemas/config.schema.yaml")

try:
    SPECS = {
        name: parse_study(name, study, config["defaults"])
        for name, study in config["studies"].items()
    }
except ValueError as err:
    raise ValueError(f"invalid config: {err}") from None
# the validated studies as plain dicts: rule params (JSON) and the figure rules
STUDIES = {name: spec.to_dict() for name, spec in SPECS.items()}

# rerun triggers (bdpd.pipeline.versions): studies depend on the core, the figure
# data on the core and the figure data code, the drawings on the drawing code only
CODE_VERSION = code_version("core")
FIGURE_VERSION = code_version("figure_data")
DRAWING_VERSION = code_version("drawing")

# Every job is single-threaded (threads: 1) and -j sets the parallelism: keep BLAS from
# starting threads of its own in each job (oversubscribed cores run the dense eigen-
# solvers several times slower). Jobs inherit this; a value set by the user wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


def chunk_size(name):
    """Rows per evaluation job of a study: its own chunk_size, else the global one."""
    return targets.chunk_size_of(SPECS[name], default=config["chunk_size"])


for _name, _spec in SPECS.items():
    print(targets.describe(_name, _spec, chunk_size=chunk_size(_name)), file=sys.stderr)


wildcard_constraints:
    study="|".join(STUDIES) or "NO_STUDY",
    chunk=r"\d+",


def study_json(wildcards):
    """The study's definition and the defaults it builds on (a rerun trigger)."""
    return json.dumps(
        {"study": STUDIES[wildcards.study], "defaults": config["defaults"]},
        sort_keys=True,
    )


def study_outputs(name):
    """Final outputs of one study: its dataset, analysis and figures."""
    return targets.study_outputs(name, SPECS[name])


def vehicle_files(wildcards):
    """Vehicle files of the study (inputs: editing one reruns its evaluations)."""
    return targets.vehicle_files(SPECS[wildcards.study], config["defaults"])


def chunk_files(wildcards):
    return targets.chunk_files(
        wildcards.study, SPECS[wildcards.study], chunk_size=chunk_size(wildcards.study)
    )


def chunk_rows(wildcards):
    """[start, stop) of the design rows of one chunk."""
    return targets.chunk_rows(
        SPECS[wildcards.study],
        int(wildcards.chunk),
        chunk_size=chunk_size(wildcards.study),
    )


def evaluate_runtime(wildcards):
    start, stop = chunk_rows(wildcards)
    return resources.evaluate_runtime(
        SPECS[wildcards.study], config["defaults"], rows=stop - start
    )


def evaluate_mem_mb(wildcards):
    return resources.evaluate_mem_mb(SPECS[wildcards.study], config["defaults"])


def post_runtime(wildcards):
    return resources.post_runtime(SPECS[wildcards.study], config["defaults"])


def post_mem_mb(wildcards):
    return resources.post_mem_mb(SPECS[wildcards.study])


def study_evaluations(wildcards):
    return SPECS[wildcards.study].n_evaluations()
