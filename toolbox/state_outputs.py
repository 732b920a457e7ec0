"""Outputs computed from the recorded state (coordinates q, velocities q_t, accelerations q_tt
of the ODE2 vector at every output time) instead of Exudyn sensors, with the formulas Exudyn
1.13 itself evaluates (its sources: NodeRigidBodyRxyz, MarkerBodyRigid,
ObjectConnectorRigidBodySpringDamper without the intrinsic formulation):

- Tait-Bryan xyz node, angles theta = reference + coordinates: global angular velocity
  omega = G(theta) theta_t, angular acceleration G theta_tt + G_t theta_t, with
  G = [[1, 0, s1], [0, c0, -s0 c1], [0, s0, c0 c1]] (c_i = cos theta_i, s_i = sin theta_i);
- a body frame at local point l: p = x_ref + u + A l, v = u_t + omega x (A l), orientation A
  (models/rigid.rotation_xyz), A and omega computed once per node;
- spring-damper between frames 0 and 1: u = (A0^T (p1 - p0), rotxyz(A0^T A1)),
  u_t = (A0^T (v1 - v0), A0^T (omega1 - omega0)), f = K (u - offset) + D u_t in frame-0 axes:
  ForceLocal f[0:3] [N], TorqueLocal f[3:6] [N m].

Writing a sensor costs Exudyn 0.55 us for a spring-damper's force and 0.13 us for a node
quantity at every output step (measured here); the record costs one copy of q, q_t, q_tt.
tests/verification/test_state_outputs.py compares every output against Exudyn's sensors.
"""
from __future__ import annotations

import numpy as np

from bridgetrain.models.rigid import rotation_xyz

NODE_VARIABLES = ("Displacement", "Velocity", "Acceleration", "Rotation", "AngularVelocity", "AngularAcceleration")
GENERIC_VARIABLES = {"Coordinates": 0, "Coordinates_t": 1, "Coordinates_tt": 2}
SPRING_VARIABLES = {"ForceLocal": slice(0, 3), "TorqueLocal": slice(3, 6)}


def g_matrix(theta: np.ndarray) -> np.ndarray:
    """(..., 3, 3) G of Tait-Bryan xyz angles (..., 3) [rad]: omega (global) = G theta_t."""
    c0, s0 = np.cos(theta[..., 0]), np.sin(theta[..., 0])
    c1, s1 = np.cos(theta[..., 1]), np.sin(theta[..., 1])
    g = np.zeros(theta.shape[:-1] + (3, 3))
    g[..., 0, 0] = 1.0
    g[..., 0, 2] = s1
    g[..., 1, 1] = c0
    g[..., 1, 2] = -s0 * c1
    g[..., 2, 1] = s0
    g[..., 2, 2] = c0 * c1
    return g


def g_matrix_rate(theta: np.ndarray, theta_t: np.ndarray) -> np.ndarray:
    """(..., 3, 3) dG/dt at angles theta (..., 3) [rad] and rates theta_t [rad/s]."""
    c0, s0 = np.cos(theta[..., 0]), np.sin(theta[..., 0])
    c1, s1 = np.cos(theta[..., 1]), np.sin(theta[..., 1])
    d0, d1 = theta_t[..., 0], theta_t[..., 1]
    g = np.zeros(theta.shape[:-1] + (3, 3))
    g[..., 0, 2] = c1 * d1
    g[..., 1, 1] = -s0 * d0
    g[..., 1, 2] = -c0 * c1 * d0 + s0 * s1 * d1
    g[..., 2, 1] = c0 * d0
    g[..., 2, 2] = -s0 * c1 * d0 - c0 * s1 * d1
    return g


def angular_velocity(theta: np.ndarray, theta_t: np.ndarray) -> np.ndarray:
    """(n, 3) global angular velocity G(theta) theta_t [rad/s] of Tait-Bryan xyz angles (n, 3)."""
    return np.einsum("nij,nj->ni", g_matrix(theta), theta_t)


