"""Contact geometry of S1002 on UIC60 (canted 1:40, the Manchester benchmark profiles).

Standard gauge 1435 mm (measured 14 mm below the rail top), flange back distance 1360 mm, tape
circles 70 mm from the flange backs. Rigid profiles, wheelset roll neglected. Checked against the
known behaviour of this pair (Manchester contact benchmark, Shackleton & Iwnicki 2008):
- the rolling-radius difference grows with the lateral shift, and the contact point jumps
  across the gauge corner region before the flange takes over;
- flange contact (contact angle ~70 deg, the S1002 flange angle) first at 6-7.5 mm shift
  (the issue: "near 6-7 mm");
- the equivalent conicity at 3 mm amplitude (harmonic linearisation) lies in the 0.1-0.3 band
  typical of new S1002 on 1:40 rails at nominal gauge.
These are behavioural bounds, not digit-level benchmark values (the benchmark includes roll).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bridgetrain.nonlinear.contact_geometry import contact_table, equivalent_conicity
from bridgetrain.nonlinear.profiles import read_profile_points

DATA = Path(__file__).resolve().parents[1] / "data" / "profiles"


@pytest.fixture(scope="module")
def geometry():
    rail = read_profile_points(DATA / "MBench_UIC60_v3.prr")
    gauge_face = rail[rail[:, 0] < -20]
    y_gauge = float(np.interp(14.0, gauge_face[::-1, 1], gauge_face[::-1, 0]))
    tape_circle = (1360 / 2 + 70) - (1435 / 2 - y_gauge)
    shifts = np.linspace(-10.0, 10.0, 201)
    dr, angle, _ = contact_table(rail, tape_circle, shifts)
    return shifts, dr, angle


def test_rolling_radius_difference_grows_with_the_shift(geometry):
    u, dr, _ = geometry
    pos = u >= -1e-12
    assert np.all(np.diff(dr[pos]) >= -1e-9)
    np.testing.assert_allclose(dr + dr[::-1], 0.0, atol=1e-9)  # antisymmetric: shifts are symmetric about 0


def test_flange_contact_appears_between_6_and_7_5_mm(geometry):
    u, _, angle = geometry
    flange = np.abs(np.degrees(angle)) > 60.0
    first = u[np.argmax(flange & (u >= 0))]
    assert 6.0 <= first <= 7.5
    assert np.abs(np.degrees(angle[flange])).max() == pytest.approx(70.0, abs=1.0)


def test_equivalent_conicity_at_3_mm(geometry):
    u, dr, _ = geometry
    assert 0.1 < equivalent_conicity(u, dr, 3.0) < 0.3
