"""Regenerated paper figures: the figure rules run for real on config/smoke.yaml.

One module-scoped run of ``snakemake -j2 figures`` (~1-2 min) on a copy of the
workflow and the ``bdpd`` package; then each PNG is checked with matplotlib (not
blank), each SVG parses, each netCDF holds the plotted arrays, the drawing functions
are checked directly (axes carry data and labels with units), the figure data are
checked against the studies they come from, and editing the copy's drawing code (or
its figure data code) is shown by ``snakemake -n`` to rerun only the drawing jobs (or
the data jobs too).
"""

import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402
import yaml  # noqa: E402
from conftest import copy_run  # noqa: E402

from bdpd.figures import FIGURES, study_name  # noqa: E402
from bdpd.figures.data import DATA, figure_data, paper_band_name  # noqa: E402
from bdpd.figures.draw import DRAW, draw  # noqa: E402
from bdpd.figures.draw.style import BDPD_LABEL  # noqa: E402
from bdpd.pipeline.versions import PARTS, code_part, code_version, is_drawing_code  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
SMOKE = REPO / "config" / "smoke.yaml"
FIGS = list(FIGURES)
# what a run needs; copied, so that a test can edit the copy's bdpd
WORKFLOW = ("Snakefile", "workflow", "profiles", "config", "bdpd")

# plotted arrays of each figure: variable -> dims
EXPECTED = {
    "fig05": {"ap": ("depth", "x"), "road": ("x",)},
    "fig07": {"bdpd": ("panel", "depth", "x"), "position": ("panel", "x")},
    "fig08": {"band": ("strip", "edge"), "crack_zone": ("edge",)},
    "fig09": {"bdpd": ("panel", "depth", "x"), "position": ("panel", "x")},
    "fig10": {"bdpd": ("panel", "depth", "x"), "band": ("panel", "edge")},
    "fig11": {"bdpd": ("panel", "depth", "x"), "band": ("panel", "edge")},
    "fig12": {
        "bdpd": ("panel", "depth", "x"),
        "bdpd_quantile": ("panel", "depth", "quantile", "x"),
        "bdpd_true": ("panel", "depth", "x"),
    },
    "fig13": {
        "ap_zero": ("depth", "x"),
        "ap_true": ("depth", "x"),
        "bdpd_zero": ("depth", "x"),
        "bdpd": ("depth", "x"),
    },
    "fig14": {
        "bdpd": ("depth", "x"),
        "bdpd_exact": ("depth", "x"),
        "band": ("quantile", "x"),
        "band_true": ("x",),
        "band_sample0": ("x",),
    },
    "fig15": {"pdf": ("y",), "drawn": ("pass", "sample"), "interval": ("edge",)},
    "fig16": {"elevation": ("y", "x"), "interval": ("edge",)},
    "fig17": {
        "bdpd": ("depth", "x"),
        "bdpd_true": ("depth", "x"),
        "band": ("quantile", "x"),
        "band_true": ("quantile", "x"),
        "bdpd_no_wander": ("x",),
    },
}
THREE_PANELS = ("fig07", "fig09", "fig10", "fig11")


def snakemake(workdir, *args, repo=REPO, timeout=900):
    """Run the workflow of ``repo`` (its Snakefile, with its ``bdpd`` first on the
    path) in ``workdir`` on the smoke config."""
    cmd = [sys.executable, "-m", "snakemake", "-s", str(repo / "Snakefile")]
    cmd += ["--directory", str(workdir), *args, "--configfile", str(SMOKE)]
    env = {**os.environ, "PYTHONPATH": str(repo)}
    res = subprocess.run(
        cmd, capture_output=True, text=True, timeout=timeout, cwd=workdir, env=env
    )
    if res.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed:\n{res.stderr[-4000:]}"
        )
    return res


@pytest.fixture(scope="module")
def repo_copy(tmp_path_factory):
    """A copy of the workflow and the package, for tests that edit the code."""
    root = tmp_path_factory.mktemp("repo")
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in WORKFLOW:
        src = REPO / name
        if src.is_symlink():  # profiles -> workflow/profiles
            (root / name).symlink_to(os.readlink(src))
        elif src.is_dir():
            shutil.copytree(src, root / name, ignore=ignore, symlinks=True)
        else:
            shutil.copy2(src, root / name)
    return root


