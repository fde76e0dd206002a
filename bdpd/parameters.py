"""The config spec: every scenario key with its default, bounds, unit and description.

One place for each fact of the configuration. :data:`SCENARIO` lists the keys of a
scenario (the ``defaults`` of the workflow config and each study's overrides, and the
argument of :func:`bdpd.scenario.resolve`); :data:`WORKFLOW` the top-level keys of the
workflow config. From them come

- the defaults (:func:`defaults`, used as :data:`bdpd.scenario.DEFAULTS`),
- the validation of a value (:func:`check`, used by :func:`bdpd.scenario.resolve`),
  with a message naming the dotted key and the allowed values,
- the JSON Schema of the workflow config (:func:`config_schema`, committed as
  ``workflow/schemas/config.schema.yaml``; a test keeps the file equal to it),
- the key table of ``config/README.md`` (:func:`markdown_table`; a test checks it).

What a key can be (its type, bounds, list, either/or and infinite forms) and how it is
checked are :mod:`bdpd.spec`'s; this module is the table of keys (over 600 lines for
that reason: one entry of ~10 lines per key, kept together so that the whole
configuration reads in one place).

The numbers themselves are the model constants of the physics modules (e.g.
:data:`bdpd.modal.DAMPING_RATIO`, :data:`bdpd.vbi.SPEED`), so that library functions
and the config share them. The spec can describe what multi-axle vehicles and other
supports will need: list-valued keys (``shape="list"``, e.g. per-axle properties),
model-dependent keys (``models``), either/or keys (``alternatives``: e.g. a number or
a mapping) and infinite values (``infinite=True``: ``.inf`` in YAML, stored as the
string ``"inf"`` in JSON provenance, see :func:`jsonable`).

Regenerate the committed files after editing this module::

    python -m bdpd.parameters schema > workflow/schemas/config.schema.yaml
    python -m bdpd.parameters table      # paste into config/README.md
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any

from bdpd.beam import DEFAULT_SPAN, DENSITY, ELEMENTS, YOUNGS_MODULUS
from bdpd.damage import CRACK_AT
from bdpd.modal import DAMAGED_DAMPING, DAMPING_RATIO, STUDY_MODES
from bdpd.plate import ELEMENTS_Y, POISSON, TRACK_FRACTION
from bdpd.registration import MAX_SHIFT
from bdpd.road import COHERENCE_MODELS, ISO_CLASSES, LANE_WIDTH, ROAD_CLASS, SPACING
from bdpd.spec import Param, check, jsonable, schema_of
from bdpd.vbi import APPROACH, DT, SOLVERS, SPEED, TOLERANCE
from bdpd.vehicle import MODELS, QuarterCar

VEHICLE_MODELS = tuple(m for m in MODELS if m != "linear") + ("linear",)
"""Values of ``vehicle.model`` (``linear``: a user-defined vehicle, by vehicle.file)."""

# ------------------------------------------------------------------------- the spec


def _vehicle() -> tuple[Param, ...]:
    car = QuarterCar()
    rows = (
        ("body_mass", "m_b, sprung (body) mass", "kg"),
        ("axle_mass", "m_s, unsprung (axle) mass", "kg"),
        ("suspension_stiffness", "k_b, suspension stiffness", "N/m"),
        ("suspension_damping", "c_b, suspension damping", "N s/m"),
        ("tyre_stiffness", "k_s, tyre stiffness", "N/m"),
    )
    true = tuple(
        Param(
            f"vehicle.{name}",
            getattr(car, name),
            f"True quarter car: {text} (unverified: paper Table 1 missing).",
            unit,
            low=0.0,
            low_open=name != "suspension_damping",
        )
        for name, text, unit in rows
    )
    models = (
        Param(
            "vehicle.model",
            "quarter_car",
            "Vehicle model: quarter_car (the paper's; the vehicle.* properties above), "
            "half_car or articulated_5axle (their shipped defaults, bdpd/vehicle/data; "
            "override with vehicle.properties), or the model of vehicle.file.",
            kind="choice",
            choices=VEHICLE_MODELS,
        ),
        Param(
            "vehicle.file",
            None,
            "A vehicle file (YAML, the CLI's --vehicle; path relative to the working "
            "directory); vehicle.model must name its model.",
            kind="text",
            noun="a path",
            nullable=True,
            null_means="the model's own properties",
        ),
        Param(
            "vehicle.properties",
            None,
            "Inline properties of vehicle.model other than quarter_car, as in a "
            "vehicle file (e.g. {axle_mass: [900, 900]}): they replace the model's "
            "defaults key by key.",
            kind="mapping",
            nullable=True,
            null_means="the model's defaults",
        ),
    )
    extra = (
        ("body_pitch_inertia", "I_B, body pitch inertia (half car, truck)"),
        ("tyre_damping", "c_t, tyre damping (half car, truck)"),
    )
    inversion = tuple(
        Param(
            f"inversion.{name}",
            1.0,
            f"Multiplier of {text.split(',')[0]} in the inversion's model (paper "
            "§7.3; a multi-axle vehicle: of every axle's, body's or tyre's value).",
            "1",
            noun="a multiplier",
            low=0.0,
            low_open=True,
        )
        for name, text in (*((n, t) for n, t, _ in rows), *extra)
    )
    return (*true, *models), inversion


_TRUE_VEHICLE, _INVERSION_VEHICLE = _vehicle()

SCENARIO: tuple[Param, ...] = (
    Param(
        "bridge.model",
        "beam",
        "beam (Euler-Bernoulli FE) or plate (Kirchhoff ACM plate FE).",
        kind="choice",
        choices=("beam", "plate"),
    ),
    Param(
        "bridge.span",
        DEFAULT_SPAN,
        "Span L; 10, 20 or 30 (paper Table 2 sections).",
        "m",
        low=0.0,
        low_open=True,
    ),
    Param(
        "bridge.elements",
        ELEMENTS,
        "Elements along the span (beam: 100 in the paper; plate: along x).",
        kind="integer",
        low=1,
    ),
    Param(
        "bridge.elements_y",
        ELEMENTS_Y,
        "Plate elements across the width.",
        kind="integer",
        low=1,
        models=("plate",),
    ),
    Param(
        "bridge.damping_ratio",
        DAMPING_RATIO,
        "Rayleigh damping ratio fitted on modes 1-2 (unverified: not in the paper).",
        "1",
        noun="a ratio",
        low=0.0,
        high=1.0,
        high_open=True,
    ),
    Param(
        "bridge.damaged_damping",
        "refit",
        "Damaged bridge's Rayleigh damping: refit = alpha, beta fitted again on its "
        "modes 1-2; healthy = the healthy bridge's alpha, beta, C = alpha M + beta "
        "K_damaged (unverified: the paper does not say).",
        kind="choice",
        choices=DAMAGED_DAMPING,
    ),
    Param(
        "bridge.poisson",
        POISSON,
        "Poisson ratio of the plate (low confidence).",
        "1",
        noun="a ratio",
        low=0.0,
        high=0.5,
        high_open=True,
        models=("plate",),
    ),
    Param(
        "bridge.modes",
        STUDY_MODES,
        "Modes kept, the rest by a static correction (20: bridge displacement within "
        "1e-6 of the full FE model, BDPD within 1e-9 m).",
        kind="integer",
        low=1,
        nullable=True,
        null_means="all modes",
    ),
    Param(
        "bridge.youngs_modulus",
        YOUNGS_MODULUS,
        "Young's modulus E of the bridge (paper Table 2).",
        "Pa",
        noun="a modulus",
        low=0.0,
        low_open=True,
    ),
    Param(
        "bridge.density",
        DENSITY,
        "Density rho of the bridge (paper Table 2).",
        "kg/m3",
        noun="a density",
        low=0.0,
        low_open=True,
    ),
    *(
        Param(
            f"bridge.{key}",
            None,
            f"Beam only: {text} of the whole beam, or one per span (give all three; "
            "bridge.span still names the Table 2 bridge whose deck width places the "
            "wheel).",
            unit,
            noun=noun,
            low=0.0,
            low_open=True,
            shape="list",
            nullable=True,
            null_means="the Table 2 section of bridge.span",
            models=("beam",),
        )
        for key, text, unit, noun in (
            ("second_moment", "second moment of area I", "m4", "a second moment"),
            ("area", "cross-section area A", "m2", "an area"),
            ("section_depth", "section depth H (the crack's taper)", "m", "a depth"),
        )
    ),
    Param(
        "bridge.supports",
        None,
        "Beam only: support positions from the bridge start (the first at 0), e.g. "
        "[0, 10, 20] for two continuous spans; bridge.span names the section.",
        "m",
        noun="a position",
        low=0.0,
        shape="list",
        nullable=True,
        null_means="[0, span]: simply supported",
        models=("beam",),
    ),
    Param(
        "bridge.support_stiffness",
        None,
        "Beam only: vertical stiffness of each support (elastic bearings).",
        "N/m",
        noun="a stiffness",
        low=0.0,
        infinite=True,
        shape="list",
        nullable=True,
        null_means="rigid",
        models=("beam",),
    ),
    Param(
        "bridge.support_rotational_stiffness",
        None,
        "Beam only: rotational stiffness of each support (0 pinned, inf clamped).",
        "N m/rad",
        noun="a stiffness",
        low=0.0,
        infinite=True,
        shape="list",
        nullable=True,
        null_means="pinned",
        models=("beam",),
    ),
    *_TRUE_VEHICLE,
    Param(
        "vehicle.speed",
        SPEED,
        "Vehicle speed (paper 25).",
        "m/s",
        noun="a speed",
        low=0.0,
        low_open=True,
    ),
    Param(
        "vehicle.acceleration",
        0.0,
        "Uniform longitudinal acceleration over the whole record, approach included "
        "(negative to brake; vehicle.speed is the speed at the bridge start). An "
        "accelerating pass needs road.exit of at least one step to reach the bridge end.",
        "m/s2",
        noun="an acceleration",
    ),
    Param(
        "road.class",
        ROAD_CLASS,
        "ISO 8608 class A-H, or smooth (no roughness).",
        kind="choice",
        choices=("smooth", *ISO_CLASSES),
    ),
    Param(
        "road.gd_n0",
        None,
        "G_d(n0) overriding the class's geometric mean.",
        "m3",
        noun="a PSD value",
        low=0.0,
        low_open=True,
        nullable=True,
        null_means="the class value",
    ),
    Param(
        "road.approach",
        APPROACH,
        "Approach length before the bridge (paper 100).",
        "m",
        noun="a length",
        low=0.0,
    ),
    Param(
        "road.exit",
        0.0,
        "Run-out: the record goes on until the last axle is this far past the bridge "
        "(0: it ends when the vehicle leaves the bridge).",
        "m",
        noun="a length",
        low=0.0,
    ),
    Param(
        "road.lead_in",
        0.0,
        "Each pass starts from rest this far before the recorded stretch, on its own "
        "lead-in road (an independent realisation of the road class joined "
        "continuously to the carpet), so it enters the record in its own state "
        "(0: at rest in static equilibrium at the record start).",
        "m",
        noun="a length",
        low=0.0,
    ),
    Param(
        "road.lane_width",
        LANE_WIDTH,
        "Width of the carpet, from the deck edge (paper 3.6).",
        "m",
        noun="a width",
        low=0.0,
        low_open=True,
    ),
    Param(
        "road.track",
        TRACK_FRACTION,
        "Nominal wheel path as a fraction of the deck width B from its edge (paper 0.35).",
        "1",
        noun="a fraction of the deck width",
        low=0.0,
        high=1.0,
    ),
    Param(
        "road.carpet",
        "cebon_isotropic",
        "Transverse coherence model of the carpet (bdpd.road.COHERENCE_MODELS).",
        kind="choice",
        choices=tuple(COHERENCE_MODELS),
    ),
    Param(
        "road.spacing",
        SPACING,
        "Longitudinal sample spacing of the road.",
        "m",
        noun="a sample spacing",
        low=0.0,
        low_open=True,
    ),
    Param(
        "damage.depth",
        0.0,
        "Sinha crack depth of the monitoring bridge as a fraction of H (x % damage = x/100).",
        "1",
        noun="a depth fraction",
        low=0.0,
        high=1.0,
        high_open=True,
    ),
    Param(
        "damage.at",
        CRACK_AT,
        "Crack position as a fraction of the span (paper 0.7).",
        "1",
        noun="a fraction of the span",
        low=0.0,
        high=1.0,
    ),
    Param(
        "damage.width",
        "full",
        "Plate damage band: full, third-K, tenth-K, thirtieth-K or Y0:Y1 [m]; beams "
        "take full only.",
        kind="text",
        noun="a band name",
    ),
    Param(
        "damage.span",
        1,
        "Beam: the span holding the crack, from 1 at the start (damage.at is a "
        "fraction of it).",
        kind="integer",
        low=1,
    ),
    Param(
        "damage.bearing",
        None,
        "Beam: the support (from 1 at the start) whose bearing the monitoring bridge "
        "has damaged.",
        kind="integer",
        low=1,
        nullable=True,
        null_means="no bearing damage",
        models=("beam",),
    ),
    Param(
        "damage.bearing_stiffness",
        None,
        "Damaged vertical stiffness of that bearing (softened).",
        "N/m",
        noun="a stiffness",
        low=0.0,
        infinite=True,
        nullable=True,
        null_means="unchanged",
        models=("beam",),
    ),
    Param(
        "damage.bearing_rotational_stiffness",
        None,
        "Damaged rotational stiffness of that bearing (seized: towards inf).",
        "N m/rad",
        noun="a stiffness",
        low=0.0,
        infinite=True,
        nullable=True,
        null_means="unchanged",
        models=("beam",),
    ),
    Param(
        "measurement.snr_db",
        None,
        "Signal-to-noise ratio of both accelerometers (paper 60).",
        "dB",
        nullable=True,
        null_means="no noise",
    ),
    Param(
        "measurement.dt",
        DT,
        "Time step and sampling interval.",
        "s",
        noun="a time step",
        low=0.0,
        low_open=True,
    ),
    Param(
        "measurement.chainage_error_sd",
        0.0,
        "Standard deviation of each pass's error in its declared position along the "
        "road (odometer, GNSS: a bridge start declared metres off), drawn per pass.",
        "m",
        noun="a standard deviation",
        low=0.0,
    ),
    Param(
        "measurement.chainage_scale_sd",
        0.0,
        "Standard deviation of each pass's scale error of its declared positions "
        "(speed or odometer scale: declared = error + (1 + scale error) x), drawn per "
        "pass.",
        "1",
        noun="a standard deviation",
        low=0.0,
        high=0.1,
    ),
    Param(
        "measurement.registration",
        "none",
        "Registration of the monitoring pass onto the baseline pass (the reference) "
        "by their APs off the span (bdpd.registration): none, approach (shift), "
        "approach_scale (shift and scale); in a detection design every pass onto the "
        "campaign's first healthy pass.",
        kind="choice",
        choices=("none", "approach", "approach_scale"),
    ),
    Param(
        "measurement.registration_max_shift",
        MAX_SHIFT,
        "Largest shift the registration searches; the declared span widened by it on "
        "both sides is never used (a registration at the bound fails the pair; a "
        "detection campaign leaves the pass out).",
        "m",
        noun="a length",
        low=0.0,
        low_open=True,
    ),
    *_INVERSION_VEHICLE,
    Param(
        "inversion.initial_conditions",
        "true",
        "Initial conditions of the inversion: true (measured start state), zero "
        "(paper §7.2), or errors of both initial displacements and velocities.",
        expected="'true', 'zero' or a mapping {displacement: m, velocity: m/s}",
        alternatives=(
            Param(
                "initial_conditions",
                "true",
                "",
                kind="choice",
                choices=("true", "zero"),
            ),
            Param(
                "initial_conditions",
                None,
                "",
                kind="mapping",
                fields=(
                    Param(
                        "displacement", 0.0, "Error of both initial displacements.", "m"
                    ),
                    Param("velocity", 0.0, "Error of both initial velocities.", "m/s"),
                ),
            ),
        ),
    ),
    Param(
        "inversion.baseline_displacement_error",
        0.0,
        "Error of both initial displacements the inversion assumes for the baseline pass, "
        "added to the pass's true state (initial_conditions true only).",
        "m",
        noun="an error",
    ),
    Param(
        "inversion.baseline_velocity_error",
        0.0,
        "Error of both initial velocitys the inversion assumes for the baseline pass, "
        "added to the pass's true state (initial_conditions true only).",
        "m/s",
        noun="an error",
    ),
    Param(
        "inversion.monitoring_displacement_error",
        0.0,
        "Error of both initial displacements the inversion assumes for the monitoring pass, "
        "added to the pass's true state (initial_conditions true only).",
        "m",
        noun="an error",
    ),
    Param(
        "inversion.monitoring_velocity_error",
        0.0,
        "Error of both initial velocitys the inversion assumes for the monitoring pass, "
        "added to the pass's true state (initial_conditions true only).",
        "m/s",
        noun="an error",
    ),
    Param(
        "inversion.drift_removal",
        "none",
        "none, or approach: fit a quadratic in time to the monitoring minus the "
        "baseline AP on the approach (after skip_s) and remove it (bdpd.drift).",
        kind="choice",
        choices=("none", "approach"),
    ),
    Param(
        "wander.baseline",
        0.0,
        "Transverse offset of the baseline pass.",
        "m",
        noun="an offset",
    ),
    Param(
        "wander.monitoring",
        0.0,
        "Transverse offset of the monitoring pass.",
        "m",
        noun="an offset",
    ),
    Param(
        "solver.method",
        "coupled",
        "coupled (exact, per step) or iterative (the paper's scheme).",
        kind="choice",
        choices=SOLVERS,
    ),
    Param(
        "solver.tol",
        TOLERANCE,
        "Relative tolerance of the iterative solver (paper 1 %).",
        "1",
        noun="a tolerance",
        low=0.0,
        low_open=True,
    ),
)
"""Every scenario key, in config order."""

SECTIONS: dict[str, str] = {
    "bridge": "Bridge model (paper Table 2 sections; E = 35 GPa, rho = 2400 kg/m3).",
    "vehicle": "The true quarter car (paper Fig. 1; defaults UNVERIFIED, Table 1 "
    "missing) and its speed.",
    "road": "Road carpet (ISO 8608) over approach and bridge; one realisation per study.",
    "damage": "Damage of the monitoring pass's bridge (the baseline bridge is healthy): a Sinha crack and/or a damaged bearing.",
    "measurement": "Sampling, sensor noise, and positioning along the road (chainage "
    "errors and their registration).",
    "inversion": "The vehicle model of the inversion as multipliers of the true "
    "properties (paper §7.3), and its initial conditions.",
    "wander": "Transverse offsets of each pass from the nominal track (vary them with "
    "the blab_litzka distribution).",
    "solver": "Vehicle-bridge interaction solver.",
}
"""The scenario's sections with one line each."""

