"""Concatenate the chunks of a study (results/{study}/samples.nc)."""

from bdpd.io import open_log, write_netcdf
from bdpd.study import gather, open_dataset


def main(smk) -> None:
    log = open_log(smk.log[0])
    design = open_dataset(smk.input.design)
    ds = gather([open_dataset(p) for p in smk.input.chunks], design=design)
    write_netcdf(ds, smk.output.samples)
    log(
        f"{ds.sizes['sample']} samples, {ds.attrs['failed_samples']} failed -> {smk.output.samples}"
    )


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
