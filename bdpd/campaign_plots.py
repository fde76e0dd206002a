"""Figures of a campaign (``campaign.nc`` of :mod:`bdpd.campaign`), PNG.

Three figures: every pass's apparent profile along the road (coloured by state), the
mean apparent profile per state, and the BDPD of each state against the reference
state with the band of the simulated healthy campaigns when the campaign was
calibrated. Multi-axle campaigns draw the first contact's profiles and the
axle-averaged BDPD.
"""

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import xarray as xr  # noqa: E402

DPI = 150
FIGURES = ("passes", "means", "bdpd")
"""Output keys of :func:`draw_campaign`."""


def _save(fig, path) -> str:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
    return str(path)


def _first_contact(da: xr.DataArray) -> xr.DataArray:
    return da.isel(axle=0) if "axle" in da.dims else da


def draw_campaign(ds: xr.Dataset, *, outputs: dict) -> list[str]:
    """Draw the figures named in ``outputs`` (keys :data:`FIGURES`) -> paths written."""
    colours = {s: f"C{i}" for i, s in enumerate(ds.state.values)}
    written = []
    span = float(ds.attrs["span"])
    if "passes" in outputs:
        fig, ax = plt.subplots(figsize=(8, 3.5))
        ap = _first_contact(ds.apparent_profile)
        seen = set()
        for i, st in enumerate(ds.pass_state.values):
            label = None if st in seen else str(st)
            seen.add(st)
            ax.plot(
                ds.x_road, 1e3 * ap.values[i], color=colours[st], lw=0.7, label=label
            )
        ax.axvspan(0, span, color="0.9", zorder=0)
        ax.set(xlabel="x from the bridge start [m]", ylabel="apparent profile [mm]")
        ax.legend(title="state", fontsize=8)
        written.append(_save(fig, outputs["passes"]))
    if "means" in outputs:
        fig, ax = plt.subplots(figsize=(8, 3.5))
        mean = _first_contact(ds.mean_apparent_profile)
        for j, st in enumerate(ds.state.values):
            ax.plot(ds.x_road, 1e3 * mean.values[j], color=colours[st], label=str(st))
        ax.axvspan(0, span, color="0.9", zorder=0)
        ax.set(
            xlabel="x from the bridge start [m]", ylabel="mean apparent profile [mm]"
        )
        ax.legend(title="state", fontsize=8)
        written.append(_save(fig, outputs["means"]))
    if "bdpd" in outputs:
        fig, ax = plt.subplots(figsize=(6, 3.5))
        for j, st in enumerate(ds.state.values):
            if j == 0:
                continue
            if "healthy_band" in ds:
                lo, hi = 1e3 * ds.healthy_band.values[:, j]
                ax.fill_between(ds.x, lo, hi, color=colours[st], alpha=0.2, lw=0)
            label = str(st)
            if "p_value" in ds:
                label += f" (p = {float(ds.p_value[j]):.3g})"
            ax.plot(ds.x, 1e3 * ds.bdpd.values[j], color=colours[st], label=label)
        ax.axhline(0, color="0.5", lw=0.5)
        ax.set(
            xlabel="x from the bridge start [m]",
            ylabel=f"BDPD vs {ds.attrs['reference_state']} [mm]",
            xlim=(0, span),
        )
        if len(ds.state) > 1:
            ax.legend(fontsize=8)
        written.append(_save(fig, outputs["bdpd"]))
    return written


def main(path: str, out_dir: str) -> list[str]:
    with xr.open_dataset(path) as ds:
        return draw_campaign(
            ds.load(), outputs={k: f"{out_dir}/{k}.png" for k in FIGURES}
        )


__all__ = ["FIGURES", "draw_campaign"]
