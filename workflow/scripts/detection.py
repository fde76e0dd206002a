"""Detection statistics of a detection study (results/{study}/detection.nc)."""

import json

from bdpd.io import open_log, write_netcdf
from bdpd.study import detection_dataset, open_dataset


def main(smk) -> None:
    log = open_log(smk.log[0])
    cfg = json.loads(smk.params.study)
    samples = open_dataset(smk.input.samples)
    ds = detection_dataset(
        samples,
        cfg["study"],
        seed=smk.params.seed,
        defaults=cfg["defaults"],
    )
    write_netcdf(ds, smk.output.detection)
    for name in ds["detector"].values:
        d = ds.sel(detector=name)
        log(f"{name}: POD (passes x depth)\n{d.pod.values.round(3)}")
        log(f"{name}: held-out false-alarm rate {d.false_alarm_rate.values.round(3)}")
        log(f"{name}: min detectable depth {d.min_detectable_depth.values.round(3)}")
    if "registration_dropped" in samples:  # positioning errors, registered
        log(
            f"registration: {int(samples.registration_dropped.sum())} ambiguous "
            "passes left out; shift error rms (truth) median "
            f"{float(samples.registration_shift_error_rms.median()):.3g} m"
        )
    if "position_error" in ds:
        log(f"scan |x - x_c| / L median\n{ds.position_error.values[..., 1].round(3)}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
