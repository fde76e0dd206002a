"""``bdpd calibrate CALIBRATION.yaml -o vehicle.yaml``: a vehicle from passes over a
known profile (:func:`bdpd.calibration.calibrate`).

The calibration file (YAML; paths relative to it; every key below, any other is an
error)::

    vehicle: weighed.yaml          # a vehicle file (quarter_car or half_car), or inline:
    # vehicle: {model: quarter_car, body_mass: 16200, axle_mass: 700,
    #           suspension_stiffness: 3.0e5, suspension_damping: 1.2e4,
    #           tyre_stiffness: 2.0e6, tyre_damping: 0.0}
    free: [suspension_stiffness, suspension_damping, tyre_stiffness, tyre_damping]
    profile: profile.csv           # the known stretch: columns x_m, elevation_m
    signals: {units: m/s2, gravity_included: false, gravity: 9.80665}
    registration: {fit_position: true, position_tolerance: 0.5,
                   fit_speed: true, speed_tolerance: 0.02}
    fit: {max_evaluations: 400}
    passes:
      - {file: pass1.csv, profile_start: 25.0}
      - {file: pass2.csv, profile_start: 0.0, speed: 19.6}

``vehicle`` (required)
    The vehicle before calibration: the path of a vehicle file
    (:mod:`bdpd.vehicle.files`; model ``quarter_car`` or ``half_car``) or the same
    mapping inline (``model`` defaults to ``quarter_car``; an inline quarter car may
    carry ``tyre_damping`` [N s/m], default 0). Its masses [kg] (and pitch inertia
    [kg m2]) are the weighed ones: the total and the body/axle split as declared; the
    half car's geometry (``axle_spacing``, ``centre_of_gravity``) is taken as given;
    stiffnesses [N/m] and dampings [N s/m] are the initial guesses of the fit.
``free`` (optional)
    Properties to fit; default every stiffness and damping (``suspension_stiffness,
    suspension_damping, tyre_stiffness, tyre_damping``). A mass (``body_mass``,
    ``axle_mass``, half car ``body_pitch_inertia``) may be added, but not every mass:
    scaling every mass, damping and stiffness by one factor leaves the response to a
    known profile unchanged.
``profile`` (required)
    CSV file with a header row and columns ``x_m`` (strictly increasing) and
    ``elevation_m`` [m], positive up: the surveyed profile along the wheel path,
    linearly interpolated between samples.
``signals`` (required)
    ``units`` (required): ``m/s2`` or ``g``; ``gravity_included`` (required, true or
    false): whether the accelerometers read +1 g at rest (then ``gravity`` is
    subtracted); ``gravity`` [m/s2] (optional, default 9.80665): local gravity, also
    the size of ``g``. A constant bias left over is fitted per channel.
``registration`` (optional)
    ``fit_position`` (default true) and ``position_tolerance`` [m] (default 0.5):
    fit each pass's shift of the profile along the record within +- the tolerance;
    ``fit_speed`` (default true) and ``speed_tolerance`` (default 0.02): fit each
    pass's speed (or odometer scale) within a factor 1 +- the tolerance. With
    ``false`` the position from ``profile_start`` and the record is used as
    registered.
``fit`` (optional)
    ``max_evaluations`` (default 400): residual evaluations per least-squares run;
    a calibration that does not converge within them is an error.
``passes`` (required, non-empty list)
    ``file``: a pass file (CSV with a header row: ``time_s`` uniform, and the
    channels ``body_acceleration``, ``axle_acceleration`` -- half car
    ``body_acceleration_K``, ``axle_acceleration_K`` for axles K = 1, 2, ... front to
    rear -- and optionally ``position_m`` or ``speed_mps``; other columns are
    ignored); ``profile_start`` [m] (required): the record position (``position_m``,
    or without it the metres travelled since the first sample) at which the first
    axle is at x = 0 of the profile; ``speed`` [m/s]: only for a file with neither
    ``position_m`` nor ``speed_mps``.

Output: the calibrated vehicle file (``quarter_car``; a quarter car with a tyre
damping significantly > 0 as ``linear``, see :func:`bdpd.calibration.vehicle_document`
and :attr:`bdpd.calibration.CalibrationResult.tyre_damping_dropped`; ``half_car``),
with the estimates and standard errors as comments, and a JSON summary on stdout.
Errors: one line, exit status 2, nothing written.
"""

