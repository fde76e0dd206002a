"""Code versions: bdpd's version plus a hash of its sources, as rule parameters.

Editing bdpd reruns what depends on the edited code, and nothing else. The package's
modules fall into three parts (:func:`code_part`):

``core``
    everything but the two below: the simulations, studies and analyses depend on it;
``figure_data``
    the paper figures' registry and data (``figures/``, but its drawing): the figure
    data jobs depend on it (and on ``core``), no study does;
``drawing``
    :data:`DRAWING_CODE`: the study plots and the figures' drawing; only the drawing
    jobs depend on it.

So re-styling a figure reruns its drawing only, and changing a figure's data reruns
the figure's data and drawing, but no simulation of a study.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import bdpd

PARTS = ("core", "figure_data", "drawing")

DRAWING_CODE = ("plots.py", "campaign_plots.py", "figures/draw/", "figures/__main__.py")
"""Paths (relative to the ``bdpd`` package; a trailing ``/`` means a whole folder) of
the drawing code: the study plots and the drawing of the paper figures."""

FIGURE_DATA_CODE = ("figures/",)
"""The rest of the figures package (``figures/registry.py``, ``figures/data/``): it
decides the numbers in ``results/paper/figNN.nc``, and no study depends on it."""


def _matches(relative: str, patterns) -> bool:
    return any(
        relative.startswith(p) if p.endswith("/") else relative == p for p in patterns
    )


def is_drawing_code(relative: str) -> bool:
    """Whether the module at ``relative`` (POSIX path inside ``bdpd/``) draws figures."""
    return _matches(relative, DRAWING_CODE)


def code_part(relative: str) -> str:
    """The part (:data:`PARTS`) of the module at ``relative`` inside ``bdpd/``."""
    if is_drawing_code(relative):
        return "drawing"
    if _matches(relative, FIGURE_DATA_CODE):
        return "figure_data"
    return "core"


def code_version(part: str, *, root: Path | None = None) -> str:
    """``<version>+<hash>`` of the modules of one part (:data:`PARTS`).

    ``root`` is the package folder (default: the installed ``bdpd``).
    """
    if part not in PARTS:
        raise ValueError(f"part must be one of {', '.join(PARTS)}, got {part!r}")
    root = Path(bdpd.__file__).parent if root is None else Path(root)
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        if code_part(rel) != part:
            continue
        h.update(rel.encode())
        h.update(path.read_bytes())
    return f"{bdpd.__version__}+{h.hexdigest()[:12]}"
