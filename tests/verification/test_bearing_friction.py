"""Sliding bearings at the free end: a slowly pushed span sticks until mu N, then slips.

The fixed bearing (end A) is made longitudinally elastic (k_A = 1e7 N/m) so the span can move;
a longitudinal force F(t) = r t pushes the span towards B. While F < mu N_B (N_B the vertical
dead-load reactions at B = half the span's weight) the friction bearings hold it: the span
moves by micrometres (bristles 1e10 N/m, sticking from the dead-load state on);
after that the B bearings slide with exactly mu N at each bearing and the A spring takes the
rest: x oscillates (span mass on k_A, set off by the ramp) about (F - mu N_B) / k_A with
amplitude r / (k_A w), w = sqrt(k_A / m). Tolerances: while sticking the bearings carry the
whole push (2 % + 1 % of mu N_B: the axial transient of the start); friction force mu N within 0.1 %
while sliding and never above it; displacement within the oscillation amplitude plus 2 %.
"""
from __future__ import annotations

import numpy as np

import bridgetrain as bt
from bridgetrain.pre_analysis import build_span


def test_slowly_pushed_span_sticks_then_slips():
    mu, kA, rate = 0.03, 1e7, 20e3  # -, N/m, N/s
    # bearings on the axis (bearing_height 0): mu N with N the dead-load reaction, which a push
    # below or above the axis would change by its couple
    # rigid substructure (pier_stiffness 0) and stiff bristles (1e10 N/m per bearing): the
    # sticking span moves by micrometres, the fixed end by kA alone
    case = bt.Case.from_dict({"bridge": {"bearing_stiffness_longitudinal": kA, "bearing_height": 0.0,
                                         "pier_stiffness": 0.0, "sliding_bearing_stiffness": 1e10},
                              "nonlinear": {"friction": True, "bearing_friction": mu}})
    system, ctx = build_span(case)
    span, bearings = ctx["span"], ctx["bearings"]
    mid = len(span.handles.bodies) // 2
    sensor = system.node_sensor(span.handles.nodes[-1], "Displacement")
    p = case.span
    N_B = 0.5 * p.mass_per_length * p.length * case.config["solver"]["gravity"]

    def pre(t):
        bearings.update(system, None)   # friction limits mu N from the current reactions
        system.set_load(span.handles.force_loads[mid], [rate * t, 0.0, 0.0])

    friction = [system.object_sensor(el.connector, "Force") for el, _ in bearings.friction]
    system.assemble()
    system.solve_static()
    bearings.after_static(system)   # as the simulation does: friction on, sticking at the static state
    system.set_pre_step(pre)  # after the static solution (the static solver calls it too)
    system.solve_dynamic(6.0, 1e-3, 0.6, 1e-2)
    t, u = system.history(sensor)
    f = np.column_stack([system.history(s_)[1][:, 0] for s_ in friction])
    assert f.shape[1] == 2
    F = rate * t
    # sticking from the dead-load state: no settling (before the elements were switched on
    # after the static solution, the bristles released a stored force in the first steps)
    x = u[:, 0] - u[0, 0]
    stuck = F < 0.98 * mu * N_B
    assert np.abs(x[stuck]).max() < 1e-5  # 1 % of the sliding displacement at 1.2 mu N_B
    slipping = F > 1.05 * mu * N_B
    np.testing.assert_allclose(np.abs(f[slipping]), mu * N_B / 2, rtol=1e-3)
    assert np.abs(f).max() <= mu * N_B / 2 * 1.001
    # while sticking, the two bearings carry the whole push (the A spring does not stretch)
    late_stick = stuck & (F > 0.2 * mu * N_B)
    np.testing.assert_allclose(np.abs(f[late_stick]).sum(axis=1), F[late_stick], rtol=0.02, atol=0.01 * mu * N_B)
    mass = p.mass_per_length * p.length
    amplitude = rate / (kA * np.sqrt(kA / mass))
    assert np.abs(x[slipping] - (F[slipping] - mu * N_B) / kA).max() < 1.02 * amplitude + 0.02 * x.max()