import json
import os
import sys
import tempfile
import warnings
from collections.abc import Mapping
from pathlib import Path

from bdpd import __version__, _checks
from bdpd.calibration import (
    DEFAULT_FREE,
    MAX_EVALUATIONS,
    POSITION_TOLERANCE,
    SIGNIFICANCE,
    SPEED_TOLERANCE,
    CalibrationPass,
    calibrate,
    check_free,
    linear_vehicle,
)
from bdpd.io import read_columns
from bdpd.recording import (
    STANDARD_GRAVITY,
    UNITS,
    RecordingWarning,
    positions,
    read_recording,
    sensor_columns,
    sha256,
)
from bdpd.road import SampledProfile
from bdpd.vehicle.files import _yaml_loader, vehicle_from_dict

_TOP = ("vehicle", "free", "profile", "signals", "registration", "fit", "passes")
_REQUIRED = ("vehicle", "profile", "signals", "passes")


def _keys(where: str, d, allowed, required=()) -> dict:
    if not isinstance(d, Mapping):
        raise ValueError(f"{where} must be a mapping, got {type(d).__name__}")
    missing = [k for k in required if k not in d]
    if missing:
        raise ValueError(f"{where}: missing key {', '.join(map(repr, missing))}")
    extra = sorted(str(k) for k in set(d) - set(allowed))
    if extra:
        raise ValueError(
            f"{where}: unknown key {', '.join(map(repr, extra))}; allowed: "
            f"{', '.join(allowed)}"
        )
    return dict(d)


def _one_line(err) -> str:
    return " ".join(str(err).split())


def _bool(where: str, value) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{where} must be true or false, got {value!r}")
    return value


def _vehicle(spec, base: Path) -> tuple[str, dict]:
    """(model, properties) of the ``vehicle`` key (a file or inline)."""
    if isinstance(spec, str):
        path = base / spec
        if not path.is_file():
            raise ValueError(f"vehicle: {path}: no such file")
        import yaml

        try:
            spec = yaml.load(path.read_text(), Loader=_yaml_loader())  # noqa: S506
        except yaml.YAMLError as err:
            raise ValueError(
                f"vehicle: {path}: not valid YAML ({_one_line(err)})"
            ) from None
        where = f"vehicle: {path}"
        inline = False
    else:
        where = "vehicle"
        inline = True
    if not isinstance(spec, Mapping):
        raise ValueError(f"{where} must be a mapping, got {type(spec).__name__}")
    spec = dict(spec)
    model = spec.pop("model", "quarter_car" if inline else None)
    if model not in ("quarter_car", "half_car"):
        raise ValueError(
            f"{where}: model must be quarter_car or half_car to be calibrated, got "
            f"{model!r}"
        )
    ct = spec.pop("tyre_damping", None) if model == "quarter_car" and inline else None
    try:
        vehicle = vehicle_from_dict({"model": model, **spec})
    except ValueError as err:
        raise ValueError(f"{where}: {err}") from None
    props = vehicle.describe()
    props.pop("model", None)
    if model == "quarter_car":
        props["tyre_damping"] = _checks.non_negative(
            f"{where}: tyre_damping", 0.0 if ct is None else ct
        )
    return model, props


