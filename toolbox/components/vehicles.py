"""Rigid-body vehicles as components: bodies and their linear connections (suspension, centre
plates, side bearers, couplers), and the guidance that holds or drives body coordinates."""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.components.base import Component, Context
from bridgetrain.declarations.components import vehicles as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.errors import ParameterError
from bridgetrain.models.rigid import carried_load, lump, rotation_xyz
from bridgetrain.models.train_builder import vehicle_spec

if TYPE_CHECKING:
    from bridgetrain.models.vehicle import ConnectionSpec


@dataclass(frozen=True)
class Connection:
    """A linear connection of the vehicle spec and its spring-damper object."""

    spec: ConnectionSpec
    index: int


class Vehicles(Component):
    """Every rigid body of the train (Tait-Bryan nodes at each COG, gravity) and its linear
    6-DOF spring-dampers (models/vehicle.py specs). Each step it predicts the x of every body at
    the end of the step (the moving contact and the drives use it) and the train speed."""

    name = "vehicles"
    updates_before_static = True

    def __init__(self, case, spec=None):
        """The case's train (``spec``: a models.vehicle.VehicleSpec instead, e.g. a test rig)."""
        self.case = case
        self.motion = case.motion     # the speed profile (SpeedProfile), read every step
        self.spec, self.coupler_names = vehicle_spec(case.config) if spec is None else (spec, [])
        self.rail_height = case.config["bridge"]["rail_height"]
        self.gravity = case.solver.gravity
        self.index = self.spec.body_index()
        self.x0 = np.array([b.position[0] for b in self.spec.bodies])
        self.ws_bodies = np.array([self.index[n] for n in self.spec.wheelsets], dtype=int)

    def build(self, system, ctx: Context) -> None:
        self.ctx = ctx
        self.ground = int(ctx["span"].handles.ground)
        self.ground_coordinate = system.add_ground_coordinate()
        # the bodies stand on the track: top of rail at rail_height, the track centre line at
        # track_y, its global y (track_offset)
        self.track_y = track_offset(self.case, ctx["span"])
        self.lift = np.array([0.0, self.track_y, self.rail_height])
        bodies = self.spec.bodies
        # a rigid connection (stiffness None) lumps its second body into its first (models/rigid.py)
        self.rigid = [c for c in self.spec.connections if c.stiffness is None]
        host_of = {c.body1: c.body0 for c in self.rigid}
        if set(host_of) & set(host_of.values()) or len(host_of) < len(self.rigid):
            raise ParameterError("rigid connections", sorted(host_of),
                                 "each carried body on one host that is not carried itself")
        self.host = np.array([self.index[host_of.get(b.name, b.name)] for b in bodies], dtype=int)
        self.positions = np.array([np.add(bodies[h].position, self.lift) for h in self.host])
        self.nodes, self.bodies = [0] * len(bodies), [0] * len(bodies)
        for k, b in enumerate(bodies):
            if self.host[k] != k:
                continue
            parts = [bodies[i] for i in np.flatnonzero(self.host == k) if i != k]
            mass, com, inertia = lump(b, parts)
            node, body = system.add_rigid_body(self.positions[k], mass, inertia, com if parts else None)
            if self.gravity:
                system.add_gravity(body, self.gravity)
            self.nodes[k], self.bodies[k] = node, body
        for j in np.flatnonzero(self.host != np.arange(len(bodies))):   # a carried part: its host's items
            self.nodes[j], self.bodies[j] = self.nodes[self.host[j]], self.bodies[self.host[j]]
        self.connections = []
        for c in self.spec.connections:
            if c.stiffness is None:
                continue
            m0, m1 = self.frames(system, c.body0, c.body1, c.position)
            self.connections.append(Connection(c, system.add_spring_damper(m0, m1, np.diag(c.stiffness),
                                                                           np.diag(c.damping))))
        self.connection_of = {c.spec.name: c.index for c in self.connections}
        ctx.parts["vehicles"] = self

    # --- geometry helpers for the components built on the vehicles ---------------------
    def part_offset(self, k: int) -> np.ndarray:
        """COG of body k from its host's COG [m] (0 for a body that is its own host)."""
        return np.subtract(self.spec.bodies[k].position, self.spec.bodies[self.host[k]].position)

    def local_points(self, body0: str, body1: str, position) -> tuple[int, int, np.ndarray, np.ndarray]:
        """(body0 index, body1 index, local point on body 0, on body 1) [m] of a global point of
        the spec (top of rail at z = 0)."""
        i0, i1 = self.index[body0], self.index[body1]
        p = np.add(position, self.lift)
        return self.bodies[i0], self.bodies[i1], p - self.positions[i0], p - self.positions[i1]

    def frames(self, system, body0: str, body1: str, position) -> tuple[int, int]:
        """Two frame markers at the global point ``position`` [m], one on each body."""
        b0, b1, l0, l1 = self.local_points(body0, body1, position)
        return system.add_frame(b0, list(l0)), system.add_frame(b1, list(l1))

    @property
    def drive(self):
        """The longitudinal drive component, if the run has one (else None)."""
        return self.ctx.get("drive")

    def after_assemble(self, system) -> None:
        self.x_index = np.array([system.node_index(n) for n in self.nodes], dtype=int)

    def add_sensors(self, system) -> None:
        self.s_body = {v: [system.node_sensor(n, v) if self.host[k] == k or v == "Rotation" else
                           system.body_sensor(self.bodies[k], self.part_offset(k), v) for k, n in enumerate(self.nodes)]
                       for v in ("Displacement", "Rotation", "Velocity", "Acceleration")}
        # a carried part's load on its host needs the host's angular velocity and acceleration
        self.s_spin = {h: (system.node_sensor(self.nodes[h], "AngularVelocity"),
                           system.node_sensor(self.nodes[h], "AngularAcceleration"))
                       for h in {int(self.host[self.index[c.body1]]) for c in self.rigid}}
        self.s_conn = [(system.object_sensor(c.index, "ForceLocal"), system.object_sensor(c.index, "TorqueLocal"))
                       for c in self.connections]

    def update(self, system, step) -> None:
        """Kinematics of the step: x of every body's COG at the end-of-step time, x + v dt
        from the state at the start of the step (the rail-side contact points are placed
        there, so the gap is right where the implicit step evaluates it), the current
        x-velocities and the train speed."""
        q, v = system.coordinates(), system.velocities()
        v_x = v[self.x_index]
        step.x_bodies = self.x0 + q[self.x_index] + v_x * step.dt
        step.v_bodies = v_x
        drive = self.drive
        if drive is not None and drive.active:
            step.speed = float(np.mean(v_x[self.ws_bodies]))
        else:
            step.speed = float(self.motion.velocity(step.t))

    def after_static(self, system) -> None:
        """Linear stiffness that only held the static equilibrium (axle boxes inside their
        pedestal gaps, the centre plate's roll) is released; static values are recorded."""
        for name, axes in self.spec.static_support.items():
            k, c = system.connector_matrices(self.connection_of[name])
            for a in axes:
                k[a, a] = 0.0
                c[a, a] = 0.0
            system.set_stiffness(self.connection_of[name], k)
            system.set_damping(self.connection_of[name], c)
        self.static = {s: np.atleast_1d(system.sensor_value(s)) for s in sum(self.s_body.values(), [])}

    def start(self, system) -> None:
        """The train moves at the initial speed from the first step (the static solution has none)."""
        v = system.initial_velocities()
        v[self.x_index] = self.motion.velocity(0.0)
        system.set_initial_velocities(v)
        shift = self.case.config["train"]["initial_lateral_shift"]
        if shift and self.case.config["train"]["kind"] == "wheelset":
            q = system.initial_coordinates()
            q[self.x_index + 1] += shift
            system.set_initial_coordinates(q)

    def hist(self, system, sensor, subtract=False):
        """A sensor's history values (``subtract``: minus its static value)."""
        _, v = system.history(sensor)
        return v - self.static[sensor] if subtract else v

    def travel(self, system, t) -> np.ndarray:
        """x travel [m] of the first axle from t = 0 at the output times."""
        drive = self.drive
        if drive is not None:
            first = self.s_body["Displacement"][drive.first]
            return self.hist(system, first)[:, 0] - self.static[first][0]
        return self.motion.position(t) - self.motion.position(0.0)

    def outputs(self, system, t, earlier: dict) -> dict:
        ds = {}
        travel = self.travel(system, t)
        disp = np.stack([self.hist(system, s, True) for s in self.s_body["Displacement"]], axis=1)
        disp[:, :, 0] -= travel[:, None]
        names = {"names": [b.name for b in self.spec.bodies]}
        ds["train/bodies/displacement"] = series("train/bodies/displacement", disp, names)
        ds["train/bodies/rotation"] = series(
            "train/bodies/rotation", np.stack([self.hist(system, s, True) for s in self.s_body["Rotation"]], axis=1), names)
        ds["train/bodies/velocity"] = series(
            "train/bodies/velocity", np.stack([self.hist(system, s) for s in self.s_body["Velocity"]], axis=1), names)
        ds["train/bodies/acceleration"] = series(
            "train/bodies/acceleration", np.stack([self.hist(system, s) for s in self.s_body["Acceleration"]], axis=1),
            names)
        # every connection's (spec, force, moment): linear ones from their sensors, rigid ones
        # from the carried part's Newton-Euler load; grouped by kind
        loads = [(c.spec, self.hist(system, f), self.hist(system, m)) for c, (f, m) in zip(self.connections, self.s_conn)]
        loads += [(c, *self.carried_load(system, c)) for c in self.rigid]
        kinds: dict[str, list] = {}
        for load in loads:
            kinds.setdefault(load[0].kind, []).append(load)
        for kind, group in kinds.items():
            attrs = {"names": [spec.name for spec, _, _ in group], "body0": [spec.body0 for spec, _, _ in group]}
            ds[f"train/connections/{kind}/force"] = series(f"train/connections/{kind}/force",
                                                           np.stack([f for _, f, _ in group], axis=1), attrs)
            ds[f"train/connections/{kind}/moment"] = series(f"train/connections/{kind}/moment",
                                                            np.stack([m for _, _, m in group], axis=1), attrs)
        if "coupler" in kinds:
            ds["train/couplers/force"] = series("train/couplers/force", -ds["train/connections/coupler/force"].data[:, :, 0],
                                                {"names": self.coupler_names})
        return ds

    def carried_load(self, system, c) -> tuple[np.ndarray, np.ndarray]:
        """(force, moment) (n, 3) of rigid connection ``c`` on its first body (the host), host
        axes, about the connection point: the carried part's Newton-Euler load (models/rigid.py)
        from the recorded kinematics; total (its weight included)."""
        part, host = self.index[c.body1], self.index[c.body0]
        rotation = rotation_xyz(self.hist(system, self.s_body["Rotation"][host]))
        omega, alpha = (self.hist(system, s) for s in self.s_spin[host])
        acceleration = self.hist(system, self.s_body["Acceleration"][part])
        return carried_load(self.spec.bodies[part], c.position, self.gravity, rotation, acceleration, omega, alpha)