@pytest.fixture(scope="module")
def run(smoke_run):
    """The session's shared smoke run (tests/conftest.py; read-only: tests that write
    or rerun work on a ``copy_run``)."""
    return smoke_run


def data(run, fig) -> xr.Dataset:
    with xr.open_dataset(run / "results" / "paper" / f"{fig}.nc") as ds:
        return ds.load()


def samples(run, study) -> xr.Dataset:
    with xr.open_dataset(run / "results" / study / "samples.nc") as ds:
        return ds.load()


def smoke_config():
    return yaml.safe_load(SMOKE.read_text())


def validated(name):
    from bdpd.study import validate_study

    cfg = smoke_config()
    return validate_study(name, cfg["studies"][name], cfg["defaults"])


@pytest.mark.parametrize("fig", FIGS)
def test_png_is_a_print_resolution_image_with_content(run, fig):
    img = mpimg.imread(run / "results" / "paper" / f"{fig}.png")
    assert img.ndim == 3 and img.shape[1] >= 1500, img.shape  # 300 dpi
    grey = img[..., :3].mean(axis=2)
    assert grey.var() > 1e-3, "blank image"
    # not just a frame: a good share of the pixels differ from the background
    assert np.mean(np.abs(grey - np.median(grey)) > 0.05) > 0.02


@pytest.mark.parametrize("fig", FIGS)
def test_svg_parses(run, fig):
    root = ET.parse(run / "results" / "paper" / f"{fig}.svg").getroot()
    assert root.tag.endswith("svg")
    assert sum(1 for _ in root.iter()) > 100


@pytest.mark.parametrize("fig", FIGS)
def test_netcdf_holds_the_plotted_arrays(run, fig):
    ds = data(run, fig)
    assert ds.attrs["figure"] == fig
    assert ds.attrs["paper_figure"] == FIGURES[fig].paper
    for name, dims in EXPECTED[fig].items():
        assert name in ds, f"{fig}: no {name}"
        var = ds[name]
        assert var.dims == dims, (name, var.dims)
        assert var.size > 0
        assert "units" in var.attrs, name
        values = var.values
        if var.attrs.get("allow_missing"):
            assert np.isfinite(values).any(), name
        else:
            assert np.all(np.isfinite(values)), name
    for dim in ("x", "y"):
        if dim in ds.dims:
            assert ds.sizes[dim] >= 50


@pytest.mark.parametrize("fig", FIGS)
def test_drawing_puts_data_on_labelled_axes(run, fig):
    ds = data(run, fig)
    figure = draw(ds)
    try:
        axes = [
            ax for ax in figure.axes if ax.get_label() != "<colorbar>"
        ]  # colorbars checked below
        assert axes
        for ax in axes:
            assert ax.has_data(), f"{fig}: empty axes {ax.get_title()}"
            for label in (ax.get_xlabel(), ax.get_ylabel()):
                assert "[" in label and label.endswith("]"), (fig, label)
            assert ax.get_title(loc="left"), fig
        if fig in THREE_PANELS or fig == "fig12":
            titles = [ax.get_title(loc="left") for ax in axes]
            letters = ["(a)", "(b)", "(c)"] + (["(d)"] if fig == "fig12" else [])
            assert [t[:3] for t in titles] == letters, titles
        if "depth" in ds.dims:
            # one legend entry per damage level (crack depth), in %
            (legend,) = figure.legends
            texts = [t.get_text() for t in legend.get_texts()]
            shown = [d for d in ds.depth.values if d > 0 or fig in ("fig05", "fig13")]
            assert [t for t in texts if t.endswith(" %")] == [
                f"{100 * d:g} %" for d in shown
            ]
        for ax in figure.axes:
            if ax.get_label() == "<colorbar>":
                assert (ax.get_xlabel() + ax.get_ylabel()).endswith("[mm]")
        for ax in axes:  # every BDPD axis states the sign convention
            if ax.get_ylabel().startswith("BDPD"):
                assert ax.get_ylabel() == BDPD_LABEL, (fig, ax.get_ylabel())
        assert figure.get_suptitle().startswith("Fig. ")
    finally:
        plt.close(figure)