def read_pass(
    path: Path,
    vehicle,
    *,
    units: str,
    gravity_included: bool,
    gravity: float,
    profile_start: float,
    speed: float | None,
    where: str,
) -> CalibrationPass:
    """A pass file as a :class:`~bdpd.calibration.CalibrationPass`: read by
    :func:`bdpd.recording.read_recording` (accelerations in m s-2 without gravity;
    warnings about the declared units on stderr), the first axle's position on the
    profile's axis by :func:`bdpd.recording.positions` with ``profile_start``.
    """
    if not path.is_file():
        raise ValueError(f"{where}.file: {path}: no such file")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RecordingWarning)
        rec = read_recording(
            path,
            vehicle=vehicle,
            units=units,
            gravity_included=gravity_included,
            gravity=gravity,
        )
    for w in caught:
        if issubclass(w.category, RecordingWarning):
            print(f"bdpd: warning: {w.message}", file=sys.stderr)
        else:  # pragma: no cover - not ours
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    has = "position_m" if rec.position is not None else None
    has = has or ("speed_mps" if rec.speed is not None else None)
    if speed is not None and has:
        raise ValueError(
            f"{where}.speed: {path} has a {has} column; give speed only for a file "
            "with neither position_m nor speed_mps"
        )
    if has is None and speed is None:
        raise ValueError(
            f"{where}: {path} has neither a position_m nor a speed_mps column: give "
            f"{where}.speed"
        )
    columns = {sensor: col for col, sensor in sensor_columns(vehicle).items()}
    return CalibrationPass(
        time=rec.time,
        accelerations={columns[k]: v for k, v in rec.sensors.items()},
        position=positions(rec, bridge_start=profile_start, speed=speed),
        name=str(path),
    )


