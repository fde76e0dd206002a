"""Figures of the studies (seaborn / matplotlib, PNG).

Each ``draw_*`` function takes a dataset written by :mod:`bdpd.study`, the study
definition, and a mapping of output names to paths, and returns the paths written.
Images are saved under a temporary name and renamed (no half-written PNG).
"""

import os
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import seaborn as sns  # noqa: E402
import xarray as xr  # noqa: E402

DPI = 150
LABELS = {
    "bdpd_peak": "peak |BDPD| [mm]",
    "bdpd_at_damage": "BDPD at the crack [mm]",
    "bdpd_rms": "rms BDPD [mm]",
    "bdpd_error": "max |BDPD − truth| [mm]",
    "ishigami": "Ishigami f",
}
SCALE = {"ishigami": 1.0}
INDEX_WORDS = {
    "bdpd_peak": "peak |BDPD|",
    "matched": "matched-filter amplitude",
}
"""Damage indices of a detection study (:data:`bdpd.detection.INDICES`) in words."""


def _index_words(index) -> str:
    return INDEX_WORDS.get(str(index), str(index))


def _save(fig, path) -> str:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
    return str(path)


def _scale(name: str) -> float:
    return SCALE.get(name, 1e3)  # metres -> millimetres


def draw_sobol(ds: xr.Dataset, *, study=None, outputs: Mapping[str, str]) -> list[str]:
    """Bars of S1 and ST with 95 % CIs per output, and their convergence with N."""
    sns.set_theme(style="whitegrid")
    written = []
    outs = list(ds.output.values)
    full = ds.isel(n_base=-1)
    fig, axes = plt.subplots(
        1, len(outs), figsize=(4.5 * len(outs), 3.8), squeeze=False
    )
    factors = list(ds.factor.values)
    x = np.arange(len(factors))
    for ax, o in zip(axes[0], outs, strict=True):
        d = full.sel(output=o)
        ax.bar(x - 0.2, d.S1, 0.4, yerr=d.S1_conf, capsize=3, label="S1 (first order)")
        ax.bar(x + 0.2, d.ST, 0.4, yerr=d.ST_conf, capsize=3, label="ST (total)")
        ax.set_xticks(x, factors, rotation=45, ha="right")
        ax.set_title(o)
        ax.set_ylabel("Sobol index [-]")
        ax.axhline(0, color="k", lw=0.8)
    axes[0][0].legend()
    fig.suptitle(
        f"Sobol indices, N = {int(full.n_base)} ({int(full.evaluations)} evaluations)"
    )
    written.append(_save(fig, outputs["indices"]))

    fig, axes = plt.subplots(
        1, len(outs), figsize=(4.5 * len(outs), 3.8), squeeze=False
    )
    palette = sns.color_palette("tab10", len(factors))
    for ax, o in zip(axes[0], outs, strict=True):
        d = ds.sel(output=o)
        for i, f in enumerate(factors):
            st, conf = d.ST.sel(factor=f), d.ST_conf.sel(factor=f)
            ax.plot(ds.n_base, st, marker="o", color=palette[i], label=f)
            ax.fill_between(
                ds.n_base, st - conf, st + conf, color=palette[i], alpha=0.2
            )
        ax.set_xscale("log", base=2)
        ax.set_xlabel("base sample size N")
        ax.set_ylabel("total index ST [-]")
        ax.set_title(o)
    axes[0][-1].legend(fontsize="small", loc="best")
    written.append(_save(fig, outputs["convergence"]))
    return written


def _levels(samples: xr.Dataset, study: Mapping | None) -> tuple[np.ndarray, list[str]]:
    """Group index of each sample and the group labels (Cartesian levels)."""
    n = samples.sizes["sample"]
    if study and study.get("design") == "cartesian":
        names = list(study["levels"])
        keys = [
            ", ".join(f"{p.split('.')[-1]}={samples[p].values[i]}" for p in names)
            for i in range(n)
        ]
        labels = list(dict.fromkeys(keys))
        return np.array([labels.index(k) for k in keys]), labels
    return np.zeros(n, dtype=int), ["all samples"]


