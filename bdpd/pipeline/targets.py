"""What the workflow builds for each study: its files, chunks and figures.

Paths are relative to the workflow's working directory. The rules of
``workflow/rules/*.smk`` use the same templates with the ``{study}`` wildcard.
"""

from __future__ import annotations

from dataclasses import dataclass

from bdpd.study.parse import as_study
from bdpd.study.spec import DetectionStudy, SobolStudy, StudyLike


@dataclass(frozen=True)
class Figure:
    """One image of a plot rule: output key, file stem, report label.

    The image is ``results/{study}/figures/<stem>.png``, its report caption
    ``workflow/report/<stem>.rst``.
    """

    key: str
    stem: str
    label: str


@dataclass(frozen=True)
class Plot:
    """A kind of study figure: the dataset it draws and the images it writes.

    Attributes
    ----------
    source : str
        The study dataset drawn: ``results/{study}/<source>.nc``.
    draw : str
        Name of the :mod:`bdpd.plots` function.
    category : str
        Report category.
    figures : tuple of Figure
        The images written.
    needs_study : bool
        Whether the drawing function needs the study definition (a rule parameter).
    """

    source: str
    draw: str
    category: str
    figures: tuple[Figure, ...]
    needs_study: bool = False


PLOTS = {
    "sobol": Plot(
        "sobol",
        "draw_sobol",
        "Sensitivity",
        (
            Figure("indices", "sobol_indices", "Sobol indices"),
            Figure("convergence", "sobol_convergence", "convergence"),
        ),
    ),
    "summary": Plot(
        "summary",
        "draw_summary",
        "Studies",
        (Figure("figure", "summary", "outputs per level"),),
    ),
    "curves": Plot(
        "samples",
        "draw_curves",
        "Studies",
        (Figure("figure", "bdpd_curves", "BDPD curves"),),
        needs_study=True,
    ),
    "scatter": Plot(
        "samples",
        "draw_scatter",
        "Studies",
        (Figure("figure", "scatter", "outputs vs factors"),),
        needs_study=True,
    ),
    "detection": Plot(
        "detection",
        "draw_detection",
        "Detection",
        (
            Figure("roc", "roc", "ROC"),
            Figure("pod_depth", "pod_depth", "POD vs depth"),
            Figure("pod_passes", "pod_passes", "POD vs passes"),
            Figure("localisation", "localisation", "scan localisation"),
        ),
    ),
}
"""The kinds of figure a study gets, each drawn by a :mod:`bdpd.plots` function."""

PLOT_SETS = {
    "detection": ("detection",),
    "sobol_pair": ("sobol", "curves", "scatter"),
    "sobol_function": ("sobol", "scatter"),
    "summary_pair": ("summary", "curves", "scatter"),
    "summary_function": ("summary", "scatter"),
}
"""The plot rules ``plots_<set>`` (``workflow/rules/plots.smk``): each draws every
figure of a study of its set in one job (one interpreter start and one import of
matplotlib and seaborn per study, not per figure), by kind of :data:`PLOTS`."""


def result_path(name: str, file: str) -> str:
    """``results/<name>/<file>``: a file of study ``name`` (or of ``{study}``)."""
    return f"results/{name}/{file}"


def figure_path(name: str, figure: Figure) -> str:
    """The image of ``figure`` for study ``name``."""
    return result_path(name, f"figures/{figure.stem}.png")


def analysis_of(study: StudyLike) -> str:
    """The analysis dataset of a study: ``detection``, ``sobol`` or ``summary``."""
    study = as_study(study)
    if isinstance(study, DetectionStudy):
        return "detection"
    return "sobol" if isinstance(study, SobolStudy) else "summary"


def plots_of(study: StudyLike) -> list[str]:
    """The plot kinds (:data:`PLOTS`) drawn for a study."""
    return list(PLOT_SETS[plot_set_of(study)])


def plot_set_of(study: StudyLike) -> str:
    """The entry of :data:`PLOT_SETS` that draws a study's figures."""
    study = as_study(study)
    if isinstance(study, DetectionStudy):
        return "detection"
    model = "pair" if study.model == "pair" else "function"
    return f"{analysis_of(study)}_{model}"


def plot_output_key(kind: str, figure: Figure) -> str:
    """Output name of an image in a ``plots_<set>`` rule: ``<kind>_<figure key>``."""
    return f"{kind}_{figure.key}"


def study_outputs(name: str, study: StudyLike) -> list[str]:
    """Final outputs of one study: its samples, its analysis and its figures."""
    out = [
        result_path(name, "samples.nc"),
        result_path(name, f"{analysis_of(study)}.nc"),
    ]
    for kind in plots_of(study):
        out += [figure_path(name, f) for f in PLOTS[kind].figures]
    return out


def vehicle_files(study: StudyLike, defaults: dict) -> list[str]:
    """Vehicle files a study reads (``vehicle.file`` of the defaults, of the study
    and of its levels): inputs of its evaluation jobs, so that editing one reruns them.
    """
    study = as_study(study)
    files = [
        (section or {}).get("vehicle", {}).get("file")
        for section in (defaults, study.scenario)
    ]
    files += list(getattr(study, "levels", {}).get("vehicle.file", ()))
    return sorted({f for f in files if f is not None})


def chunk_size_of(study: StudyLike, *, default: int) -> int:
    """Rows per evaluation job of a study: its own ``chunk_size``, else ``default``."""
    own = as_study(study).chunk_size
    return default if own is None else own


def chunk_count(study: StudyLike, *, chunk_size: int) -> int:
    """Number of evaluation jobs (the last one may hold fewer rows)."""
    return -(-as_study(study).n_evaluations() // chunk_size)


def chunk_files(name: str, study: StudyLike, *, chunk_size: int) -> list[str]:
    """The chunk files the gather job of study ``name`` reads, in row order."""
    return [
        result_path(name, f"chunks/{i:04d}.nc")
        for i in range(chunk_count(study, chunk_size=chunk_size))
    ]


def chunk_rows(study: StudyLike, chunk: int, *, chunk_size: int) -> list[int]:
    """``[start, stop)`` of the design rows of chunk number ``chunk``."""
    total = as_study(study).n_evaluations()
    start = chunk * chunk_size
    return [start, min(start + chunk_size, total)]


def describe(name: str, study: StudyLike, *, chunk_size: int) -> str:
    """One line on a study for the dry-run log: design, evaluations and jobs."""
    study = as_study(study, name=name)
    return (
        f"study {name}: {study.design} design, {study.n_evaluations()} model "
        f"evaluations in {chunk_count(study, chunk_size=chunk_size)} job(s) of "
        f"<= {chunk_size}"
    )
