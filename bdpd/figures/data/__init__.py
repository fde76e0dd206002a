"""The plotted arrays of each paper figure (simulation code: reruns the ``.nc`` job).

:func:`figure_data` returns the dataset of one figure; :func:`write_figure_data` opens
its inputs and writes ``results/paper/figNN.nc`` (the workflow's data job). The data
functions, one per figure and grouped by theme (:mod:`~bdpd.figures.data.beam`,
:mod:`~bdpd.figures.data.plate`, :mod:`~bdpd.figures.data.errors`,
:mod:`~bdpd.figures.data.wander`), take a :class:`FigureSources` and use the public
pass and pair API (:func:`bdpd.scenario.scenario_pass`, :func:`bdpd.scenario.run_pair`)
on the study's own scenario, carpet and seeds.
"""

import os
from collections.abc import Callable, Mapping
from pathlib import Path

import xarray as xr

from bdpd.figures.data import beam, errors, plate, wander
from bdpd.figures.data.common import FigureSources, paper_band_name
from bdpd.figures.registry import figure_spec, study_name
from bdpd.io import write_netcdf
from bdpd.study import open_dataset

DATA: dict[str, Callable[[FigureSources], xr.Dataset]] = {
    "fig05": beam.fig05_data,
    "fig07": beam.fig07_data,
    "fig08": plate.fig08_data,
    "fig09": plate.fig09_data,
    "fig10": plate.fig10_data,
    "fig11": plate.fig11_data,
    "fig12": errors.fig12_data,
    "fig13": beam.fig13_data,
    "fig14": errors.fig14_data,
    "fig15": wander.fig15_data,
    "fig16": wander.fig16_data,
    "fig17": wander.fig17_data,
}
"""Data function of each figure of :data:`bdpd.figures.FIGURES`."""


def figure_data(
    figure: str,
    inputs: Mapping[str, xr.Dataset],
    studies: Mapping[str, Mapping],
    defaults: Mapping,
    *,
    seed: int,
) -> xr.Dataset:
    """The plotted arrays of ``figure`` (SI units, CF ``units``/``long_name``).

    Parameters
    ----------
    figure : str
        Figure id (``fig07``), a key of :data:`bdpd.figures.FIGURES`.
    inputs : mapping of str to xarray.Dataset
        The figure's input files opened, by the keys of its ``inputs``.
    studies : mapping of str to mapping
        Validated study definitions by config name; each role of the figure
        (:attr:`FigureSpec.uses`) is found by :func:`bdpd.figures.study_name`.
    defaults : mapping
        The config's scenario defaults.
    seed : int
        The config's root seed.

    Raises
    ------
    ValueError
        For an unknown figure, or one whose studies the config does not define.
    """
    spec = figure_spec(figure)
    names = {role: study_name(role, studies) for role in spec.uses}
    missing = [role for role, name in names.items() if name is None]
    if missing:
        raise ValueError(
            f"{figure} is drawn from the stud(y/ies) {', '.join(missing)}, "
            "which the config does not define"
        )
    src = FigureSources(
        inputs=inputs,
        studies={role: studies[name] for role, name in names.items()},
        names=names,
        defaults=defaults,
        seed=seed,
    )
    return DATA[figure](src)


def write_figure_data(
    figure: str,
    inputs: Mapping[str, str | os.PathLike],
    studies: Mapping[str, Mapping],
    defaults: Mapping,
    *,
    seed: int,
    nc: str | os.PathLike,
    log: Callable[[str], None] = print,
) -> Path:
    """Open a figure's input files, compute its data and write them to ``nc``."""
    data = {k: open_dataset(p) for k, p in inputs.items()}
    log(f"{figure}: inputs {', '.join(f'{k}={p}' for k, p in inputs.items())}")
    ds = figure_data(figure, data, studies, defaults, seed=seed)
    path = write_netcdf(ds, nc)
    log(f"{figure}: wrote {nc} ({', '.join(ds.data_vars)})")
    return path


__all__ = [
    "DATA",
    "FigureSources",
    "figure_data",
    "paper_band_name",
    "write_figure_data",
]
