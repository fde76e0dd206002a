"""bdpd.pipeline: the workflow's targets and the resources its jobs ask for."""

from pathlib import Path

import pytest

from bdpd.pipeline import resources, targets
from bdpd.study import parse_study

REPO = Path(__file__).resolve().parents[1]
DEFAULTS = {"bridge": {"model": "beam", "span": 10.0, "elements": 40}}
DEPTH = {"damage.depth": {"dist": "uniform", "low": 0.0, "high": 0.5}}


def sobol(**scenario):
    return parse_study(
        "s", {"design": "sobol", "n_base": 8, "factors": DEPTH, **scenario}, DEFAULTS
    )


def cartesian(spans, **extra):
    return parse_study(
        "c",
        {"design": "cartesian", "levels": {"bridge.span": spans}, **extra},
        DEFAULTS,
    )


def test_plate_chunk_costs_more_than_beam_chunk():
    beam = sobol()
    plate = sobol(bridge={"model": "plate", "elements": 20, "elements_y": 10})
    for rows in (1, 64):
        assert resources.evaluate_runtime(
            plate, DEFAULTS, rows=rows
        ) >= resources.evaluate_runtime(beam, DEFAULTS, rows=rows)
    assert resources.evaluate_runtime(
        plate, DEFAULTS, rows=512
    ) > resources.evaluate_runtime(beam, DEFAULTS, rows=512)
    assert resources.evaluate_mem_mb(plate, DEFAULTS) > resources.evaluate_mem_mb(
        beam, DEFAULTS
    )
    p, b = (resources.evaluation_cost(s, DEFAULTS) for s in (plate, beam))
    assert p.setup_s > b.setup_s and p.mem_mb > b.mem_mb


def test_runtime_grows_with_rows_and_span():
    study = cartesian([10.0, 20.0])
    times = [
        resources.evaluate_runtime(study, DEFAULTS, rows=n)
        for n in (1, 10, 100, 1000, 100_000)
    ]
    assert times == sorted(times) and times[-1] > times[0]
    short, long = cartesian([10.0]), cartesian([10.0, 30.0])
    cs, cl = (resources.evaluation_cost(s, DEFAULTS) for s in (short, long))
    assert cl.per_row_s > cs.per_row_s and cl.mem_mb > cs.mem_mb
    assert resources.evaluate_runtime(
        long, DEFAULTS, rows=50_000
    ) > resources.evaluate_runtime(short, DEFAULTS, rows=50_000)


def test_minimums_respected_and_ishigami_cheap():
    box = {"dist": "uniform", "low": -3.0, "high": 3.0}
    ishigami = parse_study(
        "i",
        {
            "design": "sobol",
            "model": "ishigami",
            "n_base": 8,
            "factors": {"x1": box, "x2": box, "x3": box},
        },
    )
    assert resources.evaluate_runtime(ishigami, {}, rows=10_000) == (
        resources.MIN_RUNTIME
    )
    assert resources.evaluate_mem_mb(ishigami, {}) == resources.MIN_MEM_MB
    assert resources.post_runtime(ishigami) == resources.MIN_RUNTIME
    assert resources.minutes(0.0) == resources.MIN_RUNTIME
    assert resources.megabytes(0.0) == resources.MIN_MEM_MB
    assert resources.minutes(3600.0) == 3 * 60  # RUNTIME_SAFETY x one hour
    assert resources.megabytes(1000.0) == 1500  # MEM_SAFETY, 100 MB steps


def test_crossings_rebuilt_per_row():
    assert resources.crossings_rebuilt(sobol(), "beam") == 1  # damage only
    assert resources.crossings_rebuilt(cartesian([10.0]), "beam") == 2
    inversion = parse_study(
        "m",
        {
            "design": "monte_carlo",
            "samples": 4,
            "factors": {
                "inversion.body_mass": {"dist": "normal", "mean": 1, "sd": 0.1}
            },
        },
        DEFAULTS,
    )
    assert resources.crossings_rebuilt(inversion, "beam") == 0


def test_post_processing_grows_with_the_samples():
    small = parse_study(
        "s", {"design": "sobol", "n_base": 8, "factors": DEPTH}, DEFAULTS
    )
    big = parse_study(
        "s",
        {"design": "sobol", "n_base": 2**16, "factors": DEPTH, "num_resamples": 1000},
        DEFAULTS,
    )
    assert resources.post_runtime(big) > resources.post_runtime(small)
    assert resources.post_mem_mb(big) > resources.post_mem_mb(small)


def test_chunks_cover_every_row_once():
    study = parse_study(
        "c",
        {
            "design": "cartesian",
            "levels": {"damage.depth": [0.0, 0.1, 0.2]},
            "replicates": 7,
        },
        DEFAULTS,
    )
    assert targets.chunk_size_of(study, default=5) == 5
    files = targets.chunk_files("c", study, chunk_size=5)
    assert files[0] == "results/c/chunks/0000.nc" and len(files) == 5
    rows = [targets.chunk_rows(study, i, chunk_size=5) for i in range(len(files))]
    covered = [r for start, stop in rows for r in range(start, stop)]
    assert covered == list(range(21))
    own = parse_study("c", {**study.to_dict(), "chunk_size": 64}, DEFAULTS)
    assert targets.chunk_size_of(own, default=5) == 64
    assert "21 model evaluations in 5 job(s) of <= 5" in targets.describe(
        "c", study, chunk_size=5
    )


