"""Analyses of gathered study samples: Sobol indices, per-level summaries, detection.

The detection statistics and the Sobol indices are imported on first use (PEP 562):
a Sobol job does not import the detection statistics.
"""

from __future__ import annotations

from bdpd._lazy import lazy_exports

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


__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