def test_deck_plan_is_the_codes_geometry(run):
    """Fig. 8: the strips tile the deck; the 0.35 B track runs just outside our
    third-1 = [0, B/3] (by B/60), "close to the last third" as the paper says only if
    its last third is our third-1 (counted from y = B); the mesh is the study's."""
    ds = data(run, "fig08")
    b = ds.attrs["deck_width_m"]
    for kind, n in (("third", 3), ("tenth", 10)):
        edges = np.array(
            [ds.band.sel(strip=f"{kind}-{k}").values for k in range(1, n + 1)]
        )
        np.testing.assert_allclose(edges[:, 1] - edges[:, 0], b / n, rtol=1e-12)
        np.testing.assert_allclose([edges[0, 0], edges[-1, 1]], [0.0, b], atol=1e-12)
    y0, y1 = ds.band.sel(strip="third-1").values
    assert y1 < ds.attrs["track_m"] < y1 + 0.02 * b
    assert str(ds.paper_name.sel(strip="third-1").values) == "last third"
    plate = validated("paper_plate")["bridge"]
    assert ds.sizes["node_x"] == plate["elements"] + 1
    assert ds.attrs["crack_m"] == pytest.approx(0.7 * ds.attrs["span_m"])


@pytest.mark.parametrize("fig", ["fig10", "fig11"])
def test_band_figures_share_one_scale_and_state_both_metrics(run, fig):
    ds = data(run, fig)
    figure = draw(ds)
    try:
        axes = [ax for ax in figure.axes if ax.get_ylabel()]
        assert len({ax.get_ylim() for ax in axes}) == 1
        top = float(ds.depth.max())
        for i, ax in enumerate(axes):
            near = float(ds.bdpd_zone_peak.isel(panel=i).sel(depth=top)) * 1e3
            texts = " ".join(t.get_text() for t in ax.texts)
            assert f"near crack {near:.3f} mm" in texts, texts
    finally:
        plt.close(figure)


def test_bdpd_sign_convention_softer_bridge_is_negative(run):
    """The labels' claim: positive up, so a cracked (softer) bridge sags more and its
    BDPD is dominated by a negative quasi-static part (Fig. 7, deepest crack)."""
    ds = data(run, "fig07")
    deepest = ds.sel(depth=float(ds.depth.max()))
    for i in range(ds.sizes["panel"]):
        curve = deepest.bdpd.isel(panel=i).values
        assert curve.min() < 0 and -curve.min() > 2 * max(curve.max(), 0.0)


def test_curves_are_the_studies_curves(run):
    beam = samples(run, "paper_beam_damage")
    ds = data(run, "fig07")
    for i, span in enumerate([10.0, 20.0, 30.0]):
        for d in ds.depth.values:
            row = np.flatnonzero(
                np.isclose(beam["bridge.span"], span)
                & np.isclose(beam["damage.depth"], d)
            )[0]
            np.testing.assert_array_equal(
                ds.bdpd.isel(panel=i).sel(depth=d), beam.bdpd[row]
            )
        np.testing.assert_allclose(ds.position.isel(panel=i)[-1], span)
    local = samples(run, "paper_plate")
    f10 = data(run, "fig10")
    assert list(f10.panel.values) == ["third-3", "third-2", "third-1"]
    assert list(f10.paper_name.values) == ["first third", "mid third", "last third"]
    assert list(data(run, "fig11").panel.values) == ["tenth-10", "tenth-5", "tenth-1"]
    row = np.flatnonzero(
        (local["damage.width"].values == "third-1")
        & np.isclose(local["damage.depth"], 0.5)
        & np.isclose(local["bridge.span"], 10.0)
    )[0]
    np.testing.assert_array_equal(
        f10.bdpd.sel(panel="third-1", depth=0.5), local.bdpd[row]
    )


