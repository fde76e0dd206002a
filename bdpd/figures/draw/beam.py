"""Drawing of the beam figures: apparent profiles (Fig. 5/6), BDPD per span (Fig. 7),
zero initial conditions (Fig. 13)."""

import xarray as xr
from matplotlib.figure import Figure

from bdpd.figures.draw.style import (
    BDPD_LABEL,
    MM,
    along_bridge,
    crack,
    curve_panels,
    dashed,
    depth_colours,
    finish,
    panels,
)


def fig05_draw(ds: xr.Dataset) -> Figure:
    """Fig. 5/6: (a) the APs over the bridge with the road dashed, (b) their detail
    around the crack (0.1 L either side)."""
    depths = list(ds.depth.values)
    colours = depth_colours(depths)
    fig, (ax, zoom) = panels(2, width=4.6)
    x = ds.x.values
    span = float(ds.attrs["span"])
    at = ds.attrs.get("damage_at", 0.7) * span
    window = (x >= at - 0.1 * span) & (x <= at + 0.1 * span)
    for d, c in zip(depths, colours, strict=True):
        ap = ds.ap.sel(depth=d).values * MM
        ax.plot(x, ap, color=c, lw=1.0)
        zoom.plot(x[window], ap[window], color=c, lw=1.0)
    for a, sel in ((ax, slice(None)), (zoom, window)):
        a.plot(x[sel], ds.road.values[sel] * MM, color="k", ls="--", lw=0.8)
        crack(a, at)
        a.set_xlabel("x along the bridge [m]")
        a.set_ylabel("apparent profile [mm]")
    ax.set_xlim(0, span)
    ax.set_title(f"(a) {span:g} m beam bridge", loc="left")
    zoom.set_title("(b) detail around the crack", loc="left")
    extra = [dashed("road profile", color="k", lw=0.8)]
    return finish(fig, ds, depths, colours, extra=extra)


def fig07_draw(ds: xr.Dataset) -> Figure:
    """Fig. 7 a-c: BDPD per span of the beam bridges, a line per crack depth."""
    fig, _, depths, colours = curve_panels(
        ds, titles=[f"{p} beam bridge" for p in ds.panel.values]
    )
    return finish(fig, ds, depths, colours)


def fig13_draw(ds: xr.Dataset) -> Figure:
    """Fig. 13: (a) APs inverted from zero initial conditions, (b) their BDPD against
    the study's (true initial conditions, Fig. 7a; dashed)."""
    depths = list(ds.depth.values)
    colours = depth_colours(depths)
    fig, (ax, bx) = panels(2, width=4.6)
    x = ds.x.values
    for d, c in zip(depths, colours, strict=True):
        ax.plot(x, ds.ap_zero.sel(depth=d).values * MM, color=c, lw=1.0)
        if d > 0:
            bx.plot(x, ds.bdpd_zero.sel(depth=d).values * MM, color=c, lw=1.6)
            bx.plot(x, ds.bdpd.sel(depth=d).values * MM, color="k", lw=0.6, ls="--")
    ax.plot(x, ds.ap_true.sel(depth=0.0).values * MM, color="k", lw=0.8, ls="--")
    span = float(ds.attrs["span"])
    along_bridge(ax, ds, span, ylabel="apparent profile [mm]")
    along_bridge(bx, ds, span, ylabel=BDPD_LABEL)
    ax.set_title("(a) APs, zero initial conditions", loc="left")
    bx.set_title(
        f"(b) BDPD: max change {ds.attrs['max_bdpd_change_m']:.1e} m", loc="left"
    )
    extra = [dashed("true ICs (a: AP⁰, b: Fig. 7a)", color="k", lw=0.8)]
    return finish(fig, ds, depths, colours, extra=extra)
