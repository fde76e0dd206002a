"""The config schema and the code agree on every scenario key and default."""

from pathlib import Path

import yaml

from bdpd.scenario import DEFAULTS
from bdpd.study import validate_study

REPO = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load(
    (REPO / "workflow" / "schemas" / "config.schema.yaml").read_text()
)


def test_schema_defaults_equal_scenario_defaults():
    sections = SCHEMA["properties"]["defaults"]["properties"]
    assert set(sections) == set(DEFAULTS)
    for name, section in sections.items():
        props = section["properties"]
        assert set(props) == set(DEFAULTS[name]), name
        for key, spec in props.items():
            assert "description" in spec, f"{name}.{key} has no description"
            assert spec["default"] == DEFAULTS[name][key], f"{name}.{key}"


def test_every_top_level_key_is_described():
    for key, spec in SCHEMA["properties"].items():
        assert spec.get("description"), key
    study = SCHEMA["properties"]["studies"]["additionalProperties"]["properties"]
    for key, spec in study.items():
        assert spec.get("description"), key


def test_shipped_configs_are_valid():
    for name in ("config.yaml", "smoke.yaml"):
        cfg = yaml.safe_load((REPO / "config" / name).read_text())
        for study, spec in cfg["studies"].items():
            validate_study(study, spec, cfg.get("defaults", {}))