def track_offset(case, span) -> float:
    """Global y [m] of the track centre line, on the span and on the approach and exit track
    alike (one straight track): the segment span's axis is the global x axis and the track lies
    bridge.track_eccentricity e from it; the modal span's rail carriers stand at y = -e under a
    track at y = 0 (components/modal_span.py)."""
    return 0.0 if hasattr(span, "add_carrier") else float(case.config["bridge"]["track_eccentricity"])


class Guidance(Component):
    """Body coordinates held at zero (e.g. the wheelset spin, models/vehicle.py) and the driven
    bodies whose x follows the speed profile (coordinate constraints with a per-step offset),
    released by a force-driven train after the static solution."""

    name = "guidance"
    updates_before_static = True

    def __init__(self, case):
        self.motion = case.motion

    def build(self, system, ctx: Context) -> None:
        self.ctx = ctx
        veh = ctx["vehicles"]
        for name, coords in veh.spec.fixed.items():
            for q in coords:
                system.add_coordinate_constraint(veh.ground_coordinate, veh.nodes[veh.index[name]], q)
        self.driven = [system.add_coordinate_constraint(veh.ground_coordinate, veh.nodes[veh.index[name]], 0, 0.0)
                       for name in veh.spec.driven]
        ctx.parts["guidance"] = self

    def update(self, system, step) -> None:
        drive = self.ctx.get("drive")
        if drive is None or not drive.active:
            s = float(self.motion.position(step.t) - self.motion.position(0.0))
            for obj in self.driven:
                system.set_offset(obj, s)

    def release(self, system) -> None:
        """The driving constraints go: the train is free in x."""
        for obj in self.driven:
            system.set_active(obj, False)
