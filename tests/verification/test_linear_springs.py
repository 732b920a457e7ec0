"""The linear spring-dampers (toolbox/linear_springs.py) against Exudyn's geometrically exact
ObjectConnectorRigidBodySpringDamper on the same system: ground - body A - body B, with
arms off the bodies' reference points, full 6x6 stiffness with couplings and damping.

- Linearised system: Exudyn's ComputeLinearizedSystem of both systems at the reference gives
  the same K and D. Tolerance 1e-6 of the largest entry: the connector's Jacobian is Exudyn's
  numerical differentiation (relative step ~1e-7, its truncation error ~1e-7); the linear
  item's is analytic, so a Jacobian counted twice or not at all (the user-function path of
  ObjectGenericODE2) fails by 100 %.
- Statics under a load: the two solutions differ only by second-order terms, so their
  difference over the response is of the order of the rotations (within 3x the largest angle:
  measured 2.4x at 1 kN, 5e-3 rad) and falls in proportion to the load: at least 50x for the
  100x smaller load (second order: 100x; measured 99x).
- Dynamics of a small free vibration: the two histories within 1e-4 of their amplitude (the
  amplitude's rotations ~1e-5 rad: second-order terms 1e-5 of the response), and the linear
  system's modified Newton needs one Jacobian for the whole run.
"""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain.system as system_layer

K = np.diag([4e6, 3e6, 5e6, 2e5, 3e5, 1e5])
K[0, 4] = K[4, 0] = 2e4          # coupled terms: K is a full matrix
K[1, 3] = K[3, 1] = -1e4
D = 1e-3 * K


def two_bodies(small_rotations: bool, load: float = 0.0):
    """(system, node A, node B, force load on B): A on the ground, B on A, both by spring-dampers
    with arms; ``load`` [N] on B at an offset point (and a torque of load x 0.5 m)."""
    s = system_layer.System()
    ground = s.add_ground()
    node_a, body_a = s.add_rigid_body([1.0, 0.2, 1.5], 800.0, [60.0, 80.0, 90.0, 0.0, 0.0, 0.0])
    node_b, body_b = s.add_rigid_body([1.4, -0.1, 2.3], 500.0, [30.0, 40.0, 50.0, 0.0, 0.0, 0.0])
    joint_a = np.array([0.7, 0.1, 1.2])      # the first connection's point (global)
    joint_b = np.array([1.2, 0.0, 1.9])
    s.add_spring_damper(s.add_frame(ground, joint_a), s.add_frame(body_a, joint_a - [1.0, 0.2, 1.5]), K, D,
                        small_rotations=small_rotations)
    s.add_spring_damper(s.add_frame(body_a, joint_b - [1.0, 0.2, 1.5]), s.add_frame(body_b, joint_b - [1.4, -0.1, 2.3]),
                        0.5 * K, 0.5 * D, small_rotations=small_rotations)
    point = s.add_frame(body_b, [0.3, 0.2, -0.1])
    force = s.add_force(point, [load, -0.5 * load, 0.8 * load])
    s.add_torque(point, [0.2 * load, 0.5 * load, -0.3 * load])
    return s, node_a, node_b, force


@pytest.mark.parametrize("project", [False])
def test_linearised_system_equals_the_connectors(project):
    mats = []
    for small in (True, False):
        s, *_ = two_bodies(small)
        s.assemble()
        _m, k, d, _n = s.linearized_system(project=project)
        mats.append((k, d))
        s.close()
    (k_lin, d_lin), (k_ref, d_ref) = mats
    assert np.abs(k_lin - k_ref).max() <= 1e-6 * np.abs(k_ref).max()
    assert np.abs(d_lin - d_ref).max() <= 1e-6 * np.abs(d_ref).max()


def static_coordinates(small: bool, load: float) -> np.ndarray:
    """The static coordinates (displacements [m], angles [rad] of A and B) under ``load``."""
    s, *_ = two_bodies(small, load)
    s.assemble()
    s.solve_static()
    q = s.coordinates().copy()
    s.close()
    return q


def test_statics_differ_by_second_order_terms_only():
    rel, angle = {}, {}
    for load in (1e3, 10.0):
        lin, exact = static_coordinates(True, load), static_coordinates(False, load)
        rel[load] = np.abs(lin - exact).max() / np.abs(exact).max()
        angle[load] = np.abs(exact.reshape(-1, 6)[:, 3:]).max()
    assert all(rel[load] <= 3.0 * angle[load] for load in rel), (rel, angle)
    assert rel[1e3] >= 50.0 * rel[10.0], rel       # the difference is second order in the load


def test_small_free_vibration_equals_the_connectors():
    out = {}
    for small in (True, False):
        s, node_a, node_b, _ = two_bodies(small)
        sensors = [s.node_sensor(n, v) for n in (node_a, node_b) for v in ("Displacement", "Rotation")]
        s.assemble()
        v0 = s.initial_velocities()
        v0[:] = 1e-4 * np.array([1.0, -0.5, 0.8, 0.2, -0.3, 0.1] * 2)      # m/s, rad/s
        s.set_initial_velocities(v0)
        s.solve_dynamic(0.3, 2e-4, 0.9)
        out[small] = (np.column_stack([s.history(h)[1] for h in sensors]), s.solver_statistics())
        s.close()
    (lin, stats), (exact, _) = out[True], out[False]
    assert np.abs(lin - exact).max() <= 1e-4 * np.abs(exact).max()
    assert stats["jacobian_updates"] == 1, stats
