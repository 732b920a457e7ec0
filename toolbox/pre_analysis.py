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
    F_z, M_x, M_y at each segment reference point (3 N linear static solutions of the same span
    model without dead load), and the segment geometry."""
    system, ctx = build_span(case.with_changes({"nonlinear.friction": False}), gravity=False)
    span = ctx["span"]
    system.assemble()
    geo = span.geometry
    i_mid, local = span.midspan()
    body = span.handles.bodies[i_mid]
    n = geo.x_ref.size
    out = np.zeros((n, 3))
    unit = 1.0e5
    for i in range(n):
        for col, (slot, axis) in enumerate(((0, 2), (1, 0), (1, 1))):
            forces, moments = np.zeros((n, 3)), np.zeros((n, 3))
            (forces if slot == 0 else moments)[i, axis] = unit
            span.loads.loaded = np.ones(n, dtype=bool)          # write every segment
            span.loads.add_segment_loads(forces, moments)
            span.loads.flush(system)
            system.solve_static()
            out[i, col] = float(system.body_point_output(body, "Displacement", local)[2]) / unit
    return out, geo
