"""Config keys as data: :class:`Param` and what follows from one.

A :class:`Param` describes one configuration key: its default, type, bounds, unit and
description, and whether it is list-valued (``shape="list"``: one value per item, e.g.
per axle or per support; also written comma-separated, as a study level),
model-dependent (``models``), either/or (``alternatives``: e.g. a choice or a mapping),
nullable or infinite (``infinite=True``: ``.inf`` in YAML, ``"inf"`` in JSON
provenance, :func:`jsonable`). From it come the check of a value (:func:`check`, with a
message naming the key and what it allows) and its JSON Schema (:func:`schema_of`).
The keys themselves are listed in :mod:`bdpd.parameters`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

KINDS = ("number", "integer", "choice", "text", "mapping")


@dataclass(frozen=True)
class Param:
    """One configuration key.

    Attributes
    ----------
    path : str
        Dotted key, e.g. ``bridge.span`` (sub-keys of a mapping: their own name).
    default
        Default value (None: null).
    description : str
        One line, without the unit.
    unit : str
        SI unit (``"1"``: dimensionless; ``""``: not a quantity).
    kind : {"number", "integer", "choice", "text", "mapping"}
        Value type. ``mapping`` has ``fields``.
    noun : str
        How an error message names the value ("a width", "a multiplier").
    low, high : float, optional
        Bounds; ``low_open``/``high_open`` make them exclusive.
    choices : tuple
        Allowed values of a ``choice``.
    nullable : bool
        Whether null (None) is allowed; ``null_means`` says what it means.
    infinite : bool
        Whether +inf is allowed (e.g. a rigid support); also accepted as "inf".
    shape : {"scalar", "list"}
        A list-valued key holds one value per item (e.g. per axle), each checked.
    models : tuple of str
        Models the key applies to (empty: all); documentation and future checks.
    alternatives : tuple of Param
        Either/or forms: the value must satisfy one of them (``kind`` is then
        ignored); the message lists them.
    fields : tuple of Param
        Sub-keys of a ``mapping``.
    """

    path: str
    default: Any
    description: str
    unit: str = ""
    kind: str = "number"
    noun: str = ""
    low: float | None = None
    low_open: bool = False
    high: float | None = None
    high_open: bool = False
    choices: tuple = ()
    nullable: bool = False
    null_means: str = ""
    infinite: bool = False
    shape: str = "scalar"
    models: tuple[str, ...] = ()
    alternatives: tuple[Param, ...] = ()
    fields: tuple[Param, ...] = ()
    expected: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"{self.path}: kind must be one of {', '.join(KINDS)}")
        if self.shape not in ("scalar", "list"):
            raise ValueError(f"{self.path}: shape must be scalar or list")

    @property
    def section(self) -> str:
        return self.path.split(".", 1)[0]

    @property
    def key(self) -> str:
        return self.path.split(".", 1)[-1]

    def allowed(self) -> str:
        """What the key accepts, as error messages and the docs say it."""
        if self.expected:
            return self.expected
        if self.shape == "list":
            text = "a list of " + _scalar(self).allowed()
            return text + (
                " or null" + (f" ({self.null_means})" if self.null_means else "")
                if self.nullable
                else ""
            )
        if self.alternatives:
            return " or ".join(a.allowed() for a in self.alternatives)
        if self.kind == "choice":
            return "one of " + ", ".join(map(str, self.choices))
        if self.kind == "text":
            return self.noun or "a string"
        if self.kind == "mapping":
            names = ", ".join(f"{f.key}: {f.unit or 'value'}" for f in self.fields)
            return f"a mapping {{{names}}}"
        noun = self.noun or ("a whole number" if self.kind == "integer" else "a number")
        text = noun + _bounds(self)
        if self.unit not in ("", "1"):
            text += f" [{self.unit}]"
        if self.infinite:
            text += " or inf"
        if self.nullable:
            text += " or null" + (f" ({self.null_means})" if self.null_means else "")
        return text


def _bounds(p: Param) -> str:
    lo, hi = p.low, p.high
    if lo is not None and hi is not None:
        return f" in {'(' if p.low_open else '['}{lo:g}, {hi:g}{')' if p.high_open else ']'}"
    if lo is not None:
        return f" {'>' if p.low_open else '>='} {lo:g}"
    if hi is not None:
        return f" {'<' if p.high_open else '<='} {hi:g}"
    return ""


def check(p: Param, value, *, where: str | None = None):
    """The value of key ``p``, normalised (numbers as float, integers as int).

    Raises
    ------
    ValueError
        ``"<where> must be <allowed>, got <value>"`` (``where`` defaults to the key).
    """
    where = p.path if where is None else where
    if p.shape == "list":
        if value is None and p.nullable:
            return None
        if isinstance(value, str) and p.kind in ("number", "integer"):
            value = _split_numbers(value, where, p)  # "0,10,20": a level of a study
        if not isinstance(value, Sequence) or isinstance(value, str) or not value:
            raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
        item = _scalar(p)
        return [check(item, v, where=f"{where}[{i}]") for i, v in enumerate(value)]
    if p.alternatives:
        for alt in p.alternatives:
            try:
                return check(alt, value, where=where)
            except ValueError:
                continue
        raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
    if value is None:
        if p.nullable:
            return None
        raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
    if p.kind == "choice":
        if value not in p.choices:
            raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
        return value
    if p.kind == "text":
        if not isinstance(value, str):
            raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
        return value
    if p.kind == "mapping":
        return _mapping(p, value, where)
    return _number(p, value, where)


def _scalar(p: Param) -> Param:
    """The spec of one item of a list-valued key."""
    return replace(p, shape="scalar", nullable=False, null_means="")


def _split_numbers(text: str, where: str, p: Param) -> list[float]:
    """A list given as comma-separated numbers ("0,10,20", "inf,1e9,inf")."""
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise ValueError(
            f"{where} must be {p.allowed()} (or comma-separated), got {text!r}"
        ) from None


def _mapping(p: Param, value, where: str) -> dict:
    if not isinstance(value, Mapping):
        raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
    if not p.fields:  # free-form: checked by whatever reads it (e.g. a vehicle model)
        return dict(value)
    names = {f.key: f for f in p.fields}
    unknown = [k for k in value if k not in names]
    if unknown:
        raise ValueError(
            f"{where} must be {p.allowed()}, got unknown key(s) {', '.join(map(str, unknown))}"
        )
    return {k: check(names[k], v, where=f"{where}.{k}") for k, v in value.items()}


def _number(p: Param, value, where: str):
    import numpy as np

    if (
        p.infinite
        and isinstance(value, str)
        and value.strip().lower() in ("inf", ".inf")
    ):
        value = math.inf
    if isinstance(value, bool) or not isinstance(value, int | float | np.number):
        hint = ""
        if isinstance(value, str) and _looks_numeric(value):
            hint = " (YAML reads an exponent without a sign as text: write 5.0e+9)"
        raise ValueError(f"{where} must be {p.allowed()}, got {value!r}{hint}")
    if p.kind == "integer":
        if isinstance(value, float | np.floating) and float(value).is_integer():
            value = int(value)
        if not isinstance(value, int | np.integer):
            raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
        value = int(value)
    else:
        value = float(value)
    if math.isnan(value) or (math.isinf(value) and not (p.infinite and value > 0)):
        raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
    lo, hi = p.low, p.high
    if lo is not None and (value < lo or (p.low_open and value == lo)):
        raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
    if hi is not None and (value > hi or (p.high_open and value == hi)):
        raise ValueError(f"{where} must be {p.allowed()}, got {value!r}")
    return value


def _looks_numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return "e" in text.lower()


def jsonable(obj):
    """``obj`` with every infinite float as the string ``"inf"``/``"-inf"`` (JSON has
    no infinity; :func:`check` reads ``"inf"`` back for keys that allow it)."""
    if isinstance(obj, float) and math.isinf(obj):
        return "inf" if obj > 0 else "-inf"
    if isinstance(obj, Mapping):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    return obj


# ------------------------------------------------------------------ generated files


def schema_of(p: Param, *, describe: bool = True) -> dict:
    """JSON Schema of one key (with its description and default if ``describe``)."""
    out: dict[str, Any] = {}
    if describe and p.description:
        unit = f" [{p.unit}]" if p.unit not in ("", "1") else ""
        out["description"] = p.description.rstrip(".") + unit + "."
    if p.alternatives:
        out["anyOf"] = [schema_of(a, describe=False) for a in p.alternatives]
    elif p.kind == "choice":
        out["enum"] = list(p.choices)
    elif p.kind == "text":
        out["type"] = ["string", "null"] if p.nullable else "string"
    elif p.kind == "mapping":
        out["type"] = ["object", "null"] if p.nullable else "object"
        if p.fields:
            out["additionalProperties"] = False
            out["properties"] = {f.key: schema_of(f) for f in p.fields}
    else:
        kind = "integer" if p.kind == "integer" else "number"
        out["type"] = [kind, "null"] if p.nullable else kind
        if p.low is not None:
            out["exclusiveMinimum" if p.low_open else "minimum"] = p.low
        if p.high is not None:
            out["exclusiveMaximum" if p.high_open else "maximum"] = p.high
    if p.infinite and not p.alternatives and p.shape == "scalar":
        text = out.pop("description", None)
        out = ({"description": text} if text else {}) | {
            "anyOf": [out, {"const": "inf"}]
        }
    if p.shape == "list":
        item = schema_of(_scalar(p), describe=False)
        listed = {"type": "array", "minItems": 1, "items": item}
        forms = [listed, {"type": "string"}] + (
            [{"type": "null"}] if p.nullable else []
        )
        out = ({"description": out["description"]} if "description" in out else {}) | {
            "anyOf": forms
        }
    if describe and (p.default is not None or p.nullable):
        out["default"] = p.default
    return out


__all__ = ["KINDS", "Param", "check", "jsonable", "schema_of"]