def test_noise_figure_shows_a_realisation_and_the_band(run):
    ds = data(run, "fig12")
    # (a) beam, (b) B/3 over the first third (the text's reading of the caption),
    # (c) B/10 over the first tenth, (d) the caption read literally (B/30), a variant
    assert list(ds.panel.values)[1:] == [
        f"plate, {w}" for w in ("third-3", "tenth-10", "thirtieth-30")
    ]
    assert list(ds.reading.values) == [
        "paper",
        "the text's reading",
        "paper",
        "variant: caption read literally",
    ]
    # nested strips at the far edge, B/3 > B/10 > B/30: less stiffness lost, smaller
    # noise-free BDPD
    peaks = ds.true_peak.sel(depth=0.5).values[1:]
    assert peaks[0] > peaks[1] > peaks[2] > 0, peaks
    assert int(ds["count"].sel(depth=0.5).min()) == 3  # replicates per curve
    q = ds.bdpd_quantile.sel(depth=0.5)
    assert np.all(q.sel(quantile=0.05) <= q.sel(quantile=0.95) + 1e-15)
    noise = samples(run, "paper_noise_beam")
    first = np.flatnonzero(np.isclose(noise["damage.depth"], 0.5))[0]
    np.testing.assert_array_equal(
        ds.bdpd.isel(panel=0).sel(depth=0.5), noise.bdpd[first]
    )
    # the realisation is noisy, the truth is not
    assert float(np.abs(ds.bdpd - ds.bdpd_true).max()) > 0


def test_apparent_profiles_give_the_studys_bdpd(run):
    """AP^x - AP^0 of Fig. 5/6, from the core, equals the BDPD the study evaluated."""
    ap = data(run, "fig05")
    beam = samples(run, "paper_beam_damage")
    for d in ap.depth.values:
        row = np.flatnonzero(
            np.isclose(beam["bridge.span"], 10.0) & np.isclose(beam["damage.depth"], d)
        )[0]
        diff = ap.ap.sel(depth=d) - ap.ap.sel(depth=0.0)
        np.testing.assert_allclose(diff, beam.bdpd[row], atol=1e-12, rtol=0)
    # the APs are dominated by the road; the bridge adds ~1e-4..1e-3 m
    assert float(np.abs(ap.ap.sel(depth=0.0) - ap.road).max()) < 5e-3


def test_zero_initial_conditions_change_the_aps_not_the_bdpd(run):
    ds = data(run, "fig13")
    assert ds.attrs["max_ap_change_m"] > 1e-4
    assert ds.attrs["max_bdpd_change_m"] < 1e-9
    np.testing.assert_allclose(ds.bdpd_zero, ds.bdpd, atol=1e-9)


def test_truck_realisation_reproduces_the_study(run):
    """The first truck at the study's own depth is the study's first sample."""
    cfg = smoke_config()
    studies = {n: validated(n) for n in ("paper_truck_error", "paper_beam_damage")}
    # the truck study's own depth among the realisation's depths
    studies["paper_beam_damage"]["levels"]["damage.depth"] = [0.0, 0.2]
    truck = samples(run, "paper_truck_error")
    ds = figure_data(
        "fig14", {"truck": truck}, studies, cfg["defaults"], seed=cfg["seed"]
    )
    np.testing.assert_allclose(ds.bdpd.sel(depth=0.2), truck.bdpd[0], atol=1e-15)
    np.testing.assert_allclose(
        ds.bdpd_exact.sel(depth=0.2), truck.bdpd_true[0], atol=1e-12
    )
    shipped = data(run, "fig14")
    assert list(shipped.depth.values) == [0.25, 0.5]
    assert shipped.attrs["trucks"] == truck.sizes["sample"]
    assert np.all(shipped.relative_error > 0)  # the corrupted model does differ


