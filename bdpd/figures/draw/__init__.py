"""Drawing of the paper figures from their netCDF data alone (drawing code).

:func:`draw` turns a figure dataset (``results/paper/figNN.nc``) into a matplotlib
figure; :func:`redraw` writes its PNG (print resolution, :data:`DPI`) and SVG — the
workflow's drawing job and ``python -m bdpd.figures``. Nothing here simulates: this
package is hashed apart from the data code (:data:`bdpd.pipeline.versions.
DRAWING_CODE`), so re-styling a figure reruns its drawing job only.
"""

import os
from collections.abc import Callable

import xarray as xr
from matplotlib.figure import Figure

from bdpd.figures.draw import beam, errors, plate, wander
from bdpd.figures.draw.style import DPI, save_figure

DRAW: dict[str, Callable[[xr.Dataset], Figure]] = {
    "fig05": beam.fig05_draw,
    "fig07": beam.fig07_draw,
    "fig08": plate.fig08_draw,
    "fig09": plate.fig09_draw,
    "fig10": plate.fig10_draw,
    "fig11": plate.fig11_draw,
    "fig12": errors.fig12_draw,
    "fig13": beam.fig13_draw,
    "fig14": errors.fig14_draw,
    "fig15": wander.fig15_draw,
    "fig16": wander.fig16_draw,
    "fig17": wander.fig17_draw,
}
"""Drawing function of each figure of :data:`bdpd.figures.FIGURES`."""


def draw(ds: xr.Dataset) -> Figure:
    """The matplotlib Figure of a figure dataset (``attrs["figure"]`` says which).

    Raises
    ------
    ValueError
        If ``ds`` is not the dataset of a paper figure.
    """
    figure = ds.attrs.get("figure")
    if figure not in DRAW:
        raise ValueError(f"not a paper-figure dataset (attrs['figure'] = {figure!r})")
    return DRAW[figure](ds)


def redraw(
    nc: str | os.PathLike,
    png: str | os.PathLike,
    svg: str | os.PathLike | None = None,
    *,
    dpi: int = DPI,
    colours: int | None = None,
) -> list[str]:
    """Draw a figure from its netCDF file alone; returns the paths written.

    Parameters
    ----------
    nc : path
        ``results/paper/figNN.nc``.
    png, svg : path
        The PNG (or any format matplotlib writes, by its suffix) and optional SVG.
    dpi : int
        Resolution of ``png`` [dots per inch].
    colours : int, optional
        Quantise the PNG to that many palette colours (small copies for the
        documentation, docs/figures/).
    """
    with xr.open_dataset(nc, engine="netcdf4") as ds:
        figure = draw(ds.load())
    written = save_figure(figure, png, svg, dpi=dpi)
    if colours is not None:
        from PIL import Image

        with Image.open(png) as img:
            small = img.convert("RGB").quantize(colors=int(colours))
        small.save(png, optimize=True)
    return written


__all__ = ["DPI", "DRAW", "draw", "redraw"]
