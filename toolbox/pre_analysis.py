"""Pre-analyses of the span model that a run uses: the span's dead-load shape (the precamber
of the rails) and the midspan influence coefficients (the static reference of the DAF). Each
builds its own span in a separate system (toolbox/system.py) and solves it statically."""
from __future__ import annotations

import numpy as np


def build_span(case, gravity: bool = True):
    """(system, Context) with the span and its bearings built (not assembled)."""
    from bridgetrain.components.base import Context
    from bridgetrain.components.span import Bearings, Span
    from bridgetrain.system import System

    system, ctx = System(), Context(case)
    for component in (Span(case, gravity), Bearings(case)):
        component.build(system, ctx)
    return system, ctx


def span_dead_load_shape(case):
    """(camber (N, 3): u_z, phi_x, phi_y per segment; normals (N, 3)) of the span alone under
    its own weight, from a separate static solution of the span model."""
    system, ctx = build_span(case)
    system.assemble()
    system.solve_static()
    q = system.coordinates()
    nodes = ctx["span"].handles.nodes
    idx = np.array([system.node_index(n) for n in nodes], dtype=int)
    normals = np.array([system.node_output(n, "RotationMatrix").reshape(3, 3)[2] for n in nodes])
    return np.column_stack([q[idx + 2], q[idx + 3], q[idx + 4]]), normals


def midspan_influence(case) -> tuple[np.ndarray, object]:
    """Influence coefficients (N, 3) [m per N, m per N m] of the midspan vertical displacement for
    F_z, M_x, M_y at each segment reference point: the same span model without dead load,
    linearised at its reference configuration, bearings projected out, one factorisation for
    all 3 N unit loads (toolbox/system.py linear_static). The midspan point sits at ``local``
    from its segment's reference point: w = u_z - phi_y x_local (small rotations). Agrees with 3 N
    separate static solutions to 3e-9 (measured at N = 21 and 41) at a cost that grows gently with N."""
    system, ctx = build_span(case.with_changes({"nonlinear.friction": False}), gravity=False)
    span = ctx["span"]
    system.assemble()
    geo = span.geometry
    n = geo.x_ref.size
    index = np.array([system.node_index(node) for node in span.handles.nodes], dtype=int)
    loads = np.zeros((system.coordinates().size, 3 * n))
    for i in range(n):   # F_z, then moments about x and y (the Tait-Bryan rotation coordinates at 0)
        for col, offset in enumerate((2, 3, 4)):
            loads[index[i] + offset, 3 * i + col] = 1.0
    u = system.linear_static(loads)
    i_mid, local = span.midspan()
    w = u[index[i_mid] + 2] - u[index[i_mid] + 4] * local[0]
    return w.reshape(n, 3), geo
