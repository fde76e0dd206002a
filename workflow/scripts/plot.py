"""Draw the figures of one plot rule: ``params.draw`` names the bdpd.plots function."""

import json

from bdpd import plots
from bdpd.io import open_log
from bdpd.study import open_dataset


def main(smk) -> None:
    log = open_log(smk.log[0])
    data = open_dataset(smk.input[0])
    study = (
        json.loads(smk.params.study)["study"] if hasattr(smk.params, "study") else None
    )
    draw = getattr(plots, smk.params.draw)
    written = draw(data, study=study, outputs=dict(smk.output.items()))
    log(f"wrote {', '.join(written)}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
