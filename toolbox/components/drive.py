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

from bridgetrain.catalogue import series
from bridgetrain.components.base import Component, Context, held
from bridgetrain.declarations.components import drive as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.models.longitudinal import brakes_from_config, traction_from_config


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
        self.written = np.zeros(0)
        self.history = []   # (t, brake forces per axle, tractive force, traction per axle)

    def build(self, system, ctx: Context) -> None:
        veh = self.vehicles = ctx["vehicles"]
        self.ctx = ctx
        spec = veh.spec
        self.ws = veh.ws_bodies
        x0 = np.array([spec.bodies[k].position[0] for k in self.ws])
        self.axle_offsets = x0.max() - x0
        # a locomotive's wheelsets (lNN.*) drive; the wagons' brake with their shoes (the
        # locomotive's own dynamic brake is not modelled: its shoe force is 0)
        self.driving = np.array([spec.bodies[k].name.startswith("l") for k in self.ws], dtype=bool)
        self.brakes = brakes_from_config(self.config, self.axle_offsets, braked=~self.driving)
        radius = [spec.wheelset_laws[n].wheel_radius for n in spec.wheelsets]
        self.brake_loads = [system.add_force(system.add_point(veh.bodies[k], [0.0, 0.0, -float(r)]))
                            for k, r in zip(self.ws, radius)]
        self.traction_load = None
        if not self.driving.any():
            # no locomotive: the pull acts on the foremost car body (where the front coupler sits)
            bodies = [k for k, b in enumerate(spec.bodies) if b.name.endswith(".body")] or list(range(len(spec.bodies)))
            head = max(bodies, key=lambda k: spec.bodies[k].position[0])
            self.traction_load = system.add_force(system.add_point(veh.bodies[head], [0.0, 0.0, 0.0]))
        self.first = int(self.ws[np.argmin(self.axle_offsets)])
        ctx.parts["drive"] = self

    def after_static(self, system) -> None:
        self.ctx["guidance"].release(system)
        self.q_axle = self.ctx["wheel_rail"].static_axle_loads(self.ws)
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
        f_t, t_axle = 0.0, np.zeros(self.ws.size)
        if self.traction is not None:
            f_t = self.traction(float(np.mean(v_axles)))
            if self.traction_load is not None:
                system.set_load(self.traction_load, [float(f_t), 0.0, 0.0])
            else:   # at the locomotive's wheels, each axle up to its adhesion limit mu Q0
                t_axle[self.driving] = np.minimum(f_t / self.driving.sum(), self.mu * self.q_axle[self.driving])
                f_t = float(t_axle.sum())
        longitudinal = t_axle - b          # on each wheelset at its contact, the rail gets the reverse
        if np.any(longitudinal) or np.any(self.written):
            for load, f in zip(self.brake_loads, longitudinal):
                system.set_load(load, [float(f), 0.0, 0.0])
            self.written = longitudinal
        if not self.history or step.t > self.history[-1][0]:
            self.history.append((step.t, b.copy(), f_t, t_axle))
        if np.any(longitudinal):
            x_axles = step.x_bodies[self.ws]
            zero = np.zeros(x_axles.size)
            span = self.ctx["span"]
            contact = self.ctx["wheel_rail"]
            span.loads.add(x_axles, zero + contact.ecc, contact.zr, np.column_stack([-longitudinal, zero, zero]))

    def at(self, t: np.ndarray):
        """(brake forces (n, axles) [N], tractive force (n,) [N], traction per axle (n, axles) [N])
        at output times t, from the history
        (the value in force during each step: the last one set at or before t)."""
        if not self.history:
            return np.zeros((t.size, self.ws.size)), np.zeros(t.size), np.zeros((t.size, self.ws.size))
        th = [h[0] for h in self.history]
        return tuple(held(th, [h[j] for h in self.history], t) for j in (1, 2, 3))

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
        brake, pull, per_axle = self.at(t)
        ds["train/brakes/force"] = series("train/brakes/force", brake, names)
        if "train/wheels/normal_force" in earlier:
            wheel_q = earlier["train/wheels/normal_force"].data
            body = self.ctx["wheel_rail"].wheel_body
            q = np.column_stack([wheel_q[:, body == k].sum(axis=1) for k in self.ws])
            with np.errstate(divide="ignore", invalid="ignore"):
                use = np.where(q > 0, brake / (self.mu * q), np.where(brake > 0, np.inf, 0.0))
            ds["train/brakes/adhesion_use"] = series("train/brakes/adhesion_use", use, names)
        ds["train/traction/force"] = series("train/traction/force", pull)
        if self.driving.any():
            ds["train/traction/axle_force"] = series("train/traction/axle_force", per_axle, names)
            with np.errstate(divide="ignore", invalid="ignore"):
                ds["train/traction/adhesion_use"] = series(
                    "train/traction/adhesion_use", np.where(self.q_axle > 0, per_axle / (self.mu * self.q_axle), 0.0), names)
        ds["train/brakes/application_time"] = series("train/brakes/application_time", np.array(self.t_apply))
        return ds

    def add_sensors(self, system) -> None:
        veh = self.vehicles
        self.s_velocity = [system.node_sensor(veh.nodes[k], "Velocity") for k in self.ws]