def test_wander_realisation_uses_the_studys_positions(run):
    ds = data(run, "fig17")
    wander = samples(run, "paper_wander")
    from bdpd.scenario import deck_width, resolve
    from bdpd.study import study_scenario

    cfg = smoke_config()
    base = resolve(study_scenario(cfg["defaults"], validated("paper_wander")))
    track = base["road"]["track"] * deck_width(base)
    pos = ds.position.values
    np.testing.assert_allclose(pos[:, 0], track + float(wander["wander.baseline"][0]))
    n = wander.sizes["sample"]
    for k in range(pos.shape[0]):
        np.testing.assert_allclose(
            pos[k, 1], track + float(wander["wander.monitoring"][k % n])
        )
    # with wander the BDPD is not the bridge-displacement difference (road masks it)
    assert float(np.abs(ds.bdpd - ds.bdpd_true).max()) > float(
        np.abs(ds.bdpd_no_wander).max()
    )


def test_transverse_pdf_and_carpet(run):
    pdf = data(run, "fig15")
    lo, hi = pdf.interval.values
    y = pdf.y.values
    mass = np.trapezoid(pdf.pdf_truncated.values, y)
    assert abs(mass - 1) < 2e-3
    inside = (y >= lo) & (y <= hi)
    assert abs(np.trapezoid(pdf.pdf.values[inside], y[inside]) - 0.987) < 2e-3
    assert np.all((pdf.drawn >= lo - 1e-12) & (pdf.drawn <= hi + 1e-12))
    carpet = data(run, "fig16")
    assert float(carpet.x.min()) == pytest.approx(0, abs=1e-9)
    assert float(carpet.x.max()) == pytest.approx(carpet.attrs["span"], abs=1e-6)
    assert carpet.sizes["y"] > 10 and float(np.std(carpet.elevation)) > 1e-4


def test_redraw_from_netcdf_alone(run, tmp_path):
    out = tmp_path / "fig07.png"
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "bdpd.figures",
            str(run / "results" / "paper" / "fig07.nc"),
            "-o",
            str(out),
            "--dpi",
            "80",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    assert mpimg.imread(out).shape[1] < 1500


def test_report_has_a_paper_figures_category(run, repo_copy, tmp_path):
    run = copy_run(run, tmp_path / "run")
    snakemake(run, "--report", "results/report.html", "figures", repo=repo_copy)
    html = (run / "results" / "report.html").read_text(errors="replace")
    assert "Paper figures" in html and "fig07.png" in html
    # each figure's own caption and labels (one caption template, a block per figure)
    assert "Paper Fig. 5/6" in html and "Paper Fig. 17" in html
    assert "no caption written" not in html
    assert FIGURES["fig14"].title in html


def test_every_figure_has_a_caption_and_a_data_and_a_draw_function():
    caption = (REPO / "workflow" / "report" / "paper" / "figure.rst").read_text()
    assert re.findall(r'fig == "(fig\d+)"', caption) == FIGS
    assert list(DATA) == FIGS and list(DRAW) == FIGS


