"""Draw the figures of one campaign (bdpd.campaign_plots)."""

import xarray as xr

from bdpd.campaign_plots import draw_campaign
from bdpd.io import open_log


def main(smk) -> None:
    log = open_log(smk.log[0])
    with xr.open_dataset(smk.input.nc) as ds:
        written = draw_campaign(ds.load(), outputs=dict(smk.output.items()))
    log(f"wrote {', '.join(written)}")


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake
