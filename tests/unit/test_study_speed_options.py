"""A study's speed option (kind "speed": --v-min, --v-max of the resonance study) takes a number
in m/s, as before, or a speed with its unit ("40 km/h"), from the command line and from
Python; a flag the studies read differently shows each study's own help."""
from __future__ import annotations

import pytest

from bridgetrain.errors import ConfigError
from bridgetrain.studies.registry import python_options
from bridgetrain.studies.resonance import STUDY


def option(name: str):
    return next(o for o in STUDY.options if o.name == name)


@pytest.mark.parametrize("text, expected", [("11.5", 11.5), ("40 km/h", 40 / 3.6), ("20 m/s", 20.0)])
def test_speed_flag_in_m_per_s_or_with_its_unit(text, expected):
    assert option("v_min").parse(text) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("text", ["fast", "40 furlongs", "nan"])
def test_a_speed_flag_that_is_no_speed_names_the_flag(text):
    with pytest.raises(ConfigError) as err:
        option("v_max").parse(text)
    assert "--v-max" in str(err.value) and "km/h" in str(err.value)


def test_python_takes_the_same_quantities():
    out = python_options(STUDY, {"v_min": "40 km/h", "v_max": 33.0})
    assert out["v_min"] == pytest.approx(40 / 3.6) and out["v_max"] == 33.0


def test_a_shared_flag_shows_each_studys_help():
    import argparse

    from bridgetrain.cli import _parser

    sub = next(a for a in _parser()._actions if isinstance(a, argparse._SubParsersAction))
    study = sub.choices["study"]
    speeds = next(a for a in study._actions if "--speeds" in a.option_strings)
    assert "hslm:" in speeds.help and "resonance:" in speeds.help
