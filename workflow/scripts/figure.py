"""Build one paper figure: results/paper/{fig}.nc, .png and .svg (bdpd.paper_figures)."""

import json

from bdpd import paper_figures
from bdpd.io import open_log


def main(smk) -> None:
    log = open_log(smk.log[0])
    cfg = json.loads(smk.params.studies)
    paper_figures.build(
        smk.params.figure,
        dict(smk.input.items()),
        cfg["studies"],
        cfg["defaults"],
        seed=smk.params.seed,
        nc=smk.output.nc,
        png=smk.output.png,
        svg=smk.output.svg,
        log=log,
    )


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
