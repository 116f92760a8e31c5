"""Input validation and presets."""

from __future__ import annotations

import dataclasses

import pytest

from rocketsheet.errors import InvalidInputs, PresetError
from rocketsheet.model.params import Inputs, cli_message
from rocketsheet.model.presets import (config_inputs, list_presets, load_preset, paper_scenario,
                                       resolve_scenario)
from rocketsheet.xlsx.textfile import read_text


@pytest.mark.parametrize("changes, message", [
    ({"rest_mass_kg": 0.0}, "rest_mass_kg = 0 kg: it must be >= 0.0001 and <= 100000"),
    ({"rest_mass_kg": -1.0}, "rest_mass_kg = -1 kg: it must be >= 0.0001 and <= 100000"),
    ({"dt_s": 0.0}, "dt_s = 0 s: it must be >= 0.0001 and <= 1"),
    ({"dt_s": 2.0, "burn_time_s": 3.0}, "dt_s = 2 s: it must be >= 0.0001 and <= 1"),
    ({"drag_coefficient": 1e308}, "drag_coefficient = 1e+308: it must be >= 1e-09 and <= 100"),
    ({"g_mps2": 1e-300}, "g_mps2 = 1e-300 m/s^2: it must be >= 0.1 and <= 1000"),
    ({"dt_s": 0.5, "burn_time_s": 0.3, "total_impulse_ns": 3}, "dt_s = 0.5 s is longer than burn_time_s = 0.3 s"),
    ({"burn_time_s": 0.0}, "burn_time_s = 0 s: it must be > 0 and <= 1000"),
    ({"total_impulse_ns": 1.98}, "the rocket does not leave the pad: thrust 1.2 N < weight 2.413 N"),
    ({"propellant_mass_kg": 0.3}, "propellant mass 0.3 kg is not less than the launch mass 0.246 kg"),
    ({"thrust_cutoff": "after"}, "thrust_cutoff must be one of through, before, not 'after'"),
    ({"g_mps2": float("nan")}, "g_mps2 must be a finite number, not nan"),
    ({"diameter_m": "wide"}, "diameter_m must be a number, not 'wide'"),
])
def test_invalid_inputs_have_clear_messages(changes, message):
    with pytest.raises(InvalidInputs) as e:
        Inputs(**changes)
    assert str(e.value) == message


def test_messages_name_the_option_on_the_command_line():
    """A config file spells an input dt_s; the command line --dt."""
    with pytest.raises(InvalidInputs) as e:
        Inputs(dt_s=0.5, burn_time_s=0.3, total_impulse_ns=3)
    assert cli_message(e.value) == "--dt = 0.5 s is longer than --burn-time = 0.3 s"
    with pytest.raises(InvalidInputs) as e:
        Inputs(rocket_name=3)
    assert cli_message(e.value) == "--rocket-name must be text, not 3"


@pytest.mark.parametrize("field", ["air_density_kgm3", "drag_coefficient"])
def test_zero_drag_is_refused_with_the_reason(field):
    """The Fehskens-Malewicki equations divide by k = 1/2 rho Cd A: rho = 0 or Cd = 0 was a
    ZeroDivisionError traceback in solve and four #DIV/0! in a built key."""
    with pytest.raises(InvalidInputs, match="must be >= 1e-09 and <= 1000? .the "
                                            "Fehskens-Malewicki equations divide by k"):
        Inputs(**{field: 0.0})
    Inputs(**{field: 1e-9})           # almost drag-free is fine


def test_inputs_are_frozen_and_documented():
    p = Inputs()
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.dt_s = 0.1  # type: ignore[misc]
    for name, _cli, unit, doc in Inputs.describe():
        assert doc, name
        if name.endswith(("_kg", "_s", "_m", "_ns", "_mps2", "_kgm3")):
            assert unit, name


