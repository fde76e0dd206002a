"""Figures of a campaign (``campaign.nc`` of :mod:`bdpd.campaign`), PNG.

Four figures: every pass's apparent profile along the road (coloured by state), the
mean apparent profile per state, the BDPD of each state against the reference
state with the band of the simulated healthy campaigns when the campaign was
calibrated, and the approach profiles of every pass before and after the alignment
(registration, issue 18). Multi-axle campaigns draw the first contact's profiles and the
axle-averaged BDPD.
"""

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

DPI = 150
FIGURES = ("passes", "means", "bdpd", "alignment")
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
    if "alignment" in outputs:
        written.append(
            _save(_alignment_figure(ds, colours, span), outputs["alignment"])
        )
    return written


def _alignment_figure(ds: xr.Dataset, colours: dict, span: float):
    """Every pass's AP (first contact, drift removed) at its declared positions and
    after the alignment; without alignment both panels are the declared ones.

    The drift (fitted after the alignment, on the reference's positions) is removed
    from the declared curve at the same samples, ``u = (x - shift) / scale``, so the
    two panels differ only by where the samples are placed.
    """
    x = ds.x_road.values
    after = _first_contact(ds.apparent_profile).values
    if "declared_apparent_profile" in ds:
        drift = _first_contact(ds.drift).values
        before = np.empty_like(after)
        for i in range(after.shape[0]):
            u = (x - float(ds["shift"][i])) / float(ds["scale"][i])
            inside = (u >= x[0]) & (u <= x[-1])
            before[i] = np.where(
                inside,
                ds.declared_apparent_profile.values[i] - np.interp(u, x, drift[i]),
                np.nan,
            )
        method = "approach"
    else:
        before, method = after, "none"
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True, sharey=True)
    for ax, values, title in (
        (axes[0], before, "declared positions"),
        (axes[1], after, f"after alignment (method: {method})"),
    ):
        seen = set()
        for i, st in enumerate(ds.pass_state.values):
            label = None if st in seen else str(st)
            seen.add(st)
            ax.plot(x, 1e3 * values[i], color=colours[st], lw=0.6, label=label)
        ax.axvspan(0, span, color="0.9", zorder=0)
        ax.set(ylabel="AP, drift removed [mm]", title=title)
    axes[1].set(xlabel="x from the bridge start [m] (reference pass)")
    axes[0].legend(title="state", fontsize=8)
    return fig


def main(path: str, out_dir: str) -> list[str]:
    with xr.open_dataset(path) as ds:
        return draw_campaign(
            ds.load(), outputs={k: f"{out_dir}/{k}.png" for k in FIGURES}
        )


__all__ = ["FIGURES", "draw_campaign"]
