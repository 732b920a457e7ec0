"""Force-driven longitudinal dynamics of a multibody train (``motion.driving = "forces"``) as a
component.

The driving constraints (Guidance) hold the train in x for the static solution only; then every
body is free in x and the train moves under
- brake forces per axle (models/brakes.py): -B on the wheelset at its wheel-rail contact point
  (rail level, so the load transfer between axles and bogies is in the pitch of the bodies) and
  +B on the rail at that point, i.e. on the span segment under the axle (then into the bearings).
  This is the longitudinal creep force of a braked wheel rolling without sliding with the
  wheelset's spin inertia neglected (the spin is not a coordinate, models/wagon.py); the ratio
  B / (mu Q) is recorded as ``train/brakes/adhesion_use`` (> 1: the wheel would slide);
- a tractive force at the head (on the first wagon's car body, at its centre of gravity; the
  locomotive's own mass and axles are not modelled).
Couplers (with slack and draft gear when ``clearances`` is on) carry the forces along the train.
All these forces are lagged by one step (explicit, like the other per-step loads): they depend
on time and speed only, never on the Newton iterate.
"""
from __future__ import annotations

import numpy as np

from bridgetrain.components.base import Component, Context
from bridgetrain.models.longitudinal import brakes_from_config, traction_from_config
from bridgetrain.catalogue import declare, series

declare("LongitudinalDrive", "train/acceleration", "m s-2", ("time",),
        "train acceleration: mean x-acceleration of the wheelsets (negative = braking)")
declare("LongitudinalDrive", "train/axles/speed", "m s-1", ("time", "axle"), "x-velocity of each wheelset; attr names")
declare("LongitudinalDrive", "train/brakes/force", "N", ("time", "axle"),
        "brake force of each axle (against the motion; on the wheelset at rail level, reversed on the rail)")
declare("LongitudinalDrive", "train/brakes/adhesion_use", "-", ("time", "axle"),
        "brake force / (wheel-rail friction x axle load): > 1 means the wheel would slide")
declare("LongitudinalDrive", "train/traction/force", "N", ("time",), "tractive force at the head of the train")
declare("LongitudinalDrive", "train/brakes/application_time", "s", (), "time the brake was applied (inf: never)")


