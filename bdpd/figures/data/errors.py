"""Data of the figures of measurement and model errors: BDPD from noisy signals
(Fig. 12, studies ``paper_noise_beam`` and ``paper_noise_plate``) and with the truck
properties of the inversion perturbed (Fig. 14, ``truck_error`` at the depths of
``beam_damage``)."""

import json

import numpy as np
import xarray as xr

from bdpd.figures.data.common import (
    QUANTILES,
    FigureSources,
    base_scenario,
    cf_attrs,
    curves,
    depth_levels,
    figure_attrs,
    levels,
    paper_band_name,
    realisations,
    row_scenario,
    with_depth,
)
from bdpd.figures.registry import FIGURES
from bdpd.study import factor_names

FIG12_READINGS = {
    "third-3": "the text's reading",
    "tenth-10": "paper",
    "thirtieth-30": "variant: caption read literally",
}
"""How each plate band of Fig. 12 reads the paper. The caption of panel (b) says
"damage width equal to '1/30B' at first one-third"; the text (§6) studies only B, B/3
and B/10 damage, and panel (c) ("'1/10B' at first one tenth") repeats Fig. 11a, so
panel (b) is read as Fig. 10a's B/3 crack over the first third (``third-3``, a
"1/3B" misprinted "1/30B"); the literal caption, a B/30 strip at the start of the
first third (``thirtieth-30``, at the far edge y = B), is kept as a labelled variant."""
FIG12_PAPER_PANELS = ("third-3", "tenth-10")
"""The bands of the paper's panels (b) and (c) under the text's reading."""


def fig12_widths(widths) -> list[str]:
    """The plate bands of Fig. 12 in panel order: the paper's panels (b) ``third-3``
    and (c) ``tenth-10`` first, then any other band of the study (the variants)."""
    widths = [str(w) for w in widths]
    first = [w for w in FIG12_PAPER_PANELS if w in widths]
    return first + [w for w in widths if w not in first]


def fig12_data(src: FigureSources) -> xr.Dataset:
    """Fig. 12 a-d: noisy signals; (a) the beam study, (b)-(d) the plate bands of
    ``paper_noise_third`` (B/3, the text's reading of panel b) and
    ``paper_noise_plate`` (B/10 of panel c, and the B/30 variant), see
    :data:`FIG12_READINGS`.

    Per depth: the first replicate (the realisation shown, as in the paper) and the
    5-95 % band over all replicates, with the noise-free truth.
    """
    beam_study = src.studies["paper_noise_beam"]
    beam = curves(src.inputs["beam"], beam_study, src.defaults, [{}], ["10 m beam"])
    plates = {}  # band -> its curves, from either plate study
    for key, role in (("plate", "paper_noise_plate"), ("third", "paper_noise_third")):
        study = src.studies[role]
        bands = levels(study, "damage.width") or [
            base_scenario(study, src.defaults)["damage"]["width"]
        ]
        for w in map(str, bands):
            plates[w] = curves(
                src.inputs[key],
                study,
                src.defaults,
                [{"damage.width": w}],
                [f"plate, {w}"],
            )
    widths = fig12_widths(plates)
    plate = xr.concat([plates[w] for w in widths], dim="panel", join="outer")
    ds = xr.concat([beam, plate], dim="panel", join="outer")
    ds["count"] = ds["count"].fillna(0).astype(int)
    ds.attrs = {}
    ds.attrs.update(figure_attrs(FIGURES["fig12"], src))
    snr = {
        n: base_scenario(src.studies[n], src.defaults)["measurement"]["snr_db"]
        for n in ("paper_noise_beam", "paper_noise_plate", "paper_noise_third")
    }
    ds.attrs["snr_db"] = json.dumps(snr)
    ds.attrs["damage_at"] = float(
        base_scenario(beam_study, src.defaults)["damage"]["at"]
    )
    ds.attrs["readings"] = (
        "panel b: B/3 over the first third (third-3), the text's reading of the "
        "caption's '1/30B at first one-third'; the last panel, thirtieth-30, reads the "
        "caption literally (a variant)"
    )
    ds["paper_name"] = (
        "panel",
        ["1-D beam"] + [paper_band_name(w) for w in widths],
    )
    ds["reading"] = ("panel", ["paper"] + [FIG12_READINGS.get(w, "") for w in widths])
    # noise-induced spread relative to the signal, per panel and depth
    spread = (
        ds.bdpd_quantile.sel(quantile=0.95) - ds.bdpd_quantile.sel(quantile=0.05)
    ).max("x", skipna=True)
    ds["band_width"] = spread.assign_attrs(
        cf_attrs("m", "max over x of the 5-95 % band width", allow_missing=1)
    )
    ds["true_peak"] = (
        np.abs(ds.bdpd_true)
        .max("x", skipna=True)
        .assign_attrs(cf_attrs("m", "max |true BDPD|", allow_missing=1))
    )
    return ds


