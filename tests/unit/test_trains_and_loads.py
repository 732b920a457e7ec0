"""HSLM generator vs the reference axle files; wagon axles; moving-load distribution; motion."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bridgetrain.models.hslm import TABLE_E1, hslm_train
from bridgetrain.models.motion import SpeedProfile
from bridgetrain.models.moving_loads import segment_loads
from bridgetrain.models.span import SpanParameters, span_geometry
from bridgetrain.models.trains import wagon_axles

DATA = Path(__file__).resolve().parents[1] / "data" / "hslm"


@pytest.mark.parametrize("name", list(TABLE_E1))
def test_hslm_generator_matches_reference_files(name):
    ref = np.loadtxt(DATA / f"a{int(name[1:]):02d}.def")
    x, p = hslm_train(name)
    n, D, d, P = TABLE_E1[name]
    assert x.size == 2 * n + 14 == ref.shape[0]
    np.testing.assert_allclose(x, ref[:, 0], atol=1e-4)  # files give 4 decimals
    np.testing.assert_allclose(p, ref[:, 1], rtol=0)


def test_wagon_axles_geometry():
    x, p = wagon_axles("12-132-loaded", 3)
    assert x.size == 12 and x[0] == 0.0
    np.testing.assert_allclose(np.diff(x[:4]), [1.85, 8.65 - 1.85, 1.85])
    np.testing.assert_allclose(x[4] - x[0], 13.92)  # wagons repeat every length over couplers
    assert p.sum() == pytest.approx(3 * 93.5e3 * 9.80665)


def _geometry(N=11, L=20.0):
    return span_geometry(SpanParameters(length=L, segments=N, mass_per_length=1e3, torsional_inertia=1e3,
                                        EI_vertical=1e9, EI_lateral=1e9, GJ=1e9, EA=1e9))


def test_segment_loads_are_statically_equivalent():
    geo = _geometry()
    rng = np.random.default_rng(1)
    x = np.concatenate([rng.uniform(0, 20, 30), [-3.0, 25.0]])  # two axles off the span
    P = rng.uniform(5e4, 2e5, x.size)
    f, m = segment_loads(x, P, geo, eccentricity=0.3)
    on = (x >= 0) & (x <= 20)
    assert f[:, 2].sum() == pytest.approx(-P[on].sum())
    # moment about the span start (y axis): sum of x_i F_i + M_i equals sum of x P
    moment_y = (geo.x_ref * -f[:, 2]).sum() + m[:, 1].sum()
    assert moment_y == pytest.approx((x[on] * P[on]).sum())
    assert m[:, 0].sum() == pytest.approx(-0.3 * P[on].sum())


def test_segment_of_switches_at_the_cuts():
    geo = _geometry()
    d = geo.d
    assert list(geo.segment_of(np.array([0.0, d / 2 - 1e-9, d / 2 + 1e-9, 20.0]))) == [0, 0, 1, 10]


def test_speed_profile_braking_stops_and_stays():
    sp = SpeedProfile(speed=20.0, acceleration=-2.0)
    assert sp.stop_time == 10.0
    assert sp.position(10.0) == pytest.approx(100.0) and sp.position(15.0) == pytest.approx(100.0)
    assert sp.velocity(12.0) == 0.0
    assert sp.time_to_reach(64.0) == pytest.approx(4.0)  # 20 t - t^2 = 64
    assert np.isinf(sp.time_to_reach(101.0))
