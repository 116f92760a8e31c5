"""Presets and config files: TOML in ``templates/``, shipped as package data.

A scenario TOML names an ``engine``, a ``rocket`` and a ``payload`` preset and may override any
input in an ``[inputs]`` table. A user's config file has the same form. Without a preset or a
config, :func:`paper_scenario` gives each method the inputs of its own figure.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

from ..errors import InvalidInputs, PresetError
from .params import Inputs, Scenario

PARTS = {"engine": "engines", "rocket": "rockets", "payload": "payloads"}


def _templates():
    """The templates folder: package data of an installed rocketsheet.

    In a source checkout run without installing, ``rocketsheet.templates`` does not exist as a
    package, so fall back to the ``templates/`` folder beside the package (never the cwd).
    """
    try:
        return resources.files("rocketsheet.templates")
    except ModuleNotFoundError:
        return Path(__file__).resolve().parents[2] / "templates"


def _load_toml_text(text: str, where: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise PresetError(f"{where} is not valid TOML: {e}") from None


def list_presets(kind: str = "scenarios") -> list[str]:
    """Names of the presets of one kind: scenarios, engines, rockets or payloads."""
    folder = _templates() / kind
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _read_preset(kind: str, name: str) -> dict[str, Any]:
    if name not in list_presets(kind):
        raise PresetError(f"no {kind[:-1]} preset {name!r}; choose from "
                          f"{', '.join(list_presets(kind))}")
    text = (_templates() / kind / f"{name}.toml").read_text(encoding="utf-8")
    return _load_toml_text(text, f"preset {kind}/{name}.toml")


def _values_from(doc: Mapping[str, Any], where: str) -> dict[str, Any]:
    """Flatten a scenario document into Inputs field values."""
    values: dict[str, Any] = {}
    for part, kind in PARTS.items():
        if part in doc:
            if not isinstance(doc[part], str):
                raise PresetError(f"{where}: {part} must name a preset")
            values.update(_read_preset(kind, doc[part]))
    extra = doc.get("inputs", {})
    if not isinstance(extra, dict):
        raise PresetError(f"{where}: [inputs] must be a table")
    values.update(extra)
    values.update({k: v for k, v in doc.items() if k not in PARTS and k != "inputs"})
    unknown = sorted(set(values) - set(Inputs.field_names()))
    if unknown:
        raise PresetError(f"{where}: unknown input {unknown[0]!r}; known inputs are "
                          f"{', '.join(Inputs.field_names())}")
    return values


def inputs_from_values(values: Mapping[str, Any], where: str) -> Inputs:
    try:
        return Inputs(**values)
    except InvalidInputs as e:
        raise PresetError(f"{where}: {e}") from None


def load_preset(name: str) -> Inputs:
    """The inputs of a scenario preset."""
    return inputs_from_values(_values_from(_read_preset("scenarios", name), name), name)


def config_inputs(text: str, where: str) -> Inputs:
    """The inputs of a user's TOML config file (same form as a scenario preset), given its
    text (xlsx.textfile reads the file); ``where`` names it in messages."""
    return inputs_from_values(_values_from(_load_toml_text(text, where), where), where)


def paper_scenario() -> Scenario:
    """The paper's own inputs: Figure 22, Figure 23 and Figure 31 for their methods."""
    return Scenario("paper", load_preset("figure22"), load_preset("figure23"),
                    load_preset("figure31"), ("figure22", "figure23", "figure31"))


def resolve_scenario(preset: str | None = None, config_text: str | None = None,
                     overrides: Mapping[str, Any] | None = None,
                     config_name: str = "config") -> Scenario:
    """The scenario a command runs: paper's default, a preset or a config file's text (named
    ``config_name``), then overrides."""
    if preset and config_text is not None:
        raise PresetError("give a preset or a config file, not both")
    if config_text is not None:
        scenario = Scenario.uniform(config_name, config_inputs(config_text, config_name))
    elif preset:
        scenario = Scenario.uniform(preset, load_preset(preset))
    else:
        scenario = paper_scenario()
    if overrides:
        def apply(p: Inputs) -> Inputs:
            try:
                return p.replace(**overrides)
            except InvalidInputs as e:
                raise PresetError(str(e), e) from None
        scenario = scenario.map(apply)
    return scenario


def field_log_text() -> str:
    """Table 1 as shipped: ``templates/fall2015_field_log.csv``."""
    return (_templates() / "fall2015_field_log.csv").read_text(encoding="utf-8")


def input_defaults() -> str:
    """The `inputs` table: each input's option, field, unit, the value each method uses by
    default (its own figure's), and its meaning, under a header."""
    import dataclasses
    paper = paper_scenario()
    rows = [("option", "field", "unit", "default", "meaning")]
    for f in dataclasses.fields(Inputs):
        values = [getattr(p, f.name) for p in (paper.simplified, paper.numerical,
                                               paper.web_numerical)]
        shown = [f"{v:g}" if isinstance(v, float) else str(v) for v in values]
        if len(set(shown)) == 1:
            default = shown[0]
        else:
            default = " / ".join(shown)
        unit = f.metadata["unit"] if f.metadata["unit"] not in ("", "1") else ""
        rows.append((f"--{f.metadata['cli']}", f.name, unit, default, f.metadata["doc"]))
    widths = [max(len(r[i]) for r in rows) for i in range(4)]
    lines = ["Inputs, SI units. Defaults: each method's own figure (Figure 22 / Figure 23 / "
             "Figure 31 where they differ); --preset or --config replaces them for every "
             "method."]
    for r in rows:
        lines.append("  ".join(f"{r[i]:<{widths[i]}}" for i in range(4)) + "  " + r[4])
    return "\n".join(lines)
