"""Sobol indices of a study with bootstrap CIs and convergence (results/{study}/sobol.nc)."""

import json

from bdpd.io import open_log, write_netcdf
from bdpd.study import open_dataset, sobol_indices


def main(smk) -> None:
    log = open_log(smk.log[0])
    study = json.loads(smk.params.study)["study"]
    samples = open_dataset(smk.input.samples)
    ds = sobol_indices(samples, study, seed=smk.params.seed)
    write_netcdf(ds, smk.output.sobol)
    full = ds.isel(n_base=-1)
    for o in ds.output.values:
        log(
            f"{o}: S1 {full.S1.sel(output=o).values.round(3)} ST {full.ST.sel(output=o).values.round(3)}"
        )


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
