"""Analyses of gathered study samples: Sobol indices, per-level summaries, detection.

Each analysis is imported on first use (PEP 562): a Sobol or summary job does not
import the detection statistics and the simulation core they need.
"""

from __future__ import annotations

import importlib

# ``summary`` is both a submodule and a function: imported here, so that the function,
# not the module, is the package's attribute whichever code imports the module first
from bdpd.study.analysis.summary import summary

_WHERE = {
    "detection_dataset": "bdpd.study.analysis.detection",
    "sobol_indices": "bdpd.study.analysis.sobol",
}

__all__ = [
    "detection_dataset",
    "sobol_indices",
    "summary",
]


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_WHERE[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_WHERE})