def load_calibration(path: str | os.PathLike) -> dict:
    """Read and validate a calibration file: the keyword arguments of
    :func:`bdpd.calibration.calibrate` (``passes``, ``profile``, ``properties``,
    ``model``, ...). ValueError naming the file, the key and the column."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    try:
        doc = yaml.load(path.read_text(), Loader=_yaml_loader())  # noqa: S506 (safe)
    except yaml.YAMLError as err:
        raise ValueError(f"{path}: not valid YAML ({_one_line(err)})") from None
    try:
        return _parse(doc, path.parent)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None


def _parse(doc, base: Path) -> dict:
    doc = _keys("the calibration", doc, _TOP, _REQUIRED)
    model, props = _vehicle(doc["vehicle"], base)
    free = check_free(model, doc.get("free", list(DEFAULT_FREE)))
    if not isinstance(doc["profile"], str):
        raise ValueError(f"profile must be a file name, got {doc['profile']!r}")
    try:
        x, z = read_columns(base / doc["profile"], ("x_m", "elevation_m"))
        profile = SampledProfile(x, z, info={"file": str(base / doc["profile"])})
    except ValueError as err:
        raise ValueError(f"profile: {err}") from None
    sig = _keys(
        "signals",
        doc["signals"],
        ("units", "gravity_included", "gravity", "lowpass_hz"),
        ("units", "gravity_included"),
    )
    if sig.get("lowpass_hz") is not None:
        raise ValueError(
            "signals.lowpass_hz must be null: the calibration fits the unfiltered "
            f"accelerations, got {sig['lowpass_hz']!r}"
        )
    if sig["units"] not in UNITS:
        raise ValueError(
            f"signals.units must be one of {', '.join(UNITS)}, got {sig['units']!r}"
        )
    gravity_included = _bool("signals.gravity_included", sig["gravity_included"])
    gravity = _checks.positive("signals.gravity", sig.get("gravity", STANDARD_GRAVITY))
    reg = _keys(
        "registration",
        doc.get("registration", {}),
        ("fit_position", "position_tolerance", "fit_speed", "speed_tolerance"),
    )
    fit = _keys("fit", doc.get("fit", {}), ("max_evaluations",))
    passes = doc["passes"]
    if not isinstance(passes, list) or not passes:
        raise ValueError("passes must be a non-empty list of {file, profile_start}")
    vehicle = None if model == "quarter_car" else linear_vehicle(model, props)
    records = []
    for i, p in enumerate(passes):
        where = f"passes[{i}]"
        p = _keys(
            where, p, ("file", "profile_start", "speed"), ("file", "profile_start")
        )
        if not isinstance(p["file"], str):
            raise ValueError(f"{where}.file must be a file name, got {p['file']!r}")
        start = _checks.finite(f"{where}.profile_start", p["profile_start"])
        speed = p.get("speed")
        if speed is not None:
            speed = _checks.positive(f"{where}.speed", speed)
        records.append(
            read_pass(
                base / p["file"],
                vehicle,
                units=sig["units"],
                gravity_included=gravity_included,
                gravity=gravity,
                profile_start=start,
                speed=speed,
                where=where,
            )
        )
    return {
        "passes": records,
        "profile": profile,
        "properties": props,
        "model": model,
        "free": free,
        "fit_position": _bool(
            "registration.fit_position", reg.get("fit_position", True)
        ),
        "fit_speed": _bool("registration.fit_speed", reg.get("fit_speed", True)),
        "position_tolerance": _checks.positive(
            "registration.position_tolerance",
            reg.get("position_tolerance", POSITION_TOLERANCE),
        ),
        "speed_tolerance": _checks.positive(
            "registration.speed_tolerance",
            reg.get("speed_tolerance", SPEED_TOLERANCE),
        ),
        "max_evaluations": _checks.positive_int(
            "fit.max_evaluations", fit.get("max_evaluations", MAX_EVALUATIONS)
        ),
    }


def _units(name: str) -> str:
    if "stiffness" in name:
        return "N/m"
    if "damping" in name:
        return "N s/m"
    if "inertia" in name:
        return "kg m2"
    return "kg"


def vehicle_text(result, *, sources: list[Path]) -> str:
    """The calibrated vehicle file: comments (provenance: bdpd version and the SHA-256
    of every input file, ``sources[0]`` the calibration file; estimates +- standard
    errors), then the YAML of :meth:`CalibrationResult.vehicle_document`."""
    import yaml

    lines = [
        f"# Calibrated by bdpd {__version__} (bdpd calibrate) from {sources[0].name}: "
        f"{len(result.passes)} pass(es), {result.evaluations} evaluations, "
        f"{result.message}",
        *(f"# sha256 {sha256(p)} {p.name}" for p in sources),
        "# fitted (estimate +- standard error):",
    ]
    for name, est in result.estimates.items():
        flag = " (at its bound)" if est.at_bound else ""
        lines.append(
            f"#   {name}: {est.value:.6g} +- {est.standard_error:.3g} "
            f"{_units(name)}{flag}"
        )
    if result.tyre_damping_dropped:
        lines.append(
            "#   tyre_damping is not significantly different from 0 (within "
            f"{SIGNIFICANCE:g} standard errors): written as a quarter_car, which has none"
        )
    for p in result.passes:
        reg = []
        if p.position_offset is not None:
            reg.append(
                f"position_offset {p.position_offset.value:+.4f} +- "
                f"{p.position_offset.standard_error:.2g} m"
            )
        if p.speed_factor is not None:
            reg.append(
                f"speed_factor {p.speed_factor.value:.5f} +- "
                f"{p.speed_factor.standard_error:.2g}"
            )
        if reg:
            lines.append(f"#   {Path(p.name).name}: {', '.join(reg)}")
    body = yaml.safe_dump(result.vehicle_document(), sort_keys=False)
    return "\n".join(lines) + "\n" + body


def _write_text(path: Path, text: str) -> None:
    """Write ``text`` atomically (a temporary file in the same folder, renamed)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def cmd_calibrate(args) -> int:
    source = Path(args.calibration)
    kwargs = load_calibration(source)
    result = calibrate(**kwargs)
    sources = [source, Path(kwargs["profile"].describe()["file"])]
    sources += [Path(p.name) for p in kwargs["passes"]]
    text = vehicle_text(result, sources=sources)
    # the file must be one the other commands accept
    import yaml

    vehicle_from_dict(yaml.load(text, Loader=_yaml_loader()))  # noqa: S506
    _write_text(Path(args.output), text)
    print(json.dumps(result.describe()))
    print(f"wrote {args.output}", file=sys.stderr)
    return 0


def add_parser(sub) -> None:
    """Register ``calibrate`` on the ``bdpd`` subcommand parsers."""
    p = sub.add_parser(
        "calibrate",
        help="fit the vehicle's suspension and tyre properties to passes over a "
        "known profile",
    )
    p.add_argument("calibration", help="calibration file (YAML)")
    p.add_argument("-o", "--output", required=True, help="output vehicle file (YAML)")
    p.set_defaults(func=cmd_calibrate)


__all__ = ["add_parser", "cmd_calibrate", "load_calibration", "read_pass"]
