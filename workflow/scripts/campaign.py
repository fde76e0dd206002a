"""Analyse one campaign manifest: the same code as `bdpd campaign MANIFEST --calibrate N`."""

from bdpd.cli import main as bdpd_main
from bdpd.io import open_log


def main(smk) -> None:
    log = open_log(smk.log[0])
    args = ["campaign", smk.input.manifest, "-o", smk.output.nc]
    args += ["--calibrate", str(smk.params.calibrate)]
    log(f"bdpd {' '.join(args)}")
    if bdpd_main(args) != 0:
        raise SystemExit(f"bdpd campaign failed (see {smk.log[0]})")
    log(f"wrote {smk.output.nc}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