class LongitudinalDrive(Component):
    """Brake and traction loads of a force-driven train, rewritten once per step."""

    name = "drive"
    updates_before_static = True

    def __init__(self, case):
        self.config = case.config
        self.start_position = case.config["motion"]["start_position"]
        self.mu = case.config["nonlinear"]["wheel_rail_friction"]
        self.traction = traction_from_config(case.config)
        self.t_apply = np.inf
        self.active = False
        self.history = []   # (t, brake forces per axle, tractive force)

    def build(self, system, ctx: Context) -> None:
        veh = self.vehicles = ctx["vehicles"]
        self.ctx = ctx
        spec = veh.spec
        self.ws = veh.ws_bodies
        x0 = np.array([spec.bodies[k].position[0] for k in self.ws])
        self.axle_offsets = x0.max() - x0
        self.brakes = brakes_from_config(self.config, self.axle_offsets)
        radius = [spec.wheelset_laws[n].wheel_radius for n in spec.wheelsets]
        self.brake_loads = [system.add_force(system.add_point(veh.bodies[k], [0.0, 0.0, -float(r)]))
                            for k, r in zip(self.ws, radius)]
        # the pull acts on the foremost car body (where the front coupler sits), else the foremost body
        bodies = [k for k, b in enumerate(spec.bodies) if b.name.endswith(".body")] or list(range(len(spec.bodies)))
        head = max(bodies, key=lambda k: spec.bodies[k].position[0])
        self.traction_load = system.add_force(system.add_point(veh.bodies[head], [0.0, 0.0, 0.0]))
        self.first = int(self.ws[np.argmin(self.axle_offsets)])
        ctx.parts["drive"] = self

    def after_static(self, system) -> None:
        self.ctx["guidance"].release(system)
        self.active = True

    def update(self, system, step) -> None:
        """Loads at the end-of-step time from the first axle's predicted x and the wheelsets'
        current speeds; the brake forces also act, reversed, on the rail under each axle."""
        if not self.active or not self.ws.size:
            return
        veh = self.vehicles
        v_axles = step.v_bodies[self.ws]
        x_first = self.start_position + step.x_bodies[self.first] - veh.x0[self.first]
        b = np.zeros(self.ws.size)
        if self.brakes is not None:
            self.t_apply = self.brakes.application_time(self.t_apply, step.t, x_first)
            b = self.brakes.forces(step.t, self.t_apply, v_axles)
            for load, f in zip(self.brake_loads, b):
                system.set_load(load, [-float(f), 0.0, 0.0])
        f_t = 0.0
        if self.traction is not None:
            f_t = self.traction(float(np.mean(v_axles)))
            system.set_load(self.traction_load, [float(f_t), 0.0, 0.0])
        if not self.history or step.t > self.history[-1][0]:
            self.history.append((step.t, b.copy(), f_t))
        if np.any(b):
            x_axles = step.x_bodies[self.ws]
            zero = np.zeros(x_axles.size)
            span = self.ctx["span"]
            contact = self.ctx["wheel_rail"]
            span.loads.add(x_axles, zero + contact.ecc, contact.zr, np.column_stack([b, zero, zero]))

    def at(self, t: np.ndarray):
        """(brake forces (n, axles) [N], tractive force (n,) [N]) at output times t, from the history
        (the value in force during each step: the last one set at or before t)."""
        if not self.history:
            return np.zeros((t.size, self.ws.size)), np.zeros(t.size)
        th = np.array([h[0] for h in self.history])
        k = np.clip(np.searchsorted(th, t + 1e-12, side="right") - 1, 0, th.size - 1)
        return np.array([h[1] for h in self.history])[k], np.array([h[2] for h in self.history])[k]

    def outputs(self, system, t, earlier: dict) -> dict:
        """Speed, deceleration, position, brake and traction forces of a force-driven train."""
        veh = self.vehicles
        ds = {}
        travel = veh.travel(system, t)
        v = np.column_stack([veh.hist(system, self.s_velocity[j])[:, 0] for j in range(self.ws.size)])
        a = np.column_stack([veh.hist(system, veh.s_body["Acceleration"][k])[:, 0] for k in self.ws])
        names = {"names": list(veh.spec.wheelsets)}
        ds["train/position"] = series("train/position", self.start_position + travel,
                                      description="x of the first axle from the span start (force-driven)")
        ds["train/speed"] = series("train/speed", v.mean(axis=1),
                                   description="train speed: mean x-velocity of the wheelsets")
        ds["train/acceleration"] = series("train/acceleration", a.mean(axis=1))
        ds["train/axles/speed"] = series("train/axles/speed", v, names)
        brake, pull = self.at(t)
        ds["train/brakes/force"] = series("train/brakes/force", brake, names)
        if "train/wheels/normal_force" in earlier:
            wheel_q = earlier["train/wheels/normal_force"].data
            body = self.ctx["wheel_rail"].wheel_body
            q = np.column_stack([wheel_q[:, body == k].sum(axis=1) for k in self.ws])
            with np.errstate(divide="ignore", invalid="ignore"):
                use = np.where(q > 0, brake / (self.mu * q), np.where(brake > 0, np.inf, 0.0))
            ds["train/brakes/adhesion_use"] = series("train/brakes/adhesion_use", use, names)
        ds["train/traction/force"] = series("train/traction/force", pull)
        ds["train/brakes/application_time"] = series("train/brakes/application_time", np.array(self.t_apply))
        return ds

    def add_sensors(self, system) -> None:
        veh = self.vehicles
        self.s_velocity = [system.node_sensor(veh.nodes[k], "Velocity") for k in self.ws]