def draw_summary(
    ds: xr.Dataset, *, study=None, outputs: Mapping[str, str]
) -> list[str]:
    """Median and 5-95 % band of each output per level."""
    sns.set_theme(style="whitegrid")
    outs = [
        v[: -len("_quantile")]
        for v in ds.data_vars
        if v.endswith("_quantile") and v != "bdpd_quantile"
    ]
    fig, axes = plt.subplots(
        1, len(outs), figsize=(4.2 * len(outs), 3.6), squeeze=False
    )
    level = np.arange(ds.sizes["level"])
    for ax, o in zip(axes[0], outs, strict=True):
        q = ds[f"{o}_quantile"].values * _scale(o)
        ax.errorbar(
            level,
            q[:, 1],
            yerr=[q[:, 1] - q[:, 0], q[:, 2] - q[:, 1]],
            fmt="o",
            capsize=3,
        )
        ax.set_xlabel("level")
        ax.set_ylabel(LABELS.get(o, o))
    coord_names = [c for c in ds.coords if c not in ("level", "quantile", "x")]
    if coord_names and ds.sizes["level"] <= 40:
        ticks = [", ".join(str(ds[c].values[i]) for c in coord_names) for i in level]
        for ax in axes[0]:
            ax.set_xticks(level, ticks, rotation=90, fontsize="x-small")
            ax.set_xlabel(", ".join(c.split(".")[-1] for c in coord_names))
    fig.suptitle("median and 5–95 % band per level")
    return [_save(fig, outputs["figure"])]


def draw_curves(
    samples: xr.Dataset, *, study=None, outputs: Mapping[str, str]
) -> list[str]:
    """BDPD along the span: median and 5-95 % band per level, truth dashed."""
    sns.set_theme(style="whitegrid")
    group, labels = _levels(samples, study)
    x = samples.x.values
    fig, ax = plt.subplots(figsize=(7, 4.2))
    palette = sns.color_palette("viridis", len(labels))
    for g, label in enumerate(labels):
        c = samples.bdpd.values[group == g] * 1e3
        t = samples.bdpd_true.values[group == g] * 1e3
        if not np.isfinite(c).any():
            continue
        lo, med, hi = np.nanquantile(c, [0.05, 0.5, 0.95], axis=0)
        ax.plot(x, med, color=palette[g], label=label if len(labels) <= 12 else None)
        if c.shape[0] > 1:
            ax.fill_between(x, lo, hi, color=palette[g], alpha=0.25)
        ax.plot(x, np.nanmedian(t, axis=0), color=palette[g], ls="--", lw=0.8)
    ax.set_xlabel("position along the span x / L [-]")
    ax.set_ylabel("BDPD [mm]")
    if len(labels) <= 12:
        ax.legend(fontsize="x-small", ncol=2)
    return [_save(fig, outputs["figure"])]


def draw_scatter(
    samples: xr.Dataset, *, study=None, outputs: Mapping[str, str]
) -> list[str]:
    """Each output against each factor, one point per sample."""
    sns.set_theme(style="whitegrid")
    factors = list(
        study["levels"] if study["design"] == "cartesian" else study["factors"]
    )
    outs = study["outputs"]
    fig, axes = plt.subplots(
        len(outs),
        len(factors),
        figsize=(3.0 * len(factors), 2.6 * len(outs)),
        squeeze=False,
    )
    for i, o in enumerate(outs):
        y = samples[o].values * _scale(o)
        for j, f in enumerate(factors):
            ax = axes[i][j]
            xv = samples[f].values
            if xv.dtype.kind in "OUS":
                codes, uniques = np.unique(xv, return_inverse=True)
                ax.scatter(uniques, y, s=4, alpha=0.5)
                ax.set_xticks(range(len(codes)), codes, rotation=45, fontsize="x-small")
            else:
                ax.scatter(xv, y, s=4, alpha=0.5)
            if i == len(outs) - 1:
                ax.set_xlabel(f)
            if j == 0:
                ax.set_ylabel(LABELS.get(o, o), fontsize="small")
    return [_save(fig, outputs["figure"])]


def _detector_title(ds: xr.Dataset, name: str) -> str:
    oracle = "oracle" in ds and int(ds.oracle.sel(detector=name)) == 1
    return f"{name} (ORACLE: true crack and bridge)" if oracle else f"{name} (blind)"


