"""Write the design table of a study (results/{study}/design.nc)."""

import json

from bdpd.io import open_log, write_netcdf
from bdpd.study import design_table


def main(smk) -> None:
    log = open_log(smk.log[0])
    study = json.loads(smk.params.study)["study"]
    ds = design_table(smk.wildcards.study, study, seed=smk.params.seed)
    write_netcdf(ds, smk.output.design)
    log(f"design {study['design']}: {ds.sizes['sample']} rows -> {smk.output.design}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
