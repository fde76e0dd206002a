"""Reading user CSV files and writing netCDF atomically."""

import csv
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from bdpd import _checks


def read_table(
    path: str | os.PathLike,
    columns: Sequence[str],
    optional: Sequence[str] = (),
) -> dict[str, np.ndarray]:
    """Named numeric columns of a CSV file with a header row, as float arrays.

    Blank lines and lines starting with ``#`` are skipped; other columns are ignored;
    an ``optional`` column absent from the header is absent from the result. Raises
    ValueError naming the file (and the line and column) for a missing file, an empty
    file, a missing column, a malformed row, fewer than two data rows, or a NaN/inf.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    with path.open(newline="") as fh:
        reader = csv.reader(
            row for row in fh if row.strip() and not row.startswith("#")
        )
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ValueError(f"{path}: empty file, expected a header row") from None
        missing = [c for c in columns if c not in header]
        if missing:
            raise ValueError(
                f"{path}: missing column(s) {', '.join(missing)}; "
                f"expected header {','.join(columns)}, got {','.join(header)}"
            )
        want = [*columns, *(c for c in optional if c in header)]
        idx = [header.index(c) for c in want]
        rows = []
        for line, row in enumerate(reader, start=2):
            try:
                rows.append([float(row[i]) for i in idx])
            except (ValueError, IndexError):
                raise ValueError(
                    f"{path}, line {line}: malformed row {row!r}"
                ) from None
    if len(rows) < 2:
        raise ValueError(f"{path}: needs at least two data rows, got {len(rows)}")
    data = np.array(rows)
    for j, name in enumerate(want):
        bad = np.flatnonzero(~np.isfinite(data[:, j]))
        if bad.size:
            raise ValueError(
                f"{path}, line {int(bad[0]) + 2}: column {name} is NaN or inf"
            )
    return {name: data[:, j] for j, name in enumerate(want)}


def read_columns(path: str | os.PathLike, columns: tuple[str, ...]) -> list[np.ndarray]:
    """Read named numeric columns from a CSV file with a header row
    (:func:`read_table`); the first column must be strictly increasing (positions).
    """
    table = read_table(path, columns)
    try:
        _checks.increasing(columns[0], table[columns[0]])
    except ValueError as err:
        raise ValueError(f"{Path(path)}: {err}") from None
    return [table[c] for c in columns]


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to ``path`` with the netcdf4 engine, atomically.

    The file is written under a temporary name in the same folder and renamed, so a
    crash never leaves a truncated file under the final name. NaN/inf in data
    variables are refused unless the variable carries the attribute
    ``allow_missing = 1``.
    """
    path = Path(path)
    for name, var in ds.data_vars.items():
        if var.dtype.kind == "f" and not var.attrs.get("allow_missing", 0):
            if not np.all(np.isfinite(var.values)):
                raise ValueError(
                    f"refusing to write {path}: {name} contains NaN or inf"
                )
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def open_log(path: str | os.PathLike):
    """A ``log(msg)`` function writing timestamped, flushed lines to ``path``.

    Used by the workflow scripts: progress of long jobs is visible in their log file
    as it happens. Standard error is sent to the same file, so tracebacks land there.
    """
    import sys
    import time

    fh = open(path, "w", buffering=1)  # noqa: SIM115 - kept open for the job's life
    sys.stderr = fh

    def log(msg: str) -> None:
        fh.write(f"{time.strftime('%H:%M:%S')} {msg}\n")

    return log
