"""Evaluate one chunk of design rows (results/{study}/chunks/{chunk}.nc)."""

import hashlib
import json
import os

from bdpd.io import open_log, write_netcdf
from bdpd.study import evaluate_rows, open_dataset


def main(smk) -> None:
    log = open_log(smk.log[0])
    job = os.environ.get("SLURM_JOB_ID")
    log(f"host {os.uname().nodename}, SLURM_JOB_ID={job or 'none'}")
    cfg = json.loads(smk.params.study)
    start, stop = smk.params.rows
    design = open_dataset(smk.input.design)
    ds = evaluate_rows(
        smk.wildcards.study,
        cfg["study"],
        cfg["defaults"],
        design,
        range(start, stop),
        seed=smk.params.seed,
        log=log,
    )
    ds.attrs["slurm_job_id"] = job or ""
    ds.attrs["vehicle_files"] = json.dumps(  # provenance: what the vehicles were
        {
            path: hashlib.sha256(open(path, "rb").read()).hexdigest()
            for path in smk.input.vehicles
        },
        sort_keys=True,
    )
    write_netcdf(ds, smk.output.chunk)
    log(f"wrote {smk.output.chunk}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
