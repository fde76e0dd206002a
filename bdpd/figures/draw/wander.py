"""Drawing of the transverse-position figures: the PDF of the wheel's position
(Fig. 15), the road carpet (Fig. 16) and the BDPD with a different position for each
pass (Fig. 17)."""

import xarray as xr
from matplotlib.figure import Figure

from bdpd.figures.draw.style import (
    BDPD_LABEL,
    MM,
    along_bridge,
    band,
    band_panel,
    dashed,
    depth_lines,
    finish,
    panels,
    title,
)


def fig15_draw(ds: xr.Dataset) -> Figure:
    """Fig. 15: the Laplace PDF, its shaded central region and the positions drawn."""
    fig, (ax,) = panels(1, width=5.0, height=3.2)
    y = ds.y.values
    lo, hi = ds.interval.values
    inside = (y >= lo) & (y <= hi)
    ax.fill_between(
        y,
        0,
        ds.pdf.values,
        where=inside,
        color="C0",
        alpha=0.35,
        lw=0,
        label=f"{100 * ds.attrs['coverage']:.1f} % region",
    )
    ax.plot(y, ds.pdf.values, color="C0", lw=1.3, label="Laplace PDF")
    drawn = ds.drawn.values.ravel()
    ax.hist(
        drawn,
        bins=min(40, max(5, drawn.size // 10)),
        density=True,
        histtype="step",
        color="C1",
        lw=1.0,
        label=f"drawn ({drawn.size} passes)",
    )
    ax.axvline(
        ds.attrs["nominal_track_m"], color="k", lw=0.7, ls="--", label="nominal track"
    )
    ax.set_xlabel("transverse wheel position y from the deck edge [m]")
    ax.set_ylabel("probability density [1/m]")
    ax.set_title(
        f"σ = {ds.attrs['sigma_m']:g} m (unverified), region {lo:.2f}–{hi:.2f} m",
        loc="left",
    )
    ax.legend(loc="upper right")
    title(fig, ds)
    return fig


def fig16_draw(ds: xr.Dataset) -> Figure:
    """Fig. 16: (a) the carpet over the bridge with the track and the region of the
    positions, (b) the profiles the wheel meets at the region's edges and centre."""
    fig, (ax, bx) = panels(2, width=4.6, height=3.2)
    z = ds.elevation.values * MM
    mesh = ax.pcolormesh(
        ds.x.values,
        ds.y.values,
        z,
        cmap="cividis",
        shading="nearest",
        rasterized=True,
    )
    ax.grid(False)
    # horizontal, under panel (a): a vertical bar's label crowded panel (b)
    cb = fig.colorbar(mesh, ax=ax, location="bottom", shrink=0.8, aspect=40)
    cb.set_label("road elevation [mm]")
    lo, hi = ds.interval.values
    ax.axhline(ds.attrs["nominal_track_m"], color="k", lw=0.9)
    for v in (lo, hi):
        ax.axhline(v, color="k", lw=0.7, ls="--")
    ax.set_xlabel("x along the bridge [m]")
    ax.set_ylabel("y across the lane [m]")
    ax.set_title(
        f"(a) class {ds.attrs['road_class']}, {ds.attrs['coherence']}; "
        "track, 98.7 % region (dashed)",
        loc="left",
        fontsize=7.5,
    )
    x = ds.x.values
    styles = [("C0", "--"), ("k", "-"), ("C3", "--")]
    names = ["region start", "nominal track", "region end"]
    for i, (c, ls) in enumerate(styles):
        y = float(ds.track_y.values[i])
        bx.plot(
            x,
            ds.profile.values[i] * MM,
            color=c,
            ls=ls,
            lw=1.0,
            label=f"{names[i]}, y = {y:.2f} m",
        )
    bx.set_xlim(x[0], x[-1])
    bx.set_xlabel("x along the bridge [m]")
    bx.set_ylabel("road profile under the wheel [mm]")
    bx.set_title("(b) profiles the wheel meets across the region", loc="left")
    bx.legend(loc="best", fontsize=7)
    title(fig, ds)
    return fig


def fig17_draw(ds: xr.Dataset) -> Figure:
    """Fig. 17: (a) one realisation per depth, each pass at its own transverse
    position, with the true difference dashed; (b) the band over all the study's
    pairs, the band of the true difference and the BDPD without wander."""
    fig, (ax, bx) = panels(2, width=4.6)
    depths, colours = depth_lines(ax, ds, "bdpd", lw=1.1, reference="bdpd_true")
    x = ds.x.values
    band_panel(bx, ds, count=ds.attrs["pairs"], what="pairs")
    band(bx, x, ds.band_true, color="C3", alpha=0.5, label="true, 5–95 %")
    bx.plot(
        x, ds.bdpd_no_wander.values * MM, color="k", lw=0.9, ls="--", label="no wander"
    )
    span = float(ds.attrs["span"])
    for a in (ax, bx):
        along_bridge(a, ds, span, ylabel=BDPD_LABEL)
    ax.set_title(f"(a) one position per AP, {span:g} m {ds.attrs['model']}", loc="left")
    bx.legend(loc="lower left", fontsize=7)
    extra = [dashed("true bridge displacement difference")]
    return finish(fig, ds, depths, colours, extra=extra)
