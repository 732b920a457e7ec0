"""The smooth rail line (models/rail_line.py, components/rail_line.py) and the exact placement
of the rail points on the segments (components/wheel_rail.py).

1. The kernel against Hetenyi's beam on elastic foundation: the rail over a kink of the support
   line (|s|, slope jump 2) rises by integral g |u| du = 1/(2 beta) (Laplace transforms of
   u e^-bu cos bu, u e^-bu sin bu), within 0.5 % (the quadrature); the point stiffness 2k/beta of
   the default bed with a UIC60 rail is the wagon files' track stiffness within 1 %.
2. A smooth deflection of the segment chain (the rigid segments of a sine half-wave): far from
   the kernel's reach of the ends, the rail line follows the chain's smooth line (the sine and
   the chain's O(d^2) offset w'' d^2/24 of the tangent lines) to within 10 % (measured 5 %) of the segments'
   straight lines' deviation from it (the kinks); the kernel keeps polynomials to third order.
3. Load sharing by virtual work: a rail force at midspan reaches the segments as the same
   resultant at the same point (statically equivalent, 1e-9); at an abutment the span takes the
   share of the kernel on the span, integral_0^inf g = 1/2 for a wheel on the abutment line and
   (1 - e^{-b a} cos b a)/2 for a wheel at a before it, within 1e-3 (quadrature).
4. A single wheelset rolling at 10 km/h over the span: no step in its vertical contact force
   larger than 0.5 % of its static load (the issue's), and its variation over the span at most
   half of that on the segments' straight lines.
5. One loaded wagon at 10 km/h (quasi-static): every wheel's Q within 0.2 % of its static value
   on the smooth rail; on the segments' straight lines 0.38 % was measured (the kinks at the
   links), so the bound separates the two.
6. Convergence with the number of segments (R1: 10 loaded wagons, 33.6 m, 80 km/h, linear):
   EN deck acceleration, Delta Q/Q and max M_y at N = 21 and 41 within 2 % (the issue's) with
   the bearings on the axis (the presets' default; measured +0.3 %, -0.2 %, +0.0 %); with the
   bearings 1.8 m below it the EN acceleration moves -2.1 % (bench/bench_rail_line.py --bearings).
"""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain.components.rail_line import RailLine
from bridgetrain.models.presets import wagon_preset
from bridgetrain.models.rail_line import E_STEEL, RAIL_SECTIONS, RailKernel, rail_kernels, rail_line_rows
from bridgetrain.models.span import span_geometry


def _kernels():
    return rail_kernels(bt.Case.from_dict({}).config["track"])


def test_kernel_against_the_beam_on_elastic_foundation():
    vertical, _ = _kernels()
    rise = vertical.smooth(lambda s: np.abs(s), np.array([0.0]))[0]
    assert rise == pytest.approx(1.0 / (2.0 * vertical.beta), rel=5e-3)
    track = bt.Case.from_dict({}).config["track"]
    k_wagon = float(wagon_preset("12-132-loaded")["wheel_rail"]["track_stiffness"])
    k = RailKernel.of(track["bed_modulus_vertical"], E_STEEL * RAIL_SECTIONS["UIC60"][0])
    assert k.point_stiffness(track["bed_modulus_vertical"]) == pytest.approx(k_wagon, rel=0.01)


def _default_rows():
    """(geometry, RailLineRows, vertical kernel) of the default span."""
    case = bt.Case.from_dict({})
    geo = span_geometry(case.span)
    vertical, lateral = _kernels()
    return geo, rail_line_rows(geo, vertical, lateral, case.config["bridge"]["rail_height"]), vertical


def _state_of(geo, w_of_x, slope_of_x):
    state = np.zeros((geo.x_ref.size, 6))
    state[:, 2] = w_of_x(geo.x_ref)
    state[:, 4] = -slope_of_x(geo.x_ref)        # dw/dx = -phi_y
    return state


def test_rail_line_follows_a_smooth_deflection():
    geo, rows, vertical = _default_rows()
    L = geo.x_ref[-1]
    state = _state_of(geo, lambda x: -0.01 * np.sin(np.pi * x / L), lambda x: -0.01 * np.pi / L * np.cos(np.pi * x / L))
    x = np.linspace(8.0, L - 8.0, 777)          # beyond the kernel's reach of the ends' kinks
    r = rows.at(x)
    rail = np.einsum("ns,s->n", r[:, :, 0], state[:, 2]) + np.einsum("ns,s->n", r[:, :, 2], state[:, 4])
    seg = geo.segment_of(x)
    chord = state[seg, 2] - state[seg, 4] * (x - geo.x_ref[seg])
    exact = -0.01 * np.sin(np.pi * x / L)
    # the tangent lines of the segments lie w'' u^2/2 off the curve, on the mean w'' d^2/24: the
    # rail keeps that smooth O(d^2) offset of the chain (the kernel keeps it) and loses the kinks
    d = geo.x_ref[1] - geo.x_ref[0]
    smooth = exact * (1.0 + (np.pi * d / L) ** 2 / 24.0)
    residual, kinks = np.abs(rail - smooth).max(), np.abs(chord - smooth).max()
    print(f"\nsine half-wave: rail line off the chain's smooth line by {residual:.2e} m, the segments' lines by {kinks:.2e} m")
    assert residual < 0.1 * kinks        # measured 5.4 %


