"""Command-line interface: ``bdpd frequencies | simulate | diff | invert | campaign``.

Errors in the arguments or input files print one line on stderr naming the option and
exit with status 2; no output file is left behind (outputs are written atomically).
The options are :mod:`bdpd.cli.options`, what they build :mod:`bdpd.cli.inputs`, the
commands :mod:`bdpd.cli.commands`.
"""

import argparse
import sys
from collections.abc import Sequence

from bdpd import __version__
from bdpd.cli import campaign as _campaign
from bdpd.cli.commands import cmd_diff, cmd_frequencies, cmd_simulate
from bdpd.cli.options import (
    UsageError,
    _add_bridge_options,
    _number,
    _Parser,
    finite,
    fraction,
    non_negative,
    positive,
    positive_int,
)
from bdpd.road import ISO_CLASSES, ROAD_CLASS
from bdpd.vbi import APPROACH, DT, SOLVERS, SPEED, TOLERANCE


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="bdpd",
        description="Drive-by bridge monitoring by Bridge Displacement Profile Difference (Elhattab, Uddin & OBrien 2016).",
    )
    parser.add_argument("--version", action="version", version=f"bdpd {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser(
        "frequencies", help="natural frequencies of a beam or plate bridge"
    )
    _add_bridge_options(p)
    p.add_argument(
        "--modes",
        type=positive_int,
        default=3,
        help="number of modes to print (default 3)",
    )
    p.add_argument(
        "--json", action="store_true", help='print {"frequencies_hz": [...]}'
    )
    p.set_defaults(func=cmd_frequencies)

    p = sub.add_parser("simulate", help="simulate one pass and its apparent profile")
    _add_bridge_options(p)
    g = p.add_argument_group("road")
    g.add_argument(
        "--road",
        choices=("smooth", "iso", "file"),
        default="smooth",
        help="road profile (default smooth)",
    )
    g.add_argument(
        "--road-class",
        choices=sorted(ISO_CLASSES),
        default=ROAD_CLASS,
        help=f"ISO 8608 class for --road iso (default {ROAD_CLASS})",
    )
    g.add_argument(
        "--road-file",
        metavar="CSV",
        help="road profile for --road file, columns x_m,elevation_m (x from the bridge start)",
    )
    g.add_argument(
        "--seed",
        type=_number(lambda v: v >= 0, "a whole number >= 0", int),
        default=1,
        help="seed of the ISO road (default 1)",
    )
    g = p.add_argument_group("vehicle")
    g.add_argument(
        "--vehicle",
        metavar="FILE",
        default=None,
        help="YAML vehicle file (model quarter_car, half_car, articulated_5axle or "
        "linear; examples in bdpd/vehicle/data/); default: the paper's quarter car",
    )
    g = p.add_argument_group("run")
    g.add_argument(
        "--speed",
        type=positive,
        default=SPEED,
        help=f"vehicle speed [m/s] (default {SPEED:g})",
    )
    g.add_argument(
        "--approach",
        type=non_negative,
        default=APPROACH,
        help=f"approach length [m] (default {APPROACH:g})",
    )
    g.add_argument(
        "--acceleration",
        type=finite,
        default=0.0,
        help="uniform acceleration [m/s2] over the whole record, approach included, "
        "negative to brake; --speed is then the speed at the bridge start "
        "(default 0: constant speed)",
    )
    g.add_argument(
        "--exit",
        type=non_negative,
        default=0.0,
        help="run-out [m]: the record goes on over this much rigid road after the "
        "bridge (default 0: it ends when the wheel leaves the bridge)",
    )
    g.add_argument(
        "--dt", type=positive, default=DT, help=f"time step [s] (default {DT:g})"
    )
    g.add_argument(
        "--track",
        type=fraction,
        default=None,
        help="plate only: transverse wheel position as a fraction of the deck "
        "width B from the edge y = 0 (default 0.35, paper Fig. 8)",
    )
    g.add_argument(
        "--solver",
        choices=SOLVERS,
        default="coupled",
        help="VBI solver (default coupled)",
    )
    g.add_argument(
        "--tol",
        type=positive,
        default=TOLERANCE,
        help=f"tolerance of the iterative solver (default {TOLERANCE:g})",
    )
    p.add_argument("-o", "--output", required=True, help="output netCDF file")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("diff", help="BDPD of a monitoring pass against a baseline pass")
    p.add_argument("baseline", help="netCDF of the baseline (healthy) pass")
    p.add_argument("monitoring", help="netCDF of the monitoring pass")
    p.add_argument("-o", "--output", required=True, help="output netCDF file")
    p.set_defaults(func=cmd_diff)
    _campaign.add_parsers(sub)  # invert, campaign (measured passes)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``bdpd`` console script."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        return args.func(args)
    except UsageError as err:
        print(str(err).splitlines()[0] if str(err) else "bdpd: error", file=sys.stderr)
        return 2
    except ValueError as err:
        print(f"bdpd: error: {err}", file=sys.stderr)
        return 2


__all__ = ["UsageError", "build_parser", "main"]