def draw_detection(
    ds: xr.Dataset, *, study=None, outputs: Mapping[str, str]
) -> list[str]:
    """ROC curves, POD vs depth, POD vs passes of every detector; scan localisation."""
    sns.set_theme(style="whitegrid")
    detectors = list(ds["detector"].values)
    depths = ds.depth.values
    passes = ds.passes.values
    far_t = float(ds.attrs["false_alarm_target"])
    written = []
    fig, axes = plt.subplots(
        len(detectors),
        len(passes),
        figsize=(3.2 * len(passes), 3.0 * len(detectors)),
        squeeze=False,
    )
    palette = sns.color_palette("rocket_r", len(depths) + 1)[1:]
    for a, name in enumerate(detectors):
        for b, n in enumerate(passes):
            ax = axes[a][b]
            for c, d in enumerate(depths):
                ax.plot(
                    ds.far,
                    ds.roc.sel(detector=name, passes=n, depth=d),
                    color=palette[c],
                    label=f"{100 * d:.0f} %",
                )
            ax.plot([0, 1], [0, 1], color="0.6", ls=":", lw=0.8)
            ax.set_title(
                f"{_detector_title(ds, name)}, {n} pass(es)", fontsize="x-small"
            )
            ax.set_xlabel("false-alarm rate")
            ax.set_ylabel("probability of detection")
    axes[0][-1].legend(title="crack depth", fontsize="x-small")
    fig.suptitle(
        "Probability of detection against false-alarm rate (ROC),\n"
        "per damage index and number of passes per state"
    )
    fig.tight_layout()
    written.append(_save(fig, outputs["roc"]))
    far = f"{100 * float(ds.attrs['false_alarm_target']):g} %"

    fig, axes = plt.subplots(
        1, len(detectors), figsize=(4.5 * len(detectors), 3.6), squeeze=False
    )
    pal = sns.color_palette("viridis", len(passes))
    for a, name in enumerate(detectors):
        ax = axes[0][a]
        for b, n in enumerate(passes):
            d = ds.sel(detector=name, passes=n)
            far = float(d.false_alarm_rate)
            ax.plot(
                100 * depths,
                d.pod,
                marker="o",
                color=pal[b],
                label=f"{n} (held-out FAR {far:.3f})",
            )
            ax.fill_between(
                100 * depths, d.pod_low, d.pod_high, color=pal[b], alpha=0.2
            )
        ax.axhline(float(ds.attrs["pod_target"]), color="k", ls="--", lw=0.8)
        ax.set_xlabel("crack depth [% of H]")
        ax.set_ylabel(f"POD at {100 * far_t:.0f} % false alarms")
        ax.set_title(_detector_title(ds, name), fontsize="small")
        ax.set_ylim(0, 1.02)
        ax.legend(title="passes per state", fontsize="xx-small")
    written.append(_save(fig, outputs["pod_depth"]))

    fig, axes = plt.subplots(
        1, len(detectors), figsize=(4.5 * len(detectors), 3.6), squeeze=False
    )
    for a, name in enumerate(detectors):
        ax = axes[0][a]
        for c, dep in enumerate(depths):
            d = ds.sel(detector=name, depth=dep)
            ax.plot(
                passes, d.pod, marker="o", color=palette[c], label=f"{100 * dep:.0f} %"
            )
            ax.fill_between(passes, d.pod_low, d.pod_high, color=palette[c], alpha=0.15)
        ax.axhline(float(ds.attrs["pod_target"]), color="k", ls="--", lw=0.8)
        if passes.size > 1:
            ax.set_xscale("log", base=2)
        ax.set_xlabel("passes per state")
        ax.set_ylabel("POD")
        ax.set_title(_detector_title(ds, name), fontsize="small")
        ax.set_ylim(0, 1.02)
    axes[0][-1].legend(title="crack depth", fontsize="x-small")
    fig.suptitle(
        f"Probability of detection against the number of passes per state\n"
        f"(alarm threshold for a {far} false-alarm rate; dashed: target)"
    )
    fig.tight_layout()
    written.append(_save(fig, outputs["pod_passes"]))

    fig, axes = plt.subplots(1, 2, figsize=(10.0, 3.8), squeeze=False)
    if "position_error" not in ds:
        for ax in axes[0]:
            ax.text(0.5, 0.5, "no scan detector in this study", ha="center")
            ax.set_axis_off()
    else:
        for ax, var, label in (
            (axes[0][0], "position_error", "position error |x̂ − x_c| / L"),
            (axes[0][1], "depth_error", "depth error [fraction of H]"),
        ):
            for c, dep in enumerate(depths):
                e = ds[var].sel(depth=dep)
                ax.plot(
                    passes,
                    e.isel(quantile=1),
                    marker="o",
                    color=palette[c],
                    label=f"{100 * dep:.0f} %",
                )
                ax.fill_between(
                    passes,
                    e.isel(quantile=0),
                    e.isel(quantile=2),
                    color=palette[c],
                    alpha=0.15,
                )
            if passes.size > 1:
                ax.set_xscale("log", base=2)
            ax.set_xlabel("passes per state")
            ax.set_ylabel(label)
            ax.set_title("scan (blind): median and 90 % band", fontsize="small")
        axes[0][0].legend(title="crack depth", fontsize="x-small")
    written.append(_save(fig, outputs["localisation"]))
    return written
