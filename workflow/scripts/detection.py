"""Detection statistics of a detection study (results/{study}/detection.nc)."""

import json

from bdpd.io import open_log, write_netcdf
from bdpd.study import detection_dataset, open_dataset


def main(smk) -> None:
    log = open_log(smk.log[0])
    study = json.loads(smk.params.study)["study"]
    ds = detection_dataset(open_dataset(smk.input.samples), study, seed=smk.params.seed)
    write_netcdf(ds, smk.output.detection)
    for index in ds["index"].values:
        d = ds.sel(index=index)
        log(f"{index}: POD (passes x depth)\n{d.pod.values.round(3)}")
        log(
            f"{index}: min detectable depth per passes {d.min_detectable_depth.values.round(3)}"
        )


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