def test_load_sharing_is_statically_equivalent_and_passes_the_abutment():
    geo, rows, vertical = _default_rows()
    L = geo.x_ref[-1]
    r = rows.at(np.array([L / 2 + 0.3]))[0]
    forces, moments_y = -r[:, 0], -r[:, 2]       # a unit rail force down (-1) through the rows
    assert forces.sum() == pytest.approx(-1.0, abs=1e-9)
    # moment about y at x = 0: a force F_z at x_i gives -x_i F_z, a moment M_y adds M_y; a force -1 at x gives x
    assert (-(geo.x_ref * forces).sum() + moments_y.sum()) == pytest.approx(L / 2 + 0.3, rel=1e-9)
    beta = vertical.beta
    for a in (0.0, 0.3, 1.0):      # a wheel a before the abutment: the span takes integral_a^inf g = e^-ba cos(ba) / 2
        share = rows.at(np.array([-a]))[0][:, 0].sum()
        assert share == pytest.approx(0.5 * np.exp(-beta * a) * np.cos(beta * a), abs=1e-3), a


def _wheel_force_variation(raw):
    out = {}
    for rail in ("segments", "smooth"):
        case = bt.Case.from_dict({**raw, "track": {"rail_line": rail}})
        r = bt.run(case)
        assert r.ok, r.message
        q, q0 = r["train/wheels/normal_force"], r["train/wheels/static_normal_force"]
        x = np.array([case.motion.position(t) for t in r["time"]])
        on = (x > 0.5) & (x < case.span.length - 0.5)
        out[rail] = (np.abs(q[on] - q0).max() / q0.max(), np.abs(np.diff(q[on], axis=0)).max() / q0.max())
    return out


def test_a_wheelset_at_walking_pace_sees_no_steps_at_the_links():
    # bearings on the axis: with the bearing plane below it the end segments' longitudinal
    # motion under the wheelset adds its own (smooth) variation to both rail lines
    out = _wheel_force_variation({"train": {"kind": "wheelset"}, "motion": {"speed": "10 km/h", "start_position": -3.0},
                                  "bridge": {"bearing_height": 0.0}})
    print("\nwheelset at 10 km/h: max |Q - Q0|/Q0 and largest step, segments / smooth:", out)
    assert out["smooth"][1] < 5e-3
    assert out["smooth"][0] < 0.5 * out["segments"][0]


@pytest.mark.slow
def test_a_wagon_at_walking_pace_is_quasi_static_on_the_smooth_rail():
    out = _wheel_force_variation({"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "10 km/h", "start_position": -1.0}})
    print("\none wagon at 10 km/h: max |Q - Q0|/Q0 and largest step, segments / smooth:", out)
    assert out["smooth"][0] < 2e-3 < out["segments"][0]


@pytest.mark.slow
def test_r1_converges_with_the_number_of_segments():
    bearings, bridge = "on the axis", {"bearing_height": 0.0}     # the eccentric bearing plane: bench/bench_rail_line.py
    values = {}
    for n in (21, 41):
        r = bt.run(bt.Case.from_dict({"train": {"kind": "freight", "wagons": 10}, "motion": {"speed": "80 km/h"},
                                      "bridge": {"segments": n, **bridge}}))
        assert r.ok, r.message
        values[n] = r.summary
    for key in ("max_acceleration_en1990", "max_wheel_unloading", "max_moment"):
        change = values[41][key] / values[21][key] - 1
        print(f"\nR1 linear, bearings {bearings}, {key}: N = 21 {values[21][key]:.5g}, N = 41 {values[41][key]:.5g} ({change:+.2%})")
        assert abs(change) <= 0.02, key


def test_the_rail_line_component_is_off_with_segment_lines():
    case = bt.Case.from_dict({"train": {"kind": "freight", "wagons": 1}, "track": {"rail_line": "segments"}})
    from bridgetrain.components import components_for
    assert not any(isinstance(c, RailLine) for c in components_for(case))