WORKFLOW: tuple[Param, ...] = (
    Param(
        "seed",
        20161,
        "Root seed of every random draw (designs, road carpets, noise, bootstrap); "
        "SeedSequence streams are spawned from it per study.",
        kind="integer",
        low=1,
    ),
    Param(
        "chunk_size",
        16384,
        "Design rows evaluated per job (coarse jobs amortise the ~2 s of interpreter, "
        "import and set-up of each job: at ~1 ms per beam pair, 16,384 rows keep it "
        "near 10 % of the job).",
        kind="integer",
        low=1,
    ),
    Param(
        "campaign",
        "",
        "Manifest (YAML) of a campaign of recorded passes for the target `campaign` "
        "(--config campaign=path/manifest.yaml; README 'Analysing measured passes'); "
        "empty: none.",
        kind="text",
    ),
    Param(
        "campaign_calibrate",
        99,
        "Simulated healthy campaigns of the target `campaign` (thresholds, p-values).",
        kind="integer",
        low=1,
    ),
)
"""Top-level keys of the workflow config besides ``defaults`` and ``studies``."""


BY_PATH: dict[str, Param] = {p.path: p for p in SCENARIO}


def param(path: str) -> Param:
    """The spec of scenario key ``path`` (e.g. ``"damage.depth"``)."""
    try:
        return BY_PATH[path]
    except KeyError:
        raise ValueError(
            f"unknown scenario key {path!r}; allowed: {', '.join(BY_PATH)}"
        ) from None


