"""Measured passes: ``bdpd invert PASS`` and ``bdpd campaign MANIFEST`` (issue 13).

Bad input (a pass file, a column, a manifest key) exits 2 with one line naming it,
before anything is written; warnings about the declared units or gravity go to stderr
as ``bdpd: warning: ...`` lines.
"""

import argparse
import json
import sys
import warnings

import numpy as np
import xarray as xr

from bdpd import __version__
from bdpd.cli.options import positive, positive_int
from bdpd.io import write_netcdf
from bdpd.recording import (
    STANDARD_GRAVITY,
    UNITS,
    RecordingWarning,
    check_covers,
    invert,
    positions,
    read_recording,
)


def _print_warnings(caught) -> None:
    for w in caught:
        if issubclass(w.category, RecordingWarning):
            print(f"bdpd: warning: {w.message}", file=sys.stderr)
        else:
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)


def add_parsers(sub) -> None:
    """Register ``invert`` and ``campaign`` on the subparsers of :func:`build_parser`."""
    p = sub.add_parser(
        "invert", help="apparent profile of one recorded pass (CSV or netCDF)"
    )
    p.add_argument("pass_file", metavar="PASS", help="pass file (.csv or .nc)")
    p.add_argument(
        "--vehicle",
        metavar="FILE",
        default=None,
        help="YAML vehicle file (default: the paper's quarter car)",
    )
    p.add_argument(
        "--units",
        choices=UNITS,
        default=None,
        help="units of the CSV accelerations (required for CSV)",
    )
    p.add_argument(
        "--gravity-included",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="whether the CSV readings include gravity (+1 g at rest; required for CSV)",
    )
    p.add_argument(
        "--gravity",
        type=positive,
        default=STANDARD_GRAVITY,
        help=f"local gravity [m/s2] (default {STANDARD_GRAVITY})",
    )
    p.add_argument(
        "--lowpass-hz",
        type=positive,
        default=None,
        help="zero-phase low-pass cut-off [Hz] before inversion (default none)",
    )
    p.add_argument(
        "--bridge-start",
        type=float,
        default=0.0,
        help="position_m (or metres travelled since the first sample) where the first "
        "axle reaches the bridge (default 0)",
    )
    p.add_argument(
        "--speed",
        type=positive,
        default=None,
        help="constant speed [m/s] where the file has neither position_m nor speed_mps",
    )
    p.add_argument(
        "--span",
        type=positive,
        default=None,
        help="bridge span [m]: check that the pass covers it (optional)",
    )
    p.add_argument("-o", "--output", required=True, help="output netCDF file")
    p.set_defaults(func=cmd_invert)

    p = sub.add_parser(
        "campaign", help="APs, BDPD and p-values of a campaign of recorded passes"
    )
    p.add_argument("manifest", metavar="MANIFEST", help="campaign manifest (YAML)")
    p.add_argument("-o", "--output", required=True, help="output netCDF file")
    p.add_argument(
        "--calibrate",
        type=positive_int,
        default=None,
        metavar="N",
        help="simulate N healthy campaigns for thresholds and p-values",
    )
    p.set_defaults(func=cmd_campaign)


def cmd_invert(args) -> int:
    from bdpd.vehicle import load_vehicle

    vehicle = None if args.vehicle is None else load_vehicle(args.vehicle)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rec = read_recording(
            args.pass_file,
            vehicle=vehicle,
            units=args.units,
            gravity_included=args.gravity_included,
            gravity=args.gravity,
            lowpass_hz=args.lowpass_hz,
        )
    _print_warnings(caught)
    x = positions(rec, bridge_start=args.bridge_start, speed=args.speed)
    prof = invert(rec, vehicle, x=x)
    if args.span is not None:
        check_covers(rec.path, prof.contact_x, args.span)
    multi = prof.ap.ndim == 2
    ap_dims = ("time", "axle") if multi else ("time",)
    coords = {
        "time": (
            "time",
            prof.time,
            {"units": "s", "long_name": "time since the first sample"},
        ),
        "x": (
            "time",
            prof.x,
            {"units": "m", "long_name": "first axle's position from the bridge start"},
        ),
    }
    if multi:
        coords["ap_name"] = (
            "axle",
            np.array(prof.names, dtype=str),
            {"long_name": "apparent profile contact"},
        )
        coords["ap_offset"] = (
            "axle",
            prof.offsets,
            {
                "units": "m",
                "long_name": "contact position behind the first axle (contact c at x - ap_offset[c])",
            },
        )
    ds = xr.Dataset(
        {
            "apparent_profile": (
                ap_dims,
                prof.ap,
                {
                    "units": "m",
                    "long_name": "apparent profile (paper Eq. 9) from zero initial conditions, drift not removed",
                },
            )
        },
        coords=coords,
        attrs={
            "title": "bdpd apparent profile of a recorded pass",
            "Conventions": "CF-1.10",
            "source": f"bdpd {__version__}",
            "bdpd_version": __version__,
            "sign_convention": "all vertical quantities positive up",
            "pass_file": str(args.pass_file),
            "pass_sha256": rec.sha256,
            "dt": rec.dt,
            "units": str(args.units),
            "gravity_included": str(args.gravity_included),
            "gravity": float(args.gravity),
            "bridge_start": float(args.bridge_start),
            "initial_conditions": "zero",
        },
    )
    write_netcdf(ds, args.output)
    print(
        json.dumps(
            {
                "samples": rec.samples,
                "dt": rec.dt,
                "x_start": float(prof.x[0]),
                "x_end": float(prof.x[-1]),
            }
        )
    )
    return 0


def cmd_campaign(args) -> int:
    from bdpd import campaign, healthy_campaigns

    m = campaign.load_manifest(args.manifest)
    if args.calibrate is not None:
        healthy_campaigns.check_calibration(m, args.calibrate)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        passes = campaign.read_passes(m)
    _print_warnings(caught)
    result = campaign.analyse_passes(passes, m)
    cal = None
    if args.calibrate is not None:
        cal = healthy_campaigns.calibrate(m, result, passes, args.calibrate)
    write_netcdf(campaign.campaign_dataset(m, result, cal), args.output)
    print(json.dumps(campaign.summary(m, result, cal)))
    return 0
