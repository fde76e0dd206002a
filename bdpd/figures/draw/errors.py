"""Drawing of the error figures: BDPD from noisy signals (Fig. 12) and with the truck
properties of the inversion perturbed (Fig. 14)."""

import xarray as xr
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from bdpd.figures.draw.style import (
    BDPD_LABEL,
    MM,
    along_bridge,
    band_panel,
    curve_panels,
    dashed,
    depth_lines,
    finish,
    panels,
)

SYMBOLS = {
    "body_mass": "m_b",
    "axle_mass": "m_s",
    "suspension_stiffness": "k_b",
    "suspension_damping": "c_b",
    "tyre_stiffness": "k_s",
}
"""The paper's symbols of the quarter-car properties (Fig. 1)."""


def fig12_draw(ds: xr.Dataset) -> Figure:
    """Fig. 12 a-c: one noisy realisation per depth, the 5-95 % band of the
    replicates and the noise-free BDPD (dashed)."""
    titles = []
    for i, p in enumerate(ds.panel.values):
        reading = str(ds.reading.values[i]) if "reading" in ds else "paper"
        t = str(p) if i == 0 else f"{p} ({ds.paper_name.values[i]})"
        if reading not in ("paper", ""):
            t += f"\n{reading}"
        titles.append(t)
    fig, _, depths, colours = curve_panels(ds, titles=titles, with_band=True)
    return finish(
        fig,
        ds,
        depths,
        colours,
        extra=[
            (Line2D([], [], color="0.3", lw=1.2), "one realisation"),
            (Patch(color="0.3", alpha=0.15), "5–95 % of replicates"),
            dashed("noise-free"),
        ],
    )


def fig14_draw(ds: xr.Dataset) -> Figure:
    """Fig. 14: (a) the first corrupted truck at every depth, with the exact model
    dashed; (b) the band over all the study's trucks at its own depth."""
    fig, (ax, bx) = panels(2, width=4.6)
    depths, colours = depth_lines(ax, ds, "bdpd", lw=1.2, reference="bdpd_exact")
    x = ds.x.values
    band_panel(bx, ds, count=ds.attrs["trucks"], what="trucks")
    bx.plot(x, ds.band_sample0.values * MM, color="C1", lw=1.0, label="first truck")
    bx.plot(
        x, ds.band_true.values * MM, color="k", lw=0.8, ls="--", label="exact model"
    )
    span = float(ds.attrs["span"])
    for a in (ax, bx):
        along_bridge(a, ds, span, ylabel=BDPD_LABEL)
    mult = ", ".join(
        f"{SYMBOLS.get(str(p), p)} ×{m:.2f}"
        for p, m in zip(ds.property.values, ds.multiplier.values, strict=True)
    )
    ax.set_title(f"(a) one corrupted truck ({mult})", loc="left", fontsize=7.5)
    bx.legend(loc="lower left", fontsize=7)
    return finish(fig, ds, depths, colours, extra=[dashed("exact model")])
