"""The registry of regenerated paper figures: plain data, no numerical imports.

The Snakefile imports this module when it is parsed (``workflow/rules/
figures_common.smk``), so it imports nothing beyond the standard library. Each
:class:`FigureSpec` says which studies a figure of Elhattab, Uddin & OBrien (2016) is
drawn from and what its data job needs; the numbers are made by :mod:`bdpd.figures.data`
and drawn by :mod:`bdpd.figures.draw`.
"""

from collections.abc import Container, Iterable, Sequence
from dataclasses import dataclass

DEFAULT_RUNTIME = 15
"""Minutes a figure's data job asks a cluster scheduler for, unless its spec says."""

DEFAULT_MEM_MB = 1000
"""Memory [MB] a figure's data job asks for, unless its spec says."""


@dataclass(frozen=True)
class FigureSpec:
    """What a paper figure is drawn from.

    Attributes
    ----------
    id : str
        File stem under ``results/paper/`` (``fig07``).
    paper : str
        The paper's figure number(s).
    title : str
        What the figure shows.
    inputs : tuple of (key, study, kind)
        Files the figure reads: ``results/{study}/{kind}.nc`` with ``kind`` ``samples``
        or ``design``, passed to the data function as ``inputs[key]``.
    uses : tuple of str
        Studies whose definitions the figure reads (those of ``inputs`` and e.g. the
        study that gives the damage levels of a realisation). The figure is built
        only when all of them are in the config.
    runtime : int
        Minutes the data job asks a cluster scheduler for.
    mem_mb : int
        Peak memory of the data job [MB].
    """

    id: str
    paper: str
    title: str
    inputs: tuple[tuple[str, str, str], ...]
    uses: tuple[str, ...]
    runtime: int = DEFAULT_RUNTIME
    mem_mb: int = DEFAULT_MEM_MB


def _spec(
    id: str,
    paper: str,
    title: str,
    inputs: Sequence[tuple[str, str, str]],
    *,
    extra: Iterable[str] = (),
    runtime: int = DEFAULT_RUNTIME,
    mem_mb: int = DEFAULT_MEM_MB,
) -> FigureSpec:
    uses = tuple(dict.fromkeys([s for _, s, _ in inputs] + list(extra)))
    return FigureSpec(id, paper, title, tuple(inputs), uses, runtime, mem_mb)


FIGURES: dict[str, FigureSpec] = {
    f.id: f
    for f in (
        _spec(
            "fig05",
            "5/6",
            "apparent profiles of the 10 m beam bridge, crack depth 0-50 %",
            [("beam", "beam_damage", "samples")],
        ),
        _spec(
            "fig07",
            "7",
            "BDPD of the 10, 20 and 30 m beam bridges",
            [("beam", "beam_damage", "samples")],
        ),
        _spec(
            "fig08",
            "8",
            "plan of the plate deck: mesh, wheel track, damaged strips",
            [],
            extra=["paper_plate"],  # its definition only: span, mesh, track, crack
        ),
        _spec(
            "fig09",
            "9",
            "BDPD of the plate bridges, full-width crack",
            [("plate", "paper_plate", "samples")],
        ),
        _spec(
            "fig10",
            "10",
            "BDPD of the 10 m plate, crack over one third of the width",
            [("plate", "paper_plate", "samples")],
        ),
        _spec(
            "fig11",
            "11",
            "BDPD of the 10 m plate, crack over one tenth of the width",
            [("plate", "paper_plate", "samples")],
        ),
        _spec(
            "fig12",
            "12",
            "BDPD from signals contaminated by noise",
            [
                ("beam", "paper_noise_beam", "samples"),
                ("plate", "paper_noise_plate", "samples"),
                ("third", "paper_noise_third", "samples"),
            ],
        ),
        _spec(
            "fig13",
            "13",
            "apparent profiles with zero initial conditions, and their BDPD",
            [("beam", "beam_damage", "samples")],
        ),
        _spec(
            "fig14",
            "14",
            "BDPD with truck properties perturbed (sd 10 %)",
            [("truck", "truck_error", "samples")],
            extra=["beam_damage"],
        ),
        _spec(
            "fig15",
            "15",
            "PDF of the transverse wheel position (Blab & Litzka)",
            [("wander", "paper_wander", "design")],
        ),
        _spec(
            "fig16",
            "16",
            "road carpet on the bridge",
            [("wander", "paper_wander", "design")],
        ),
        _spec(
            "fig17",
            "17",
            "BDPD with a different transverse position for each pass",
            [("wander", "paper_wander", "samples")],
            extra=["paper_plate"],
            # a plate crossing per transverse position (~0.3-1 s each)
            runtime=30,
            mem_mb=4000,
        ),
    )
}
"""Every regenerated figure, by id (file stem)."""


def study_name(role: str, available: Container[str]) -> str | None:
    """The config's study for the role ``role`` of :attr:`FigureSpec.uses`.

    The study named ``role`` itself, else ``paper_<role>`` (so a config can keep the
    figure's sources apart from its other studies, as config/smoke.yaml does for
    ``beam_damage`` and ``truck_error``), else None.
    """
    for name in (role, f"paper_{role}"):
        if name in available:
            return name
    return None


def figure_spec(figure: str) -> FigureSpec:
    """The spec of ``figure``; ValueError naming it if there is no such figure."""
    if figure not in FIGURES:
        raise ValueError(f"unknown figure {figure!r}; known: {', '.join(FIGURES)}")
    return FIGURES[figure]