def default(path: str):
    """Default of scenario key ``path``."""
    return param(path).default


def defaults() -> dict[str, dict]:
    """Every scenario key with its default, as nested sections (a new dict)."""
    out: dict[str, dict] = {name: {} for name in SECTIONS}
    for p in SCENARIO:
        out[p.section][p.key] = p.default
    return out


def _section_schema(name: str, params: Sequence[Param]) -> dict:
    return {
        "type": "object",
        "additionalProperties": False,
        "default": {},
        "description": SECTIONS[name],
        "properties": {p.key: schema_of(p) for p in params},
    }


def config_schema() -> dict:
    """JSON Schema (draft 2020-12) of the workflow config."""
    from bdpd.study.spec import STUDY_SCHEMA

    sections = {
        name: _section_schema(name, [p for p in SCENARIO if p.section == name])
        for name in SECTIONS
    }
    props: dict[str, Any] = {p.path: schema_of(p) for p in WORKFLOW}
    props["defaults"] = {
        "description": "The default scenario; studies override any of its keys.",
        "type": "object",
        "additionalProperties": False,
        "default": {},
        "properties": sections,
    }
    study = dict(STUDY_SCHEMA)
    study["properties"] = {
        **{
            name: {
                "description": f"Overrides of defaults.{name} for this study.",
                "type": "object",
            }
            for name in SECTIONS
        },
        **STUDY_SCHEMA["properties"],
    }
    props["studies"] = {
        "description": "Named studies; each names a design and the scenario paths it "
        "varies (see config/README.md).",
        "type": "object",
        "minProperties": 1,
        "additionalProperties": study,
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "bdpd workflow configuration",
        "description": "Generated by `python -m bdpd.parameters schema` from bdpd/parameters.py "
        "(scenario keys) and bdpd/study/spec.py (study keys): do not edit by hand. Root seed, job granularity, the "
        "default scenario and the named studies. Cross-field checks (factor paths, "
        "distribution parameters, n_base a power of 2, wheel on the deck) are done by "
        "bdpd.study.validate_study before any job runs.",
        "type": "object",
        "additionalProperties": False,
        "properties": props,
        "required": ["seed", "studies"],
    }