def test_registry_imports_no_numerical_library():
    """The Snakefile imports the registry when it is parsed: it must stay light."""
    code = (
        "import sys, bdpd.figures, bdpd.figures.registry; "
        "print(sorted(m for m in ('numpy', 'xarray', 'matplotlib', 'scipy') "
        "if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "[]", out.stdout


def test_drawing_code_is_the_drawing_package_only():
    assert is_drawing_code("figures/draw/style.py")
    assert is_drawing_code("figures/draw/wander.py")
    assert is_drawing_code("plots.py")
    for sim in ("figures/registry.py", "figures/data/common.py", "figures/__init__.py"):
        assert not is_drawing_code(sim), sim
        assert code_part(sim) == "figure_data", sim
    for core in ("scenario.py", "study/evaluate.py", "pipeline/versions.py", "vbi.py"):
        assert code_part(core) == "core", core
    assert code_part("figures/draw/style.py") == "drawing"


def jobs_to_run(res) -> dict[str, int]:
    """Rule -> number of jobs of a dry run (its "Job stats" table)."""
    if "Nothing to be done" in res.stdout + res.stderr:
        return {}
    table = res.stdout.split("Job stats:")[1].split("total")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


def test_restyling_a_figure_reruns_only_the_drawing(run, repo_copy, tmp_path):
    """Edit the copy's drawing code: a dry run plans the 11 drawing jobs and nothing
    else; edit its figure data code instead: the data jobs rerun too. The copy is
    restored afterwards."""
    run = copy_run(run, tmp_path / "run")
    assert jobs_to_run(snakemake(run, "-n", "figures", repo=repo_copy)) == {}
    edits = {
        "bdpd/figures/draw/style.py": ('"font.size": 9,', '"font.size": 10,'),
        "bdpd/figures/data/common.py": (
            "QUANTILES = [0.05, 0.5, 0.95]",
            "QUANTILES = [0.05, 0.5, 0.95]  # edited",
        ),
    }
    planned = {}
    for rel, (old, new) in edits.items():
        path = repo_copy / rel
        text = path.read_text()
        assert old in text, rel
        before = {p: code_version(p, root=repo_copy / "bdpd") for p in PARTS}
        path.write_text(text.replace(old, new))
        try:
            after = {p: code_version(p, root=repo_copy / "bdpd") for p in PARTS}
            changed = {p for p in PARTS if before[p] != after[p]}
            assert changed == {"drawing" if "/draw/" in rel else "figure_data"}
            planned[rel] = jobs_to_run(snakemake(run, "-n", "figures", repo=repo_copy))
        finally:
            path.write_text(text)
    assert planned["bdpd/figures/draw/style.py"] == {
        "paper_draw": len(FIGS),
        "figures": 1,
    }
    # the figures' data and drawings rerun, no study's design, evaluation or gather
    assert planned["bdpd/figures/data/common.py"] == {
        "paper_data": len(FIGS),
        "paper_draw": len(FIGS),
        "figures": 1,
    }
    assert jobs_to_run(snakemake(run, "-n", "figures", repo=repo_copy)) == {}


def test_all_includes_the_figures_and_skips_them_without_their_studies(tmp_path):
    res = snakemake(tmp_path, "-n", "all")
    for fig in FIGS:
        assert f"results/paper/{fig}.nc" in res.stdout
        assert f"results/paper/{fig}.png" in res.stdout
    assert "rule paper_data:" in res.stdout and "rule paper_draw:" in res.stdout
    # a config without the paper studies: no figure rule, `figures` has nothing to do
    cfg = smoke_config()
    cfg["studies"] = {k: v for k, v in cfg["studies"].items() if k.startswith("smoke_")}
    path = tmp_path / "no_paper.yaml"
    path.write_text(yaml.safe_dump(cfg))
    cmd = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile")]
    cmd += ["--directory", str(tmp_path), "-n", "all", "--configfile", str(path)]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "paper_data" not in out.stdout and "results/paper" not in out.stdout
    cmd[-3] = "figures"
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert out.returncode == 0 and "paper_data" not in out.stdout


def test_full_width_figure_and_aliases(run):
    f09 = data(run, "fig09")
    plate = samples(run, "paper_plate")
    row = np.flatnonzero(
        (plate["damage.width"].values == "full")
        & np.isclose(plate["damage.depth"], 0.5)
        & np.isclose(plate["bridge.span"], 20.0)
    )[0]
    np.testing.assert_array_equal(
        f09.bdpd.sel(panel="20 m", depth=0.5), plate.bdpd[row]
    )
    assert study_name("beam_damage", {"beam_damage": 1, "paper_beam_damage": 2}) == (
        "beam_damage"
    )
    assert study_name("truck_error", {"paper_truck_error": 1}) == "paper_truck_error"
    assert study_name("paper_wander", {"wander": 1}) is None


def test_paper_band_names():
    assert paper_band_name("third-3") == "first third"
    assert paper_band_name("third-1") == "last third"
    assert paper_band_name("tenth-10") == "first tenth"
    assert paper_band_name("tenth-5") == "mid tenth"
    assert paper_band_name("tenth-1") == "last tenth"
    assert paper_band_name("thirtieth-30") == "first thirtieth"
    assert paper_band_name("full") == "full width"


def test_unknown_or_unconfigured_figure_is_refused():
    with pytest.raises(ValueError, match="unknown figure"):
        figure_data("fig99", {}, {}, {}, seed=1)
    with pytest.raises(ValueError, match="paper_wander"):
        figure_data("fig15", {}, {}, {}, seed=1)
    with pytest.raises(ValueError, match="not a paper-figure"):
        draw(xr.Dataset())