class PrescribedDrive(Component):
    """The force that keeps a multibody train on its prescribed speed profile
    (``motion.driving = "prescribed"``), at the wheels, so that it loads the span.

    The driving constraints (Guidance) hold the head wagon's wheelsets on s(t). On its own that
    sends the whole train's inertia force m a to ground through them. Here, once per step:
    - each wheelset gets m_i a(t) along x at its wheel-rail contact point (rail level), with
      m_i = M Q0_i / sum Q0 its share of the train mass M by its static axle load (a train
      braking or driving on every axle in proportion to its load), and the rail under it
      -m_i a: sum over the train = M a, the force EN 1991-2 6.5.3 spreads over the train;
    - what the constraints still carry (suspension and coupler oscillations, the contact's
      tilt forces; about zero on average) is passed, reversed, to the rail under the driven
      wheelsets.
    Both lag one time step (explicit), like every per-step load; at constant speed the first
    part is zero."""

    name = "prescribed_drive"
    update_priority = 3        # after the contact has placed its points this step

    def __init__(self, case):
        self.motion = case.motion
        self.active = False
        self.written = 0.0     # the acceleration the loads hold [m/s2]
        self.history = []      # (t, force per wheelset on the wheelset [N])

    def build(self, system, ctx: Context) -> None:
        veh = self.vehicles = ctx["vehicles"]
        self.ctx = ctx
        spec = veh.spec
        self.ws = veh.ws_bodies
        radius = [spec.wheelset_laws[n].wheel_radius for n in spec.wheelsets]
        self.loads = [system.add_force(system.add_point(veh.bodies[k], [0.0, 0.0, -float(r)]))
                      for k, r in zip(self.ws, radius)]
        self.mass = spec.mass
        wheelsets = set(self.ws.tolist())
        self.driven_keep = [j for j, n in enumerate(spec.driven) if veh.index[n] in wheelsets]
        self.driven_ws = np.array([veh.index[spec.driven[j]] for j in self.driven_keep], dtype=int)

    def after_static(self, system) -> None:
        share = self.ctx["wheel_rail"].static_axle_loads(self.ws)
        self.m_axle = self.mass * share / share.sum() if share.sum() > 0 else np.full(self.ws.size, self.mass / self.ws.size)
        self.constraints = [self.ctx["guidance"].driven[j] for j in self.driven_keep]
        at = {int(k): j for j, k in enumerate(self.ws)}
        self.held_at = np.array([at[int(k)] for k in self.driven_ws], dtype=int)   # driven body -> its wheelset
        self.active = True

    def acceleration(self, t: float) -> float:
        """The train's acceleration [m s-2] at time t [s]: the motion's until its stop time, then 0."""
        return self.motion.acceleration if t < self.motion.stop_time else 0.0

    def update(self, system, step) -> None:
        if not self.active:
            return
        a = self.acceleration(step.t)
        f = self.m_axle * a
        if a != self.written:      # piecewise constant: written when it changes
            for load, fi in zip(self.loads, f):
                system.set_load(load, [float(fi), 0.0, 0.0])
            self.written = a
        # what the driving constraints carry now (their output is the force the rail gets)
        on_rail = -f
        if self.constraints:
            np.add.at(on_rail, self.held_at, system.constraint_forces(self.constraints))
        contact = self.ctx["wheel_rail"]
        x_axles = step.x_bodies[self.ws]
        zero = np.zeros(x_axles.size)
        self.ctx["span"].loads.add(x_axles, zero + contact.ecc, contact.zr, np.column_stack([on_rail, zero, zero]))
        if not self.history or step.t > self.history[-1][0]:
            self.history.append((step.t, -on_rail))   # on each wheelset: the rail's force reversed

    def outputs(self, system, t, earlier: dict) -> dict:
        if not self.history:
            return {}
        force = held([h[0] for h in self.history], [h[1] for h in self.history], t)
        return {"train/axles/drive_force": series("train/axles/drive_force", force,
                                                  {"names": list(self.vehicles.spec.wheelsets)})}
