"""The commands: ``frequencies``, ``simulate`` and ``diff`` (quarter car and
multi-axle passes).
"""

import json
import sys

import numpy as np
import xarray as xr

from bdpd.cli.inputs import (
    bridge_from_args,
    road_from_args,
    track_from_args,
    vehicle_from_args,
    wheelbase_of,
)
from bdpd.cli.options import UsageError
from bdpd.dataset import axle_bdpd_dataset, bdpd_dataset
from bdpd.difference import bdpd, common_grid, contact_bdpd, indicators
from bdpd.io import write_netcdf
from bdpd.simulation import (
    measure,
)
from bdpd.vbi import axle_crossing, crossing
from bdpd.vehicle import QuarterCar, as_linear


def cmd_frequencies(args) -> int:
    bridge = bridge_from_args(args)
    freqs = bridge.frequencies[: args.modes]
    if args.json:
        print(json.dumps({"frequencies_hz": [float(f) for f in freqs]}))
    else:
        for i, f in enumerate(freqs, start=1):
            print(f"mode {i}: {f:.4f} Hz")
    return 0


def cmd_simulate(args) -> int:
    vehicle = vehicle_from_args(args)
    bridge = bridge_from_args(args)
    wheelbase = wheelbase_of(vehicle)
    road = road_from_args(args, bridge.length, wheelbase)
    track = track_from_args(args, bridge)
    multi = vehicle is not None and not isinstance(vehicle, QuarterCar)
    try:
        if multi:
            cross = axle_crossing(
                bridge,
                as_linear(vehicle).axle_spacing,
                speed=args.speed,
                approach=args.approach,
                dt=args.dt,
                track=track,
                acceleration=args.acceleration,
                exit=args.exit,
            )
        else:
            cross = crossing(
                bridge,
                speed=args.speed,
                approach=args.approach,
                dt=args.dt,
                track=track,
                acceleration=args.acceleration,
                exit=args.exit,
            )
    except ValueError as err:
        text = str(err)
        if text.startswith("acceleration: "):
            raise UsageError(
                f"--acceleration: {text.removeprefix('acceleration: ')}"
            ) from None
        raise
    if vehicle is None:
        ds = measure(cross, road=road, solver=args.solver, tol=args.tol)
    else:
        ds = measure(
            cross, vehicle=vehicle, road=road, solver=args.solver, tol=args.tol
        )
    write_netcdf(ds, args.output)
    print(f"wrote {args.output} ({ds.sizes['time']} samples)", file=sys.stderr)
    return 0


def _open(path: str, option: str) -> xr.Dataset:
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except (OSError, ValueError) as err:
        raise UsageError(f"{option}: cannot read {path}: {err}") from None
    missing = {"apparent_profile", "x"} - set(ds.variables)
    if missing:
        raise UsageError(
            f"{option}: {path} is not a bdpd pass (missing {', '.join(sorted(missing))})"
        )
    return ds


def _check_reaches_end(grid: np.ndarray, ds: xr.Dataset, path: str, option: str):
    """A pass must be sampled up to the bridge end to be compared on the grid.

    At a speed for which the span is not a whole number of steps (or accelerating),
    the last sample on the bridge falls short of its end: such passes need a run-out.
    """
    x_end = float(np.max(ds.x.values))
    if x_end < grid[-1] - 1e-6 * max(1.0, float(np.max(np.abs(grid)))):
        raise UsageError(
            f"{option}: {path} ends at x = {x_end:g} m, before the bridge end "
            f"{grid[-1]:g} m: simulate it with --exit of at least one step "
            "(speed x dt) so that it records past the bridge"
        )


def _vehicle_of(ds: xr.Dataset) -> dict | None:
    """The vehicle description recorded in a pass's ``inputs`` (None if absent)."""
    try:
        return json.loads(ds.attrs["inputs"]).get("vehicle")
    except (KeyError, TypeError, ValueError, AttributeError):
        return None


def _check_same_vehicle(base: xr.Dataset, mon: xr.Dataset) -> bool:
    """Whether the passes are multi-axle; refuses passes of different vehicles.

    A quarter-car pair is compared as before (no vehicle check); a multi-axle pass
    is only compared with a pass of the same vehicle.
    """
    multi = ["axle" in ds.dims for ds in (base, mon)]
    if multi[0] != multi[1] or (multi[0] and _vehicle_of(base) != _vehicle_of(mon)):
        names = [
            str(ds.attrs.get("vehicle_model", "quarter_car")) for ds in (base, mon)
        ]
        raise UsageError(
            "baseline and monitoring must be passes of the same vehicle, got "
            f"{names[0]} and {names[1]}"
            + (" with different properties" if names[0] == names[1] else "")
        )
    return multi[0]