def test_presets_are_package_data():
    assert {"figure22", "figure23", "figure26", "figure31"} <= set(list_presets())
    assert {"d12-5_manufacturer", "d12-5_nar", "d12-5_paper"} <= set(list_presets("engines"))
    assert {"big_dog", "skytrax"} <= set(list_presets("rockets"))
    assert list_presets("payloads") == ["altimeter_two"]
    assert load_preset("figure26").burn_time_s == 2.16
    assert load_preset("figure22").propellant_mass_kg == 0.025  # Figure 22's own value


def test_engine_presets_state_their_source():
    from importlib.resources import files
    templates = files("rocketsheet.templates")          # the package data pyproject ships
    for kind in ("engines", "rockets", "payloads", "scenarios"):
        for name in list_presets(kind):
            text = (templates / kind / f"{name}.toml").read_text()
            assert text.startswith("#"), f"{kind}/{name} has no source comment"


def test_paper_scenario_uses_each_figure():
    s = paper_scenario()
    assert s.simplified.propellant_mass_kg == 0.025
    assert s.numerical.propellant_mass_kg == 0.021
    assert s.web_numerical.g_mps2 == 9.8
    assert round(s.web_numerical.launch_mass_kg, 4) == 0.2902


def load_config(path):
    return config_inputs(read_text(path, "config"), str(path))


def test_overrides_and_config(tmp_path):
    s = resolve_scenario("figure23", None, {"dt_s": 0.01})
    assert s.numerical.dt_s == s.simplified.dt_s == 0.01
    cfg = tmp_path / "mine.toml"
    cfg.write_text('rocket = "big_dog"\nengine = "d12-5_nar"\npayload = "altimeter_two"\n'
                   '[inputs]\nburn_time_s = 2.0\n')
    p = load_config(cfg)
    assert p.total_impulse_ns == 16.84 and p.burn_time_s == 2.0
    cfg.write_text("[inputs]\nbogus_kg = 1\n")
    with pytest.raises(PresetError, match="unknown input 'bogus_kg'"):
        load_config(cfg)
    cfg.write_text("not = toml = at all")
    with pytest.raises(PresetError, match="is not valid TOML"):
        load_config(cfg)
    with pytest.raises(PresetError, match="no scenario preset 'nope'"):
        resolve_scenario("nope")


def test_field_log_keeps_every_value_and_flag():
    """Table 1: 27 launches; flags C (launch 7), S (15), P (12, total time), '?' and 'n/a'."""
    from rocketsheet.model.fieldlog import field_log_stats, read_field_log
    log = read_field_log()
    assert len(log) == 27
    by = {ln.sequence: ln for ln in log}
    assert by[7].values["apogee_m"] == 82 and by[7].flags["apogee_m"] == "C"
    assert by[15].values["apogee_m"] == 91 and by[15].flags["apogee_m"] == "S"
    assert by[12].values["total_flight_time_s"] == 11.9 and by[12].flags["total_flight_time_s"] == "P"
    assert by[1].values["launch_mass_kg"] is None and by[1].flags["launch_mass_kg"] == "?"
    assert by[27].values["coast_time_s"] is None and by[27].flags["coast_time_s"] == "?"
    assert by[27].rocket_id == "W?" and by[27].rocket_id_flag == "?"
    assert by[6].values["apogee_to_eject_s"] is None and by[6].flags["apogee_to_eject_s"] == "n/a"
    st = field_log_stats(log)
    a = st["apogee_m"]
    assert (a.count, round(a.mean, 2), round(a.stdev, 2), a.minimum, a.maximum) == (27, 97.67, 8.63, 80, 113)
    t = st["thrust_time_s"]
    assert (t.count, round(t.mean, 3), round(t.stdev, 3)) == (27, 2.153, 0.202)
    m = st["launch_mass_kg"]
    assert (m.count, round(m.mean, 4), round(m.stdev, 4)) == (26, 0.2397, 0.0058)
    assert round(m.maximum - m.minimum, 3) == 0.025
