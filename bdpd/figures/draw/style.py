"""Style and layout shared by the paper figures (drawing code).

The conventions of every figure: x is the position along the bridge [m] from the
support the vehicle enters by; BDPD = AP(damaged) - AP(healthy), drawn in mm; one line
per crack depth (fraction of the section depth H, shown in %) in a sequential palette;
panels (a)-(c) as in the paper; the crack position dotted. Monte Carlo bands
(Figs. 12, 14, 17) are 5-95 % quantile bands drawn by :func:`band` and
:func:`band_panel`.
"""

import os
from collections.abc import Iterable, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

DPI = 300
"""Resolution of the PNG files [dots per inch] (print)."""

PANEL_LETTERS = "abcdefghij"

MM = 1e3
"""Metres to millimetres: every length on a figure's y axis is drawn in mm."""

BDPD_LABEL = "BDPD, positive up\n(softer bridge: < 0) [mm]"
"""y label of every BDPD axis: the sign convention (vertical positive up, so the
quasi-static part of a softer bridge's BDPD = AP(damaged) - AP(healthy) is negative)."""

RC_PARAMS = {
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 7.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "svg.fonttype": "none",
}
"""matplotlib settings of the paper figures."""


def depth_colours(depths: Sequence[float]) -> list:
    """Sequential palette over crack depths (light = shallow, dark = deep)."""
    cmap = matplotlib.colormaps["magma_r"]
    d = np.asarray(depths, dtype=float)
    lo, hi = (float(d.min()), float(d.max())) if d.size else (0.0, 1.0)
    t = (d - lo) / (hi - lo) if hi > lo else np.full(d.shape, 0.6)
    return [cmap(0.2 + 0.65 * v) for v in t]


def pct(d: float) -> str:
    """A fraction as a percentage label (0.25 -> "25 %")."""
    return f"{100 * float(d):g} %"


def panels(
    n: int, *, width: float = 3.6, height: float = 3.0, sharey: bool = False
) -> tuple[Figure, list[Axes]]:
    """A figure with ``n`` panels in a row, ``width`` x ``height`` inches each."""
    plt.rcParams.update(RC_PARAMS)
    fig, axes = plt.subplots(
        1,
        n,
        figsize=(width * n + 1.4, height),
        squeeze=False,
        sharey=sharey,
        layout="constrained",
    )
    return fig, list(axes[0])


def crack(ax: Axes, x: float) -> None:
    """The crack position ``x`` [m], dotted."""
    ax.axvline(x, color="0.4", ls=":", lw=0.9, zorder=0)


def along_bridge(ax: Axes, ds: xr.Dataset, span: float, *, ylabel: str | None = None):
    """An axis over the bridge [0, ``span``] m with the crack (``attrs["damage_at"]``
    of ``ds``, a fraction of the span), and the y label ``ylabel`` if given."""
    crack(ax, ds.attrs.get("damage_at", 0.7) * span)
    ax.set_xlim(0, span)
    ax.set_xlabel("x along the bridge [m]")
    if ylabel is not None:
        ax.set_ylabel(ylabel)


def depth_legend(
    fig: Figure,
    depths: Sequence[float],
    colours: Sequence,
    *,
    extra: Iterable[tuple[object, str]] = (),
) -> None:
    """Legend of the crack depths (and ``extra`` (handle, label) pairs), outside."""
    extra = list(extra)
    handles = [Line2D([], [], color=c, lw=1.6) for c in colours] + [h for h, _ in extra]
    labels = [pct(d) for d in depths] + [lab for _, lab in extra]
    fig.legend(
        handles,
        labels,
        title="crack depth",
        loc="outside right center",
        frameon=False,
    )


def dashed(label: str, *, color: str = "0.3", lw: float = 0.7) -> tuple[Line2D, str]:
    """A dashed-line legend entry: (handle, label) for :func:`depth_legend`."""
    return Line2D([], [], color=color, lw=lw, ls="--"), label


def title(fig: Figure, ds: xr.Dataset) -> None:
    """The figure's title: the paper's figure number and what it shows."""
    fig.suptitle(
        f"Fig. {ds.attrs['paper_figure']} (regenerated): {ds.attrs['title']}",
        fontsize=10,
    )