@pytest.mark.parametrize(
    ("study", "expected"),
    [
        (
            {"design": "detection", "depths": [0.0, 0.2], "pairs": 2},
            [
                "samples.nc",
                "detection.nc",
                "roc",
                "pod_depth",
                "pod_passes",
                "localisation",
            ],
        ),
        (
            {"design": "sobol", "n_base": 8, "factors": DEPTH},
            [
                "samples.nc",
                "sobol.nc",
                "sobol_indices",
                "sobol_convergence",
                "bdpd_curves",
                "scatter",
            ],
        ),
        (
            {"design": "cartesian", "levels": {"damage.depth": [0.0]}},
            ["samples.nc", "summary.nc", "summary", "bdpd_curves", "scatter"],
        ),
        (
            {
                "design": "monte_carlo",
                "model": "ishigami",
                "samples": 4,
                "factors": {"x1": {"dist": "uniform", "low": 0, "high": 1}},
            },
            ["samples.nc", "summary.nc", "summary", "scatter"],
        ),
    ],
)
def test_study_outputs(study, expected):
    out = targets.study_outputs("x", parse_study("x", study, DEFAULTS))
    names = [p.removeprefix("results/x/").removeprefix("figures/") for p in out]
    assert [n.removesuffix(".png") for n in names] == expected


def test_every_plot_has_a_caption_and_a_drawing_function():
    from bdpd import plots

    for kind, plot in targets.PLOTS.items():
        assert callable(getattr(plots, plot.draw)), kind
        for figure in plot.figures:
            assert (REPO / "workflow" / "report" / f"{figure.stem}.rst").is_file()


def test_detection_analysis_costs_its_crack_signatures():
    """The detection job's runtime counts the signatures the analysis computes: the
    scan's bank (every candidate position at every sizing depth) and the oracle's."""
    from bdpd.detection import template_bank
    from bdpd.scenario import ModelCache, resolve
    from bdpd.study.analysis.detection import SIZING_DEPTHS

    def study(**kw):
        spec = {"design": "detection", "pairs": 4, "passes": [1], **kw}
        return parse_study("d", spec, DEFAULTS)

    scan = study(detectors=["scan"], scan={"positions": 2})
    bank = template_bank(
        resolve(DEFAULTS),
        scan.scan.grid(),
        depth=scan.signature_depth,
        sizing_depths=SIZING_DEPTHS,
        cache=ModelCache(),
    )
    built = bank.sizing_curves[:, 1:].shape[:2]  # (positions, sizing depths)
    assert resources.template_signatures(scan) == built[0] * built[1] == 2 * 9
    oracle = study(detectors=["scan", "oracle_matched"], scan={"positions": 2})
    assert resources.template_signatures(oracle) == 2 * 9 + 1
    spread = study(
        detectors=["oracle_matched"], damage_at={"low": 0.2, "high": 0.8}
    )  # one signature per candidate position (31) and per true position (25)
    assert resources.template_signatures(spread) == 31 + 25
    plate = {"bridge": {"model": "plate", "span": 10.0}}  # a bridge costs seconds
    peak = study(detectors=["bdpd_peak"], scan={"positions": 2})
    assert resources.post_runtime(scan, plate) > resources.post_runtime(peak, plate)


def test_new_crack_depths_cost_the_family_route():
    """A beam study that varies only the crack depth gets its damaged bridges from
    the crack's family (cheap per row, prepared once); a new crack position is a new
    family, so each row builds its bridge in full."""
    depth = resources.evaluation_cost(sobol(), DEFAULTS)
    at = {"damage.at": {"dist": "uniform", "low": 0.2, "high": 0.8}}
    moved = resources.evaluation_cost(
        parse_study("s", {"design": "sobol", "n_base": 8, "factors": at}, DEFAULTS),
        DEFAULTS,
    )
    assert depth.per_row_s < moved.per_row_s
    assert depth.setup_s >= resources.JOB_START_S + resources.CRACK_FAMILY_S


def test_cartesian_replicates_reuse_their_bridges():
    """Replicates of a Cartesian design repeat its damage levels, so a chunk builds
    one damaged bridge per level, not per row: many replicates cost little more."""
    levels = {"damage.depth": [0.1, 0.2, 0.3]}
    plate = {"bridge": {"model": "plate", "elements": 20}}  # a bridge costs seconds

    def runtime(replicates):
        study = parse_study(
            "c",
            {"design": "cartesian", "levels": levels, "replicates": replicates},
            plate,
        )
        assert resources.distinct_bridges(study) == 3
        return resources.evaluate_runtime(study, plate, rows=3 * replicates)

    few, many = runtime(2), runtime(200)
    mc = parse_study(
        "m", {"design": "monte_carlo", "samples": 600, "factors": DEPTH}, plate
    )
    assert resources.distinct_bridges(mc) is None
    assert few <= many < resources.evaluate_runtime(mc, plate, rows=600)


def test_study_package_exports_survive_submodule_imports_and_stay_light():
    """bdpd.study imports its submodules on first use: a gather or plot job does not
    load the simulation core, and a function that shares its name with a submodule
    (``gather``, ``summary``) stays the function whichever is imported first."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from bdpd.study import open_dataset\n"
        "assert 'bdpd.scenario' not in sys.modules, 'gather imports the core'\n"
        "import bdpd.study.gather, bdpd.study.analysis.summary\n"
        "from bdpd.study import gather, summary\n"
        "from bdpd.study.analysis import summary as s2\n"
        "assert callable(gather) and callable(summary) and summary is s2\n"
        "import bdpd.study as st\n"
        "assert callable(st.gather) and callable(st.evaluate_rows)\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
