"""Parsing of quantities given with units at the input boundary; everything inside is SI."""
from __future__ import annotations

import re

_SPEED_FACTORS = {"m/s": 1.0, "km/h": 1.0 / 3.6, "kmh": 1.0 / 3.6, "kph": 1.0 / 3.6, "mph": 0.44704}
_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z/]*)\s*$")


def parse_speed(value) -> float:
    """Speed in m/s from a number (m/s) or a string such as ``"80 km/h"``, ``"22.2 m/s"``.

    Raises ``ValueError`` with the accepted forms when the text cannot be read.
    """
    if isinstance(value, bool):
        raise ValueError("a speed is a number in m/s or a string like '80 km/h'")
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        m = _NUMBER_UNIT.match(value)
        if m:
            unit = m.group(2).lower() or "m/s"
            if unit in _SPEED_FACTORS:
                return float(m.group(1)) * _SPEED_FACTORS[unit]
    raise ValueError("a speed is a number in m/s or a string like '80 km/h' (units: m/s, km/h, mph)")


def kmh(speed_m_s: float) -> float:
    """Speed in km/h from m/s."""
    return speed_m_s * 3.6


def finite_floats(text: str, name: str) -> list[float]:
    """Comma-separated finite numbers (ConfigError naming ``name`` otherwise)."""
    import math

    from bridgetrain.errors import ConfigError

    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ConfigError(name, text, "comma-separated numbers") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise ConfigError(name, text, "comma-separated finite numbers")
    return values
