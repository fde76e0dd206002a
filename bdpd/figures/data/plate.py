"""Data of the plate figures: BDPD of the full-width crack per span (Fig. 9) and of
cracks over one third (Fig. 10) or one tenth (Fig. 11) of the deck width, from the
study ``paper_plate``."""

import numpy as np
import xarray as xr

from bdpd.beam import table2_section
from bdpd.figures.data.common import (
    FigureSources,
    band_interval,
    base_scenario,
    cf_attrs,
    curves,
    figure_attrs,
    levels,
    paper_band_name,
    peaks,
    pick_span,
    span_levels,
)
from bdpd.figures.registry import FIGURES


def fig09_data(src: FigureSources) -> xr.Dataset:
    """Fig. 9 a-c: BDPD per span of ``paper_plate``, its full-width crack."""
    study = src.studies["paper_plate"]
    spans = span_levels(study, base_scenario(study, src.defaults))
    widths = [str(w) for w in levels(study, "damage.width")]
    if widths and "full" not in widths:
        raise ValueError("fig09: study paper_plate has no damage.width level full")
    ds = curves(
        src.inputs["plate"],
        study,
        src.defaults,
        [{"bridge.span": s, "damage.width": "full"} for s in spans],
        [f"{s:g} m" for s in spans],
    )
    ds.attrs.update(figure_attrs(FIGURES["fig09"], src))
    return peaks(ds)


def band_figure(fig: str, kind: str, src: FigureSources) -> xr.Dataset:
    """Figs. 10/11: BDPD of the ``{kind}-K`` damage bands of ``paper_plate`` on one
    span, with each band's strip [m], its paper name and the BDPD near the crack."""
    study = src.studies["paper_plate"]
    widths = [w for w in levels(study, "damage.width") if str(w).startswith(kind)]
    if not widths:
        raise ValueError(f"{fig}: study paper_plate has no damage.width level {kind}-K")
    base = base_scenario(study, src.defaults)
    span = pick_span(study, base)
    ds = curves(
        src.inputs["plate"],
        study,
        src.defaults,
        [{"damage.width": w, "bridge.span": span} for w in widths],
        [str(w) for w in widths],
    )
    bands = np.array([band_interval(w, span) for w in widths])
    ds["band"] = (
        ("panel", "edge"),
        bands,
        cf_attrs("m", "damaged strip across the deck, from the edge y = 0"),
    )
    ds["paper_name"] = ("panel", [paper_band_name(w) for w in widths])
    ds.attrs.update(figure_attrs(FIGURES[fig], src))
    ds.attrs["deck_width_m"] = table2_section(span).width
    ds.attrs["track_m"] = base["road"]["track"] * table2_section(span).width
    # locality: BDPD near the crack (0.7 L +- 1.5 H) and at the crack
    h = table2_section(span).depth
    at = base["damage"]["at"] * span
    zone = np.abs(ds.position.isel(panel=0) - at) <= 1.5 * h
    near = np.abs(ds.bdpd.where(zone)).max("x", skipna=True)
    ds["bdpd_zone_peak"] = near.assign_attrs(
        cf_attrs("m", "max |BDPD| within 1.5 H of the crack", allow_missing=1)
    )
    return peaks(ds)


def fig10_data(src: FigureSources) -> xr.Dataset:
    """Fig. 10 a-c: the ``third-K`` bands of ``paper_plate`` (10 m), in config order."""
    return band_figure("fig10", "third", src)


def fig11_data(src: FigureSources) -> xr.Dataset:
    """Fig. 11 a-c: the ``tenth-K`` bands of ``paper_plate`` (10 m), in config order."""
    return band_figure("fig11", "tenth", src)


FIG08_BANDS = (
    *(f"third-{k}" for k in (1, 2, 3)),
    *(f"tenth-{k}" for k in range(1, 11)),
    "thirtieth-30",
)
"""The damage strips Fig. 8 shows: the thirds and tenths of Figs. 10-11 and the B/30
strip of Fig. 12's variant."""


def fig08_data(src: FigureSources) -> xr.Dataset:
    """Fig. 8: plan of the 10 m plate deck from the code's own geometry.

    The FE mesh (node lines), the wheel track at ``road.track`` B from the edge y = 0,
    the crack at ``damage.at`` L with its taper (1.5 H each side), and every strip of
    :data:`FIG08_BANDS` with our name (counted from y = 0, as :func:`bdpd.plate.
    plate_damage` does) and the paper's name under our reading (counted from y = B,
    :func:`paper_band_name`): the numbering question in one picture.
    """
    from bdpd.damage import sinha_crack
    from bdpd.scenario import bridge_fe

    study = src.studies["paper_plate"]
    base = base_scenario(study, src.defaults)
    span = pick_span(study, base)
    s = {k: dict(v) for k, v in base.items()}
    s["bridge"]["span"] = span
    fe = bridge_fe(s, damaged=False)  # the plate model the studies build
    nodes = fe.node_coordinates
    section = table2_section(span)
    crack = sinha_crack(
        0.5, span=span, section_depth=section.depth, at=base["damage"]["at"]
    )
    bands = np.array([band_interval(w, span) for w in FIG08_BANDS])
    ds = xr.Dataset(
        {
            "node_x": ("node_x", np.unique(nodes[:, 0]), cf_attrs("m", "mesh lines x")),
            "node_y": ("node_y", np.unique(nodes[:, 1]), cf_attrs("m", "mesh lines y")),
            "band": (
                ("strip", "edge"),
                bands,
                cf_attrs("m", "damaged strip across the deck, from the edge y = 0"),
            ),
            "paper_name": ("strip", [paper_band_name(w) for w in FIG08_BANDS]),
            "crack_zone": (
                "edge",
                [
                    crack.position - crack.half_length,
                    crack.position + crack.half_length,
                ],
                cf_attrs("m", "crack taper: EI reduced over x in this interval"),
            ),
        },
        coords={"strip": list(FIG08_BANDS), "edge": ["y0", "y1"]},
    )
    ds.attrs.update(figure_attrs(FIGURES["fig08"], src))
    ds.attrs.update(
        span_m=float(fe.length),
        deck_width_m=float(fe.width),
        track_m=float(base["road"]["track"] * fe.width),
        track_fraction=float(base["road"]["track"]),
        crack_m=float(crack.position),
        elements_x=int(fe.elements_x),
        elements_y=int(fe.elements_y),
    )
    return ds