def _axle_diff(args, base: xr.Dataset, mon: xr.Dataset, grid: np.ndarray) -> int:
    """``diff`` of two multi-axle passes: per-AP BDPD and the axle-averaged BDPD."""
    ap_dim = base.apparent_profile.dims[-1]
    offsets = base.ap_offset.values
    if mon.apparent_profile.dims[-1] != ap_dim or not np.allclose(
        mon.ap_offset.values, offsets, rtol=0, atol=1e-9
    ):
        raise UsageError(
            "baseline and monitoring must be passes of the same vehicle (their "
            "apparent profiles lie at different offsets)"
        )
    for ds, path, option in (
        (base, args.baseline, "baseline"),
        (mon, args.monitoring, "monitoring"),
    ):
        reach = float(np.max(ds.x.values)) - float(np.max(offsets))
        if reach < grid[-1] - 1e-6 * max(1.0, float(np.max(np.abs(grid)))):
            raise UsageError(
                f"{option}: {path}: the last apparent profile ends at x = {reach:g} "
                f"m, before the bridge end {grid[-1]:g} m: simulate it with --exit of "
                "at least one step (speed x dt)"
            )

    def weights(ds: xr.Dataset) -> np.ndarray:
        if "ap_weight" in ds:
            return ds.ap_weight.values
        return np.eye(ds.sizes["axle"])

    diffs = contact_bdpd(
        base.x.values,
        base.apparent_profile.values,
        mon.x.values,
        mon.apparent_profile.values,
        offsets,
        grid=grid,
    )
    trues = contact_bdpd(
        base.x.values,
        base.bridge_displacement.values @ weights(base).T,
        mon.x.values,
        mon.bridge_displacement.values @ weights(mon).T,
        offsets,
        grid=grid,
    )
    mean = diffs.mean(axis=0)
    at = float(mon.attrs.get("damage_position", np.nan))
    at = at if np.isfinite(at) else None
    ind = indicators(grid, mean, damage_at=at)
    per_axle = [indicators(grid, d, damage_at=at) for d in diffs]
    ds = axle_bdpd_dataset(
        grid,
        diffs,
        ind,
        per_axle,
        ap_dim=ap_dim,
        names=[str(n) for n in base.ap_name.values],
        offsets=offsets,
        true_differences=trues,
        attrs={
            "baseline": str(args.baseline),
            "monitoring": str(args.monitoring),
            "vehicle_model": str(base.attrs.get("vehicle_model", "")),
        },
    )
    write_netcdf(ds, args.output)
    summary = {k: ind[k] for k in ind}
    summary["bdpd_error"] = float(ds.bdpd_error)
    print(json.dumps(summary))
    return 0


def cmd_diff(args) -> int:
    base = _open(args.baseline, "baseline")
    mon = _open(args.monitoring, "monitoring")
    span = float(mon.attrs.get("span", np.nan))
    if (
        not np.isfinite(span)
        or abs(span - float(base.attrs.get("span", np.nan))) > 1e-9
    ):
        raise UsageError("baseline and monitoring must be passes over the same span")
    grid = common_grid(span)
    if _check_same_vehicle(base, mon):
        return _axle_diff(args, base, mon, grid)
    _check_reaches_end(grid, base, args.baseline, "baseline")
    _check_reaches_end(grid, mon, args.monitoring, "monitoring")
    diff = bdpd(
        base.x.values,
        base.apparent_profile.values,
        mon.x.values,
        mon.apparent_profile.values,
        grid=grid,
    )
    at = float(mon.attrs.get("damage_position", np.nan))
    ind = indicators(grid, diff, damage_at=at if np.isfinite(at) else None)
    true = None
    if "bridge_displacement" in base and "bridge_displacement" in mon:
        true = bdpd(
            base.x.values,
            base.bridge_displacement.values,
            mon.x.values,
            mon.bridge_displacement.values,
            grid=grid,
        )
    ds = bdpd_dataset(
        grid,
        diff,
        ind,
        true_difference=true,
        attrs={"baseline": str(args.baseline), "monitoring": str(args.monitoring)},
    )
    write_netcdf(ds, args.output)
    summary = {k: ind[k] for k in ind}
    if true is not None:
        summary["bdpd_error"] = float(ds.bdpd_error)
    print(json.dumps(summary))
    return 0