def rotxyz(r: np.ndarray) -> np.ndarray:
    """(..., 3) Tait-Bryan xyz angles [rad] of rotation matrices (..., 3, 3), Exudyn's
    RotationMatrix2RotXYZ (at the singularity cos(theta_1) = 0: theta_0 = 0)."""
    c1 = np.sqrt(r[..., 1, 2] ** 2 + r[..., 2, 2] ** 2)
    regular = c1 > 1e-14
    out = np.empty(r.shape[:-2] + (3,))
    out[..., 1] = np.arctan2(r[..., 0, 2], c1)
    out[..., 0] = np.where(regular, np.arctan2(-r[..., 1, 2], r[..., 2, 2]), 0.0)
    out[..., 2] = np.where(regular, np.arctan2(-r[..., 0, 1], r[..., 0, 0]), np.arctan2(r[..., 1, 0], r[..., 1, 1]))
    return out


def node_output(variable: str, q, v, a, index: int, reference_position, reference_rotation) -> np.ndarray:
    """(n, 3) ``variable`` of a Tait-Bryan xyz rigid-body node whose coordinates start at
    ``index`` in the recorded q, v, a (n, n_ode2) (NODE_VARIABLES; displacement from the
    reference [m], velocity [m/s], acceleration [m/s2], angles [rad], angular velocity [rad/s]
    and acceleration [rad/s2], global axes)."""
    i = int(index)
    if variable == "Displacement":      # as Exudyn: the position minus the reference position
        return (np.asarray(reference_position, dtype=float) + q[:, i:i + 3]) - np.asarray(reference_position, dtype=float)
    if variable == "Velocity":
        return v[:, i:i + 3].copy()
    if variable == "Acceleration":
        return a[:, i:i + 3].copy()
    theta = q[:, i + 3:i + 6] + np.asarray(reference_rotation, dtype=float)
    if variable == "Rotation":
        return theta
    if variable == "AngularVelocity":
        return angular_velocity(theta, v[:, i + 3:i + 6])
    if variable == "AngularAcceleration":
        return angular_velocity(theta, a[:, i + 3:i + 6]) + \
            np.einsum("nij,nj->ni", g_matrix_rate(theta, v[:, i + 3:i + 6]), v[:, i + 3:i + 6])
    raise KeyError(variable)


def generic_output(variable: str, q, v, a, index: int, size: int) -> np.ndarray:
    """(n, size) coordinates, velocities or accelerations of a generic ODE2 node (GENERIC_VARIABLES)."""
    return (q, v, a)[GENERIC_VARIABLES[variable]][:, int(index):int(index) + int(size)].copy()


def node_pose(q, v, index: int, reference_rotation) -> tuple[np.ndarray, np.ndarray]:
    """(A (n, 3, 3), omega (n, 3) [rad/s] global) of a Tait-Bryan xyz node whose coordinates
    start at ``index``."""
    i = int(index)
    theta = q[:, i + 3:i + 6] + np.asarray(reference_rotation, dtype=float)
    return rotation_xyz(theta), angular_velocity(theta, v[:, i + 3:i + 6])


