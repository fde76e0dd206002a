"""Drawing of the plate figures: BDPD of the full-width crack per span (Fig. 9) and
of cracks over one third (Fig. 10) or one tenth (Fig. 11) of the deck width."""

import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from bdpd.figures.draw.style import (
    MM,
    curve_panels,
    finish,
    panels,
)


def fig09_draw(ds: xr.Dataset) -> Figure:
    """Fig. 9 a-c: BDPD per span of the plate bridges, full-width crack."""
    fig, _, depths, colours = curve_panels(
        ds, titles=[f"{p} plate bridge" for p in ds.panel.values]
    )
    return finish(fig, ds, depths, colours)


def band_titles(ds: xr.Dataset) -> list[str]:
    """Panel titles of a damage-band figure: paper name, band and strip [m]."""
    out = []
    for i, p in enumerate(ds.panel.values):
        y0, y1 = ds.band.values[i]
        out.append(f"{ds.paper_name.values[i]}: {p}, y {y0:.2f}–{y1:.2f} m")
    return out


def deck_inset(ax: Axes, ds: xr.Dataset, i: int) -> None:
    """Small plan of the deck in panel ``i``: damaged strip and wheel track."""
    b = float(ds.attrs["deck_width_m"])
    ins = ax.inset_axes([0.02, 0.04, 0.16, 0.28])
    y0, y1 = ds.band.values[i]
    ins.axhspan(y0, y1, color="C3", alpha=0.6, lw=0)
    ins.axhline(float(ds.attrs["track_m"]), color="k", lw=0.8)
    ins.set_ylim(0, b)
    ins.set_xticks([])
    ins.set_yticks([])
    ins.set_title("deck", fontsize=6, pad=1)


def fig10_draw(ds: xr.Dataset) -> Figure:
    """Figs. 10 and 11 a-c: BDPD per damage band on one y scale, with a plan of the
    deck and, at the deepest crack, both metrics: max |BDPD| within 1.5 H of the crack
    and over the span."""
    fig, axes, depths, colours = curve_panels(ds, titles=band_titles(ds), sharey=True)
    top = float(ds.depth.max())
    for i, ax in enumerate(axes):
        deck_inset(ax, ds, i)
        near = float(ds.bdpd_zone_peak.isel(panel=i).sel(depth=top)) * MM
        span = float(ds.bdpd_peak.isel(panel=i).sel(depth=top)) * MM
        ax.text(
            0.2,
            0.04,
            f"at {100 * top:g} %: near crack {near:.3f} mm\nover the span {span:.3f} mm",
            transform=ax.transAxes,
            ha="left",
            va="bottom",
            fontsize=6.5,
            bbox=LABEL_BOX,
        )
    return finish(fig, ds, depths, colours)


fig11_draw = fig10_draw


LABEL_BOX = {"facecolor": "white", "alpha": 0.75, "lw": 0, "pad": 0.6}


def _deck(ax: Axes, ds: xr.Dataset) -> tuple[float, float]:
    """Deck outline, mesh lines, crack taper, wheel track and edges; returns (L, B)."""
    span, b = float(ds.attrs["span_m"]), float(ds.attrs["deck_width_m"])
    for x in ds.node_x.values:
        ax.plot([x, x], [0, b], color="0.8", lw=0.4, zorder=1)
    for y in ds.node_y.values:
        ax.plot([0, span], [y, y], color="0.8", lw=0.4, zorder=1)
    x0, x1 = ds.crack_zone.values
    ax.axvspan(x0, x1, color="0.6", alpha=0.25, lw=0, zorder=0)
    ax.axvline(float(ds.attrs["crack_m"]), color="0.3", ls=":", lw=1.0)
    track = float(ds.attrs["track_m"])
    ax.plot([0, span], [track, track], color="k", lw=1.6, zorder=4)
    ax.annotate(
        "",
        xy=(0.22 * span, track),
        xytext=(0.04 * span, track),
        arrowprops={"arrowstyle": "->", "lw": 1.2},
        zorder=5,
    )
    ax.text(
        0.01 * span,
        track - 0.02 * b,
        f"wheel track y = {ds.attrs['track_fraction']:g} B = {track:.2f} m",
        fontsize=6.5,
        va="top",
        zorder=7,
        bbox=LABEL_BOX,
    )
    ax.text(
        x1 + 0.01 * span,
        -0.02 * b,
        f"crack at {ds.attrs['crack_m']:g} m,\ntaper ±1.5 H (grey)",
        fontsize=6,
        va="top",
    )
    ax.set_xlim(0, span)
    ax.set_ylim(-0.16 * b, 1.12 * b)
    ax.set_xlabel("x along the bridge [m]")
    ax.set_ylabel("y across the deck [m]")
    ax.grid(False)
    for y, text in (
        (0.0, "edge y = 0: our strips (third-K, tenth-K) counted from here"),
        (b, "edge y = B: the paper's first strip (our reading)"),
    ):
        ax.text(
            0.01 * span,
            y - 0.02 * b if y == 0 else y + 0.02 * b,
            text,
            fontsize=6,
            va="top" if y == 0 else "bottom",
            color="C0",
        )
    return span, b


def fig08_draw(ds: xr.Dataset) -> Figure:
    """Fig. 8: plan of the deck with (a) the thirds and (b) the tenths and the B/30
    strip, each named by the code (``third-K``, from y = 0) and by the paper under our
    reading (from y = B)."""
    fig, (ax, bx) = panels(2, width=5.0, height=3.4)
    strips = [str(s) for s in ds.strip.values]
    for axis, kind in ((ax, "third"), (bx, "tenth")):
        span, b = _deck(axis, ds)
        chosen = [s for s in strips if s.startswith(kind + "-")]
        for j, s in enumerate(chosen):
            y0, y1 = ds.band.sel(strip=s).values
            axis.axhspan(y0, y1, color=f"C{1 + j % 3}", alpha=0.18, lw=0)
            name = str(ds.paper_name.sel(strip=s).values)
            label = f"{s} = paper's {name}" if kind == "third" else f"{s}: {name}"
            axis.text(
                0.3 * span,
                0.5 * (y0 + y1),
                label,
                fontsize=6.5 if kind == "third" else 5.5,
                va="center",
                zorder=6,
                bbox=LABEL_BOX,
            )
    if "thirtieth-30" in strips:
        y0, y1 = ds.band.sel(strip="thirtieth-30").values
        bx.axhspan(y0, y1, xmin=0.6, xmax=0.8, color="C4", alpha=0.8, lw=0)
        bx.text(
            0.81 * span,
            y0,
            "thirtieth-30 (B/30, Fig. 12 variant)",
            fontsize=5.5,
            va="bottom",
            color="C4",
        )
    ex, ey = ds.attrs["elements_x"], ds.attrs["elements_y"]
    ax.set_title(f"(a) thirds of B; mesh {ex} × {ey} elements", loc="left")
    bx.set_title("(b) tenths of B and the B/30 strip", loc="left")
    fig.suptitle(
        f"Fig. {ds.attrs['paper_figure']} (regenerated): {ds.attrs['title']} "
        f"({span:g} m, B = {b:.2f} m)",
        fontsize=10,
    )
    return fig
