"""Draw every figure of one study (rule plots_<set>): for each kind of
``params.kinds`` (bdpd.pipeline.targets.PLOTS), its bdpd.plots function on its dataset."""

import json

from bdpd import plots
from bdpd.io import open_log
from bdpd.pipeline.targets import PLOTS, plot_output_key
from bdpd.study import open_dataset


def main(smk) -> None:
    log = open_log(smk.log[0])
    study = (
        json.loads(smk.params.study)["study"] if hasattr(smk.params, "study") else None
    )
    data = {name: open_dataset(path) for name, path in smk.input.items()}
    for kind in smk.params.kinds:
        plot = PLOTS[kind]
        outputs = {f.key: smk.output[plot_output_key(kind, f)] for f in plot.figures}
        draw = getattr(plots, plot.draw)
        written = draw(data[plot.source], study=study, outputs=outputs)
        log(f"{kind}: wrote {', '.join(written)}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