def frame_kinematics(q, v, index, reference_position, local, pose=None):
    """(p (n, 3) [m], A (n, 3, 3), velocity (n, 3) [m/s], omega (n, 3) [rad/s] global) of a body
    frame at ``local`` [m] on a Tait-Bryan xyz node whose coordinates start at ``index``, its
    ``pose`` from node_pose (None: the ground, at ``reference_position``)."""
    n = q.shape[0]
    local = np.asarray(local, dtype=float)
    if index is None:
        p = np.broadcast_to(np.asarray(reference_position, dtype=float) + local, (n, 3))
        return p, np.broadcast_to(np.eye(3), (n, 3, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    i = int(index)
    rot, omega = pose
    arm = rot @ local
    p = np.asarray(reference_position, dtype=float) + q[:, i:i + 3] + arm
    return p, rot, v[:, i:i + 3] + np.cross(omega, arm), omega


def spring_damper_force(frame0, frame1, stiffness, damping, offset) -> np.ndarray:
    """(n, 6) force [N] and torque [N m] in frame-0 axes of a 6-DOF spring-damper between two
    frames given by frame_kinematics: K (u - offset) + D u_t (module docstring)."""
    p0, a0, v0, w0 = frame0
    p1, a1, v1, w1 = frame1
    a0t = np.swapaxes(a0, -1, -2)
    u = np.concatenate([np.einsum("nij,nj->ni", a0t, p1 - p0), rotxyz(a0t @ a1)], axis=1)
    u_t = np.concatenate([np.einsum("nij,nj->ni", a0t, v1 - v0), np.einsum("nij,nj->ni", a0t, w1 - w0)], axis=1)
    return (u - np.asarray(offset, dtype=float)) @ np.asarray(stiffness, dtype=float).T + \
        u_t @ np.asarray(damping, dtype=float).T


class RecordedSensors:
    """Sensors served from the recorded state: Tait-Bryan xyz nodes (NODE_VARIABLES), generic
    ODE2 nodes (GENERIC_VARIABLES) and fixed spring-dampers between body frames
    (SPRING_VARIABLES). The system layer registers the items as it builds them, asks here first
    when a sensor is requested (a handle < 0 is a recorded sensor), appends q, q_t, q_tt at every
    output time of the solve and reads histories (the output times are those of one Exudyn
    sensor it keeps) and current values from here. Only the dynamic solve is recorded; a fixed
    spring-damper whose matrices or frames change while it records is refused (the history
    would mix two connectors)."""

    def __init__(self):
        self.nodes: dict[int, tuple] = {}      # node -> ("rxyz", reference position, reference rotation) or ("generic", size)
        self.body_node: dict[int, int | None] = {}    # body -> its node (None: a ground at the origin)
        self.frames: dict[int, tuple] = {}     # frame marker -> (body, local)
        self.springs: dict[int, tuple] = {}    # fixed spring-damper -> (frame0, frame1)
        self.frame_springs: dict[int, set] = {}
        self.sensors: list[tuple] = []         # ("node", node, variable) or ("spring", obj, variable)
        self.index: dict[int, int] = {}        # node -> first ODE2 index (after assembly)
        self.rows: tuple[list, list, list] = ([], [], [])    # q, q_t, q_tt rows (n_ode2,) while recording
        self.recording = False
        self._cache: dict = {}
        self._uses: dict = {}                  # cache key -> reads still to come (history)
        self._counted = False                  # _uses counted for this record

    # --- registration ---------------------------------------------------------------
    def node_sensor(self, node: int, variable: str) -> int | None:
        """A recorded sensor of a registered node's ``variable`` (its handle), or None if not served here."""
        kind = self.nodes.get(int(node))
        if kind is None or variable not in (NODE_VARIABLES if kind[0] == "rxyz" else GENERIC_VARIABLES):
            return None
        return self._add(("node", int(node), variable))

    def spring_sensor(self, obj: int, variable: str) -> int | None:
        """A recorded sensor of a fixed spring-damper's ``variable`` (its handle), or None if not served here."""
        if int(obj) not in self.springs or variable not in SPRING_VARIABLES:
            return None
        return self._add(("spring", int(obj), variable))

    def _add(self, sensor: tuple) -> int:
        self.sensors.append(sensor)
        return -len(self.sensors)

    def changed(self, obj=None, marker=None) -> None:
        """A connector (``obj``) or frame (``marker``) is rewritten: refused for a fixed
        spring-damper while recording, or for a frame of one at any time."""
        if marker is not None and self.frame_springs.get(int(marker)):
            raise RuntimeError(f"frame {marker} of a fixed spring-damper moved (build it with fixed=False)")
        if obj is not None and self.recording and int(obj) in self.springs:
            raise RuntimeError(f"fixed spring-damper {obj} changed during the run (build it with fixed=False)")

    def moved(self, markers) -> None:
        """``changed`` for many frames at once (one set test: it runs every step)."""
        if self.frame_springs and not self.frame_springs.keys().isdisjoint(map(int, markers)):
            raise RuntimeError("a frame of a fixed spring-damper moved (build it with fixed=False)")

    # --- recording ------------------------------------------------------------------
    def start(self) -> None:
        """Start recording (the dynamic solve): an empty record."""
        self.rows, self.recording, self._cache = ([], [], []), True, {}
        self._uses, self._counted = {}, False

    def record(self, q, v, a) -> None:
        """Append one output time's ODE2 coordinates q, velocities v and accelerations a."""
        for rows, values in zip(self.rows, (q, v, a)):
            rows.append(np.array(values, dtype=float))

    def stop(self) -> None:
        """Stop recording (the record is kept)."""
        self.recording = False

    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, q_t, q_tt) (n, n_ode2) recorded; after the solve stacked once (the rows are then
        dropped: one copy of the record in memory)."""
        if "state" in self._cache:
            return self._cache["state"]
        stacked = []
        for rows in self.rows:
            stacked.append(np.array(rows) if rows else np.zeros((0, 0)))
            if not self.recording:
                rows.clear()    # each row list dropped once stacked: the record is never held twice
        state = (stacked[0], stacked[1], stacked[2])
        if not self.recording:
            self._cache["state"] = state
        return state

    # --- values ---------------------------------------------------------------------
    def values(self, handle: int, q, v, a, matrices) -> np.ndarray:
        """(n, k) values of recorded sensor ``handle`` for states q, v, a (n, n_ode2);
        ``matrices(obj)`` gives a spring-damper's (stiffness, damping, offset)."""
        what, item, variable = self.sensors[-handle - 1]
        if what == "node":
            kind = self.nodes[item]
            if kind[0] == "rxyz":
                return node_output(variable, q, v, a, self.index[item], kind[1], kind[2])
            return generic_output(variable, q, v, a, self.index[item], kind[1])
        return self.spring_forces(item, q, v, matrices)[:, SPRING_VARIABLES[variable]]

    def spring_forces(self, obj: int, q, v, matrices) -> np.ndarray:
        """(n, 6) force and torque of spring-damper ``obj`` for states q, v (n, n_ode2)."""
        k, c, offset = matrices(obj)
        frames = []
        for marker in self.springs[obj]:
            body, local = self.frames[marker]
            node = self.body_node[body]
            if node is None:
                frames.append(frame_kinematics(q, v, None, (0.0, 0.0, 0.0), local))
            else:
                kind = self.nodes[node]
                frames.append(frame_kinematics(q, v, self.index[node], kind[1], local, self.pose(node, q, v)))
        return spring_damper_force(frames[0], frames[1], k, c, offset)

    def pose(self, node: int, q, v):
        """node_pose of a node: of the recorded histories once (cached until the last spring-damper
        on the node that records has been computed), of other states anew."""
        recorded = self._cache.get("state")
        if recorded is None or q is not recorded[0]:
            return node_pose(q, v, self.index[node], self.nodes[node][2])
        key = ("pose", node)
        if key in self._cache:
            return self._cached(key)
        pose = node_pose(q, v, self.index[node], self.nodes[node][2])
        if self._uses.get(key, 0) > 1:
            self._cache[key] = pose
        self._uses[key] = self._uses.get(key, 0) - 1
        return pose

    def _cached(self, key):
        """A cached value, dropped with its last use (issue 29: every node's pose and every
        spring-damper's forces stayed in memory until the run ended, ~200 MB for R1)."""
        self._uses[key] -= 1
        return self._cache[key] if self._uses[key] > 0 else self._cache.pop(key)

    def _count_uses(self) -> None:
        """How often each cached value will be asked for: a spring-damper's forces by each of its
        sensors, a node's pose by each recorded spring-damper with a frame on it."""
        uses: dict = {}
        for what, item, _ in self.sensors:
            if what != "spring":
                continue
            if ("spring", item) not in uses:
                for marker in self.springs[item]:
                    node = self.body_node[self.frames[marker][0]]
                    if node is not None:
                        uses[("pose", node)] = uses.get(("pose", node), 0) + 1
            uses[("spring", item)] = uses.get(("spring", item), 0) + 1
        self._uses, self._counted = uses, True

    def history(self, handle: int, matrices) -> np.ndarray:
        """(n, k) recorded values of a sensor at every recorded output time (spring-dampers
        computed once for both force and torque, each cached value kept until its last use;
        a history asked for again is computed again, the same numbers)."""
        what, item, variable = self.sensors[-handle - 1]
        q, v, a = self.state()
        if not self._counted:
            self._count_uses()
        if what == "spring":
            key = ("spring", item)
            if key in self._cache:
                forces = self._cached(key)
            else:
                forces = self.spring_forces(item, q, v, matrices)
                if self._uses.get(key, 0) > 1:
                    self._cache[key] = forces
                self._uses[key] = self._uses.get(key, 0) - 1
            return forces[:, SPRING_VARIABLES[variable]].copy()
        return self.values(handle, q, v, a, matrices)
