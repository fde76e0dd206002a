"""Shared fixtures: the paper's 10 m beam bridge and reference data."""

from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).parent / "data"


def read_reference(name: str) -> dict[str, np.ndarray]:
    """Columns of a CSV in tests/data (copied from shared/reference, see its README)."""
    arr = np.genfromtxt(DATA / name, delimiter=",", names=True)
    return {k: np.asarray(arr[k]) for k in arr.dtype.names}


@pytest.fixture(scope="session")
def reference():
    return read_reference
