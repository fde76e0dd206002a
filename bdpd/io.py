"""Reading user CSV files and writing netCDF atomically."""

import csv
import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from bdpd import _checks


def read_columns(path: str | os.PathLike, columns: tuple[str, ...]) -> list[np.ndarray]:
    """Read named numeric columns from a CSV file with a header row.

    The first column must be strictly increasing (positions). Raises ValueError naming
    the file, the line and the problem for a missing file, a missing column, a
    non-numeric or non-finite value, or non-monotonic positions.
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
        idx = [header.index(c) for c in columns]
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
    if not np.all(np.isfinite(data)):
        line = int(np.flatnonzero(~np.all(np.isfinite(data), axis=1))[0]) + 2
        raise ValueError(f"{path}, line {line}: NaN or inf value")
    try:
        _checks.increasing(columns[0], data[:, 0])
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None
    return [data[:, j] for j in range(len(columns))]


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