def fig14_data(src: FigureSources) -> xr.Dataset:
    """Fig. 14: (a) the first truck of ``truck_error`` at every depth of
    ``beam_damage`` (the paper's single corrupted truck), with the exact model; (b) the
    5-95 % band over all the study's trucks at its own crack depth.
    """
    name = src.names["truck_error"]
    study, samples = src.studies["truck_error"], src.inputs["truck"]
    base = base_scenario(study, src.defaults)
    depths = [d for d in depth_levels(src.studies["beam_damage"], base) if d > 0]
    factors = factor_names(study)
    corrupted = row_scenario(base, study, samples, 0)
    exact = row_scenario(base, study, samples, 0)
    for p in factors:
        sec, key = p.split(".")
        if sec == "inversion":
            exact[sec][key] = 1.0
    pairs = [(with_depth(s, d), 0) for s in (corrupted, exact) for d in depths]
    both = realisations(name, study, src.defaults, samples, seed=src.seed, pairs=pairs)
    real, ref = both[: len(depths)], both[len(depths) :]
    ok = samples.failed.values == 0
    trucks = samples.bdpd.values[ok]
    study_depth = float(base["damage"]["depth"])
    span = float(base["bridge"]["span"])
    x_rel = samples.x.values
    ds = xr.Dataset(
        {
            "bdpd": (
                ("depth", "x"),
                np.array([r.bdpd for r in real]),
                cf_attrs("m", "BDPD with the first truck's inversion model"),
            ),
            "bdpd_exact": (
                ("depth", "x"),
                np.array([r.bdpd for r in ref]),
                cf_attrs("m", "BDPD with the exact inversion model"),
            ),
            "band": (
                ("quantile", "x"),
                np.quantile(trucks, QUANTILES, axis=0),
                cf_attrs(
                    "m",
                    f"quantiles of BDPD over the study's trucks, depth {study_depth:g}",
                ),
            ),
            "band_sample0": (
                "x",
                samples.bdpd.values[0],
                cf_attrs("m", "BDPD of the first truck at the study's depth"),
            ),
            "band_true": (
                "x",
                samples.bdpd_true.values[0],
                cf_attrs("m", "true difference of bridge displacement, study depth"),
            ),
            "multiplier": (
                "property",
                np.array([float(samples[p].values[0]) for p in factors]),
                cf_attrs("1", "multipliers of the first truck's inversion model"),
            ),
        },
        coords={
            "depth": ("depth", depths, cf_attrs("1", "crack depth fraction of H")),
            "quantile": ("quantile", QUANTILES),
            "x": ("x", x_rel * span, cf_attrs("m", "position along the bridge")),
            "property": ("property", [p.split(".")[1] for p in factors]),
        },
    )
    ds.attrs.update(figure_attrs(FIGURES["fig14"], src))
    rel = np.abs(ds.bdpd - ds.bdpd_exact).max("x") / np.abs(ds.bdpd_exact).max("x")
    ds["relative_error"] = rel.assign_attrs(
        cf_attrs("1", "max |BDPD - exact| / max |exact| of the first truck")
    )
    ds.attrs.update(
        {
            "span": span,
            "study_depth": study_depth,
            "trucks": int(ok.sum()),
            "damage_at": float(base["damage"]["at"]),
            "band_rel_halfwidth": float(
                0.5
                * np.max(ds.band.sel(quantile=0.95) - ds.band.sel(quantile=0.05))
                / np.max(np.abs(ds.band_true))
            ),
        }
    )
    return ds
