"""Uncertainty studies: definitions, designs, chunked evaluation, gathering, analyses.

A study (one entry of the workflow config's ``studies``) is checked by
:func:`validate_study` / :func:`parse_study` (:mod:`bdpd.study.parse`) into the typed
:class:`Study` of its design (:mod:`bdpd.study.spec`), laid out as a
design table (:mod:`bdpd.study.design`), evaluated in chunks of rows
(:mod:`bdpd.study.evaluate`), gathered (:mod:`bdpd.study.gather`) and analysed
(:mod:`bdpd.study.analysis`: Sobol indices, per-level summaries, detection
statistics). All randomness comes from named streams of the root seed
(:mod:`bdpd.study.seeds`); variable metadata from one helper (:mod:`bdpd.study.cf`).
"""

from __future__ import annotations

from bdpd._lazy import lazy_exports

# ``gather`` is both a submodule and a function: imported here, so that the function,
# not the module, is the package's attribute whichever code imports the module first
from bdpd.study.gather import check_finite, gather, open_dataset

_WHERE = {
    "CartesianStudy": "bdpd.study.spec",
    "DESIGNS": "bdpd.study.spec",
    "DISTRIBUTIONS": "bdpd.study.spec",
    "DetectionStudy": "bdpd.study.spec",
    "Distribution": "bdpd.study.spec",
    "MODELS": "bdpd.study.spec",
    "MonteCarloStudy": "bdpd.study.spec",
    "SobolStudy": "bdpd.study.spec",
    "Stream": "bdpd.study.seeds",
    "Study": "bdpd.study.spec",
    "StudyError": "bdpd.study.spec",
    "as_study": "bdpd.study.parse",
    "carpet_scenario": "bdpd.study.evaluate",
    "design_table": "bdpd.study.design",
    "detection_dataset": "bdpd.study.analysis.detection",
    "evaluate_detection_rows": "bdpd.study.evaluate",
    "evaluate_rows": "bdpd.study.evaluate",
    "factor_names": "bdpd.study.parse",
    "inverse_cdf": "bdpd.study.design",
    "ishigami": "bdpd.study.evaluate",
    "merge_scenario": "bdpd.study.parse",
    "n_chunks": "bdpd.study.parse",
    "n_evaluations": "bdpd.study.parse",
    "pair_seed": "bdpd.study.seeds",
    "parse_study": "bdpd.study.parse",
    "sobol_indices": "bdpd.study.analysis.sobol",
    "stream_seed": "bdpd.study.seeds",
    "study_carpet": "bdpd.study.evaluate",
    "study_scenario": "bdpd.study.parse",
    "study_seed": "bdpd.study.seeds",
    "summary": "bdpd.study.analysis.summary",
    "validate_study": "bdpd.study.parse",
}
"""Where each public name lives: imported on first use (PEP 562), so that a job
that only gathers or plots does not import the simulation core (~0.7 s per job)."""

__all__ = [
    "CartesianStudy",
    "DESIGNS",
    "DISTRIBUTIONS",
    "DetectionStudy",
    "Distribution",
    "MODELS",
    "MonteCarloStudy",
    "SobolStudy",
    "Stream",
    "Study",
    "StudyError",
    "as_study",
    "carpet_scenario",
    "check_finite",
    "design_table",
    "detection_dataset",
    "evaluate_detection_rows",
    "evaluate_rows",
    "factor_names",
    "gather",
    "inverse_cdf",
    "ishigami",
    "merge_scenario",
    "n_chunks",
    "n_evaluations",
    "open_dataset",
    "pair_seed",
    "parse_study",
    "sobol_indices",
    "stream_seed",
    "study_carpet",
    "study_scenario",
    "study_seed",
    "summary",
    "validate_study",
]


__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
