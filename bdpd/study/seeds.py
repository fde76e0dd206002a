"""Every random stream of a study, derived from the config's root ``seed``.

The study's stream is ``SeedSequence(seed, spawn_key=(crc32(study name),))``; its
children, keyed by :class:`Stream`, are the design draws, the road carpet, the pair
seeds (one child per design row) and the bootstrap of the analyses. The road carpet is
drawn once per study (common random numbers: every sample sees the same road, as in
the paper). The noise realisation of a pair is seeded by its row (``per_sample``, the
default of Cartesian and Monte Carlo designs) or is the same for every row
(``common``, the default and only choice for Sobol designs: a Sobol model must be a
deterministic function of its factors). Results therefore depend neither on chunking
nor on ``-j``.

The stream numbers are part of the results: changing one changes every draw of it.
A pair's own seed is split further in :func:`bdpd.scenario.run_pair`: road carpet,
baseline noise, monitoring noise, then -- only when positioning errors are drawn
(``measurement.chainage_error_sd``/``chainage_scale_sd``) -- a fourth child for them,
spawned after the others so that their values do not change. A detection
campaign's seed (the row's pair seed) has the children wander, truck errors, noise
(0-2), the true bridge (3), the lead-in roads (4) and -- only read when positioning
errors are drawn -- the passes' positioning errors (5,
:data:`bdpd.detection.CHAINAGE_CHILD`).
"""

from __future__ import annotations

import zlib
from enum import IntEnum

import numpy as np


class Stream(IntEnum):
    """Children of a study's seed sequence (the first element of their spawn key)."""

    DESIGN = 0
    """Monte Carlo draws and the scrambling of the Sobol' sequence."""
    ROAD = 1
    """The study's road carpet."""
    PAIR = 2
    """Pair (and detection campaign) seeds, one child per design row."""
    BOOTSTRAP = 3
    """Bootstrap resampling of the Sobol and detection analyses."""


def study_seed(root: int, name: str) -> np.random.SeedSequence:
    """The study's seed sequence: root seed and a stable hash of the study name."""
    return np.random.SeedSequence(root, spawn_key=(zlib.crc32(name.encode()),))


def child_seed(ss: np.random.SeedSequence, *key: int) -> np.random.SeedSequence:
    """The child of ``ss`` with spawn key ``ss.spawn_key + key`` (stateless spawn)."""
    return np.random.SeedSequence(ss.entropy, spawn_key=(*ss.spawn_key, *key))


def stream_seed(root: int, name: str, stream: Stream) -> np.random.SeedSequence:
    """Seed sequence of one named stream of study ``name``."""
    return child_seed(study_seed(root, name), int(stream))


def pair_seed(
    root: int, name: str, row: int, realisations: str
) -> np.random.SeedSequence:
    """Seed of design row ``row`` (the same for every row with ``common``)."""
    return child_seed(
        study_seed(root, name), int(Stream.PAIR), 0 if realisations == "common" else row
    )


def salib_seed(ss: np.random.SeedSequence) -> int:
    """An integer seed for SALib from ``ss``; never 0 (SALib treats 0 as no seed)."""
    return int(ss.generate_state(1)[0]) or 1