SCHEMA_HEADER = (
    "# GENERATED by `python -m bdpd.parameters schema` from bdpd/parameters.py and\n"
    "# bdpd/study/spec.py: edit the spec there, then regenerate (tests check).\n"
)


def schema_yaml() -> str:
    """The committed text of ``workflow/schemas/config.schema.yaml``."""
    import yaml

    return SCHEMA_HEADER + yaml.safe_dump(
        config_schema(), sort_keys=False, width=88, allow_unicode=True
    )


def _markdown_value(v) -> str:
    if v is None:
        return "null"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def markdown_table() -> str:
    """The key table of ``config/README.md``: key, meaning, allowed values (with the
    unit), default."""
    rows = ["| key | meaning | allowed | default |", "|---|---|---|---|"]
    for p in SCENARIO:
        meaning = p.description.rstrip(".")
        allowed = p.allowed().replace("|", "\\|")
        rows.append(
            f"| `{p.path}` | {meaning} | {allowed} | {_markdown_value(p.default)} |"
        )
    return "\n".join(rows) + "\n"


TABLE_BEGIN = (
    "<!-- generated by `python -m bdpd.parameters table`: edit bdpd/parameters.py -->"
)
TABLE_END = "<!-- end of generated table -->"


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m bdpd.parameters schema|table``: print a generated file."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args == ["schema"]:
        sys.stdout.write(schema_yaml())
        return 0
    if args == ["table"]:
        sys.stdout.write(markdown_table())
        return 0
    print("usage: python -m bdpd.parameters schema|table", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())

__all__ = [
    "BY_PATH",
    "SCENARIO",
    "SECTIONS",
    "WORKFLOW",
    "Param",
    "check",
    "config_schema",
    "default",
    "defaults",
    "jsonable",
    "markdown_table",
    "param",
    "schema_yaml",
]
