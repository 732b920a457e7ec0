"""Hertz contact from curvatures vs the reference table (E = 210 GPa, nu = 0.3).

Rows of tests/data/contact/hertz_table.txt for the wheel R0.475 on rail crowns R0.300 and
R0.500, the rail shoulder R0.080, a worn tread R-0.5 and the S1002 tread R-0.319, at 30, 50 and
115 kN: semi-axes a, b, approach delta and K_h. Tolerance 1 % (the table gives 3-4 digits).
The non-Hertzian flange-root row is left out (the table says so itself).
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from bridgetrain.nonlinear.hertz import hertz, relative_curvatures

TABLE = Path(__file__).resolve().parents[1] / "data" / "contact" / "hertz_table.txt"
ROW = re.compile(r"wheel R0\.475 (?P<tread>.+?) / rail (?:crown )?R(?P<rail>[\d.]+).*?a=\s*(?P<a>[\d.]+) mm b=\s*(?P<b>[\d.]+) mm"
                 r".*?delta=\s*(?P<d>[\d.]+) um Kh=(?P<kh>[\d.e+]+)")


def _rows():
    load = None
    for line in TABLE.read_text().splitlines():
        m = re.match(r"Wheel load N = (\d+) kN", line)
        if m:
            load = float(m.group(1)) * 1e3
            continue
        m = ROW.search(line)
        if m and "non-Hertzian" not in line:
            tread = m.group("tread")
            r_prof = math.inf if "conical" in tread else -float(re.search(r"R~?-?([\d.]+)", tread.split("tread")[-1] if "S1002" in tread else tread).group(1))
            yield load, r_prof, float(m.group("rail")), m


@pytest.mark.parametrize("load,r_profile,r_rail,m", list(_rows()))
def test_hertz_table_row(load, r_profile, r_rail, m):
    A, B = relative_curvatures(0.475, r_profile, r_rail)
    c = hertz(load, A, B)
    assert c.a * 1e3 == pytest.approx(float(m.group("a")), rel=0.01)
    assert c.b * 1e3 == pytest.approx(float(m.group("b")), rel=0.01)
    assert c.delta * 1e6 == pytest.approx(float(m.group("d")), rel=0.01)
    assert c.kh == pytest.approx(float(m.group("kh")), rel=0.01)


def test_table_rows_were_read():
    assert len(list(_rows())) == 15