def depth_lines(
    ax: Axes, ds: xr.Dataset, name: str, *, lw: float, reference: str | None = None
) -> tuple[list[float], list]:
    """A line per crack depth of ``ds[name]`` [m] over ``ds.x``, in mm, each with
    ``ds[reference]`` dashed in the same colour; returns (depths, colours)."""
    depths = list(ds.depth.values)
    colours = depth_colours(depths)
    x = ds.x.values
    for d, c in zip(depths, colours, strict=True):
        ax.plot(x, ds[name].sel(depth=d).values * MM, color=c, lw=lw)
        if reference is not None:
            ax.plot(x, ds[reference].sel(depth=d).values * MM, color=c, lw=0.7, ls="--")
    return depths, colours


def finish(
    fig: Figure,
    ds: xr.Dataset,
    depths: Sequence[float],
    colours: Sequence,
    *,
    extra: Iterable[tuple[object, str]] = (),
) -> Figure:
    """Add the depth legend (with ``extra`` entries) and the title; return ``fig``."""
    depth_legend(fig, depths, colours, extra=extra)
    title(fig, ds)
    return fig


def band(
    ax: Axes,
    x: np.ndarray,
    quantiles: xr.DataArray,
    *,
    color,
    alpha: float,
    label: str | None = None,
) -> None:
    """The 5-95 % band of ``quantiles`` [m] (dimension ``quantile``), in mm."""
    lo = quantiles.sel(quantile=0.05).values * MM
    hi = quantiles.sel(quantile=0.95).values * MM
    ax.fill_between(x, lo, hi, color=color, alpha=alpha, lw=0, label=label)


def band_panel(ax: Axes, ds: xr.Dataset, *, count: int, what: str) -> None:
    """Panel (b) of Figs. 14 and 17: the 5-95 % band and median of BDPD over the
    study's ``count`` ``what`` (trucks, pairs) at its crack depth (``ds.band``)."""
    x = ds.x.values
    band(ax, x, ds.band, color="C0", alpha=0.3, label=f"5–95 % of {what}")
    ax.plot(
        x, ds.band.sel(quantile=0.5).values * MM, color="C0", lw=1.0, label="median"
    )
    ax.set_title(
        f"(b) {count} {what}, {pct(ds.attrs['study_depth'])} crack", loc="left"
    )


def curve_panels(
    ds: xr.Dataset,
    *,
    titles: Sequence[str],
    with_band: bool = False,
    sharey: bool = False,
):
    """One panel of BDPD curves per ``panel`` of ``ds`` (Figs. 7, 9-12), a line per
    crack depth > 0; with ``with_band``, also each depth's Monte Carlo band and its
    noise-free truth (dashed); with ``sharey``, one y scale for all panels. Returns
    (figure, axes, depths, colours)."""
    depths = [d for d in ds.depth.values if d > 0]
    colours = depth_colours(depths)
    fig, axes = panels(ds.sizes["panel"], sharey=sharey)
    for i, ax in enumerate(axes):
        x = ds.position.isel(panel=i).values
        for d, c in zip(depths, colours, strict=True):
            sel = ds.sel(depth=d).isel(panel=i)
            if not np.isfinite(sel.bdpd.values).any():
                continue
            if with_band:
                band(ax, x, sel.bdpd_quantile, color=c, alpha=0.15)
                ax.plot(x, sel.bdpd_true.values * MM, color=c, lw=0.7, ls="--")
            ax.plot(x, sel.bdpd.values * MM, color=c, lw=1.2)
        along_bridge(ax, ds, float(ds.span.values[i]), ylabel=BDPD_LABEL)
        ax.set_title(f"({PANEL_LETTERS[i]}) {titles[i]}", loc="left")
    return fig, axes, depths, colours


def save_figure(
    fig: Figure,
    png: str | os.PathLike | None,
    svg: str | os.PathLike | None = None,
    *,
    dpi: int = DPI,
) -> list[str]:
    """Write ``fig`` to ``png`` (at ``dpi``) and ``svg`` atomically, then close it."""
    written = []
    for path, kw in ((png, {"dpi": dpi}), (svg, {})):
        if path is None:
            continue
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
        fig.savefig(tmp, bbox_inches="tight", **kw)
        os.replace(tmp, path)
        written.append(str(path))
    plt.close(fig)
    return written
