"""Per-level statistics of a Cartesian or Monte Carlo study (results/{study}/summary.nc)."""

import json

from bdpd.io import open_log, write_netcdf
from bdpd.study import open_dataset, summary


def main(smk) -> None:
    log = open_log(smk.log[0])
    study = json.loads(smk.params.study)["study"]
    ds = summary(open_dataset(smk.input.samples), study)
    write_netcdf(ds, smk.output.summary)
    log(f"{ds.sizes['level']} level(s) -> {smk.output.summary}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
