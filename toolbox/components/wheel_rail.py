"""The moving wheel-rail contact over the segment chain, and the contact laws, as components.

``WheelRailContact``: per wheel a unilateral normal contact (C++) between the rail point and the
wheel's contact point; per wheelset a creep connector (models/wheel_rail.py matrices) between
the rail at the track centre line and the wheelset. Once per step it predicts every wheel's x at
the end of the step, moves the rail-side markers there (local position on the segment carrying
that point, or on the rigid ground before/after the span) and re-targets a marker to the next
segment when a wheel crosses a link (the system layer rebuilds its index lists then). Rails lie
``rail_height`` above the span axis, the track centre line ``track_eccentricity`` from it (on
the approach and exit track as on the span: one straight track, the train standing on it,
Vehicles.track_y), level at the span's dead-load state (precamber); the
contact normal is the dead-load vertical of the segment, so the relative rate along it holds
the convective term x' dz/dx of the train-induced deflection. The track's flexibility (pad,
sleeper, ballast) is a spring in series with Hertz in the law, not separate bodies.

``LinearContact``: the linear law's creep damping follows the speed (braking trains).
``ProfileContact``: the profile law (nonlinear/profile_contact.py) per lagged update (Step.slow_due:
at least the lagged-update interval apart, toolbox/solver_settings.py).
``RailProfileDamping``: the rate of a vertical rail profile in the contact damping.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.components.base import Component, Context, held
from bridgetrain.declarations.components import wheel_rail as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.nonlinear.profile_contact import SATURATION, spin_lateral_force, table_from_config

if TYPE_CHECKING:
    from bridgetrain.system import UnilateralContact


CREEP_REWRITE = 2e-3        # creep matrices are rewritten when factor or K[5,1] change by more than 0.2 %
STIFFNESS_REWRITE = 5e-3    # a wheel's normal stiffness is rewritten when it changes by more than 0.5 %


# Y/Q only while the wheel carries at least this share of its static load Q0 (issue 30 family 15:
# a single wheelset on FRA-4 reported Y/Q 27.3 where the wheel load was near zero); 0.1 as before,
# now stated; EN 14363's sliding-window processing is not applied
Y_OVER_Q_LOAD = 0.1


@dataclass
class Wheel:
    """One wheel's contact: its normal contact element and its damping load (or None); the
    carrying body, contact offset and rail y of all wheels are the component's arrays."""

    contact: UnilateralContact
    damping_load: int | None


@dataclass
class Wheelset:
    """One wheelset's creep connector, the rail frame it acts from, its law and, with the
    profile law, its flange contacts and tread-force load; wheels = (left, right) wheel indices."""

    body: int
    connector: int
    rail_marker: int
    law: object
    wheels: tuple = (None, None)
    flanges: tuple = ()
    tread_load: int | None = None


class WheelRailContact(Component):
    """The moving wheel-rail contact: normal contacts per wheel, creep connectors per wheelset (module docstring)."""

    name = "wheel_rail"
    updates_before_static = True

    def __init__(self, case):
        self.case = case
        b = case.config["bridge"]
        self.zr, self.ecc = b["rail_height"], b["track_eccentricity"]
        track = case.config["track"]
        self.profile = None
        if track["profile_x"] is not None:
            px, pz = np.asarray(track["profile_x"], float), np.asarray(track["profile_z"], float)
            self.profile = (px, pz, np.diff(pz) / np.diff(px))  # slope of each linear piece
        self.spin = case.config["nonlinear"]["spin_creep"]
        self.irregularity = None        # models/irregularities.TrackIrregularity, made in build
        self.profile_law = case.config["nonlinear"]["wheel_profile"] != "cone-1:20"

    def build(self, system, ctx: Context) -> None:
        veh = ctx["vehicles"]
        span = ctx["span"]
        self.vehicles, self.span = veh, span
        spec = veh.spec
        self.geo, self.length = span.geometry, float(span.geometry.x_ref[-1])
        self.rail_line = ctx.get("rail_line")       # the smooth rail (components/rail_line.py), or None
        from bridgetrain.models.irregularities import for_case
        train_length = float(np.asarray(self.case.axle_positions, float)[-1]) + 30.0
        x0 = self.case.config["motion"]["start_position"] - train_length - 20.0
        x1 = max(float(self.case.motion.position(self.case.solver.end_time)), self.length + train_length) + 20.0
        config, track = self.case.config, self.case.config["track"]
        if track["irregularity"] == "file":    # the case's data of the track file (bridgetrain.inputs)
            from bridgetrain.inputs import read_with
            self.irregularity = read_with(lambda p: for_case({**config, "track": {**track, "irregularity_file": p}},
                                                             (x0, x1)), track["irregularity_file"],
                                          "track.irregularity_file")
        else:
            self.irregularity = for_case(config, (x0, x1))
        self.rail_slope = self.wheel_rows = None
        self.seg_bodies = np.array(getattr(span.handles, "bodies", ()), dtype=int)
        self.ground = int(span.handles.ground)
        pos = veh.positions
        self.wheels = []
        body_of = np.array([veh.index[w.body] for w in spec.wheels], dtype=int)
        offsets = np.array([w.offset for w in spec.wheels], dtype=float).reshape(-1, 3)
        rail_y = pos[body_of, 1] + offsets[:, 1] - veh.track_y     # track frame: from its centre line
        self.stiffness = np.array([spec.laws[w.name].normal_stiffness for w in spec.wheels])
        self.damping = np.array([spec.laws[w.name].normal_damping for w in spec.wheels])
        x_w = pos[body_of, 0] + offsets[:, 0]
        # the modal span (components/modal_span.py): the rail side of every contact on the rail
        # carrier of its vehicle body, for the whole run (no re-targeting)
        self.carried = hasattr(span, "add_carrier")
        self.carrier = {}
        if self.carried:
            for i in sorted({*body_of.tolist(), *(veh.index[n] for n in spec.wheelsets)}):
                self.carrier[i] = span.add_carrier(system, i, float(pos[i, 0]))
        for k, w in enumerate(spec.wheels):
            body = veh.bodies[body_of[k]]
            rail_body, rail_point = self.rail_anchor(int(body_of[k]), [x_w[k], rail_y[k], self.zr])
            contact = system.add_unilateral_contact(
                veh.ground_coordinate, rail_body, body, rail_point, w.offset, [0, 0, 1],
                self.stiffness[k], self.damping[k])
            load = None
            if self.damping[k] > 0 or self.rail_line is not None or self.profile is not None or self.irregularity is not None:
                load = system.add_force(system.add_point(body, w.offset))
            self.wheels.append(Wheel(contact, load))
        self.wheel_body = body_of
        self.wheel_side = np.array([w.side for w in spec.wheels], dtype=float)
        self.wheel_markers = [w.contact.marker for w in self.wheels]
        self.wheel_offsets = offsets
        self.wheel_rail_y = rail_y
        self.current_body = np.full(len(spec.wheels), self.ground, dtype=int)
        # creep connectors, one per wheelset, at the track centre line on the rail top
        self.wheelsets = []
        for name in spec.wheelsets:
            i = veh.index[name]
            law = spec.wheelset_laws[name]
            if self.profile_law and self.spin:   # the profile law's spin creepage
                law = replace(law, spin=True)
            K, D = law.creep_matrices(self.case.speed)
            rail = system.add_frame(*self.rail_anchor(i, [pos[i, 0], pos[i, 1] - veh.track_y, self.zr]))
            wheel = system.add_frame(veh.bodies[i], [0.0, 0.0, -law.wheel_radius])
            self.wheelsets.append(Wheelset(i, system.add_spring_damper(rail, wheel, K, D, fixed=False), rail, law))
        self.creep_body = np.full(len(self.wheelsets), self.ground, dtype=int)
        self.unilateral = [w.contact for w in self.wheels]     # their contacts (System.contact_gaps)
        self.creep_connectors = [ws.connector for ws in self.wheelsets]
        self.ws_body = np.array([ws.body for ws in self.wheelsets], dtype=int)
        ws_of = {ws.body: k for k, ws in enumerate(self.wheelsets)}
        pairs: list[list[int | None]] = [[None, None] for _ in self.wheelsets]
        for j, w in enumerate(spec.wheels):
            ws_k = ws_of.get(int(body_of[j]))
            if ws_k is not None:
                pairs[ws_k][0 if w.side > 0 else 1] = j
        for ws, pair in zip(self.wheelsets, pairs):
            ws.wheels = tuple(pair)
        self.history: list[tuple] = []          # (time, wheel normal stiffness) when the law changes it
        self.static_done = False
        ctx.parts["wheel_rail"] = self

    # --- placing the rail points ---------------------------------------------------------
    def rail_anchor(self, vehicle_body: int, point) -> tuple[int, list]:
        """(body, local point [m]) where a rail-side marker of vehicle body ``vehicle_body``
        starts, ``point`` = (x global, y track frame, z): the rigid ground at (x, y + e, z)
        (moved each step; the track lies e = track_eccentricity from the span axis on the
        approach as on the span, rail_place), or on the modal span that body's rail carrier, x
        relative to the body (and the track eccentricity in y)."""
        if not self.carried:
            return self.ground, [point[0], point[1] + self.ecc, point[2]]
        x0 = float(self.vehicles.positions[vehicle_body, 0])
        return self.carrier[vehicle_body], [point[0] - x0, point[1] + self.ecc, point[2]]

    def carrier_place(self, x: np.ndarray, y: np.ndarray, dx: np.ndarray, side=0.0):
        """Local positions (n, 3) [m] on their rail carriers of rail points at x (global, for
        the rail profile and irregularities), y (track frame), ``dx`` from their vehicle body."""
        height, ly = self.rail_surface(x, y + self.ecc, side)
        return np.column_stack([dx, ly, height])

    def rail_surface(self, x: np.ndarray, ly: np.ndarray, side=0.0):
        """(height above the span axis, y from it) [m] of rail points at x (global) and ly: the
        rail height, the rail profile's h(x), the irregularities of the rails ``side`` (+1 left,
        -1 right, 0 the track centre line: vertical of the rail, lateral)."""
        height = np.full(x.shape, self.zr)
        if self.profile is not None:
            height = height + np.interp(x, self.profile[0], self.profile[1])
        if self.irregularity is not None:
            height = height + self.irregularity.height(x, side)
            ly = ly + self.irregularity.lateral_at(x, side)
        return height, ly

    def set_camber(self, system, camber: np.ndarray, normals: np.ndarray, displacement=None, rotation=None) -> None:
        """Level the rails at the span's dead-load equilibrium (a precambered span): rail points
        are raised by the span's own-weight deflection at their position, so the train-induced
        response starts from a level track, as in the moving-force model and in practice.
        ``camber`` (N, 3): u_z, phi_x, phi_y of each segment under its own weight; ``normals``
        (N, 3): the vertical at that state in segment axes, used as the contact normal;
        ``displacement`` (N, 3), ``rotation`` (N, 3, 3): the segments' exact pose there (then
        the rail points are placed exactly, not to first order in the rotations)."""
        self.camber = np.asarray(camber, dtype=float)
        self.pose = None if displacement is None else (np.asarray(displacement, float), np.asarray(rotation, float))
        self.normals = {int(b): list(map(float, n)) for b, n in zip(self.seg_bodies, normals)}
        self.normals[int(self.ground)] = [0.0, 0.0, 1.0]
        for k, w in enumerate(self.wheels):
            system.set_axis(w.contact.marker, self.normals[int(self.current_body[k])])

    def after_assemble(self, system) -> None:
        if self.carried:        # the modal span's reference state is its dead-load state
            return
        from bridgetrain.pre_analysis import span_dead_load_shape
        self.set_camber(system, *span_dead_load_shape(self.case, pose=True))

    def rail_place(self, x: np.ndarray, y: np.ndarray, rail=None, side=0.0):
        """(system body, local position (n,3)) of rail points at global x, y (track frame) of the
        rails ``side`` (+1 left, -1 right, 0 the track centre line: their mean); ``rail``: the
        smooth rail line's (dy, dz) there (RailLine.corrections), if any; the track's
        irregularities (vertical of the rail, lateral: the rail's, the alignment at the centre)."""
        on = (x > 0.0) & (x < self.length)
        seg = self.geo.segment_of(x)
        body = np.where(on, self.seg_bodies[seg], self.ground)
        lx = np.where(on, x - self.geo.x_ref[seg], x)
        # y from the span axis, on the span and off it: the approach and exit track continue
        # the track's line (a rail point on the ground at y only, off the span, put a lateral
        # step of e into the track at each abutment: the creep connectors took it as a lateral
        # displacement of the wheelset by e)
        height, ly = self.rail_surface(x, y + self.ecc, side)
        if self.pose is not None:      # exact: local = R^T (p - x_ref - u) at the dead-load pose
            u, rot = self.pose
            flat = np.array([lx, ly, height]).T
            exact = np.einsum("nji,nj->ni", rot[seg], flat - u[seg])
            local = np.where(on[:, None], exact, flat)
        else:
            uz, px, py = self.camber[seg].T
            dz = np.where(on, -(uz + px * ly - py * lx), 0.0)   # z of (phi x r) + u_z, small rotations
            local = np.array([lx, ly, height + dz]).T
        if rail is not None:
            local[:, 1] += rail[0]
            local[:, 2] += rail[1]
        return body, local

    def update(self, system, step) -> None:
        """Move (and re-target) the rail-side markers of the wheels and the creep connectors."""
        xb = step.x_bodies
        xw = xb[self.wheel_body] + self.wheel_offsets[:, 0]
        self.xw = xw
        if self.carried:
            self.update_carried(system, xb)
            return
        nw = xw.size
        rail_w = rail_s = None
        if self.rail_line is not None:      # one call for the wheels' and the creep connectors' rail points
            xs = xb[self.ws_body]
            dy, dz, slope, rows = self.rail_line.corrections(np.concatenate([xw, xs]),
                                                             np.concatenate([self.wheel_rail_y, np.zeros(xs.size)]) + self.ecc)
            rail_w, rail_s = (dy[:nw], dz[:nw]), (dy[nw:], dz[nw:])
            self.rail_slope = slope[:nw]
            rows = self.wheel_rows = rows[:nw] if rows is not None else None
        body, local = self.rail_place(xw, self.wheel_rail_y, rail_w, self.wheel_side)
        # on level rigid ground the rail point's x does not enter the gap or the creep terms:
        # only markers on the span (or on a rail profile, or on the rail bent by the span) move,
        # plus those changing body
        moving = (body != self.ground) | (body != self.current_body) | (self.profile is not None) \
            | (self.irregularity is not None)
        if self.rail_line is not None:
            near = (xw > -self.rail_line.reach) & (xw < self.length + self.rail_line.reach)
            moving |= near
            # the wheels whose gap this step needs: those the rail line reaches (the others: rows
            # 0), every wheel on an irregular track (its slope terms, RailProfileDamping)
            self.near = np.flatnonzero(near | (self.irregularity is not None))
            self.gap = np.ones(nw)
            if self.near.size:
                self.gap[self.near] = system.contact_gaps(self.unilateral)[self.near]
            self.rail_line.share_loads(xw, self.wheel_rail_y + self.ecc, np.maximum(0.0, -self.stiffness * self.gap), rows)
        markers = self.wheel_markers
        for k in np.flatnonzero(body != self.current_body):
            system.retarget(markers[k], int(body[k]), int(self.vehicles.bodies[self.wheel_body[k]]))
            system.set_axis(markers[k], self.normals[int(body[k])])
            self.current_body[k] = body[k]
        moving = np.flatnonzero(moving)
        system.move_points([markers[k] for k in moving], local[moving], 0)
        if not self.wheelsets:
            return
        xs = xb[self.ws_body]
        self.xs = xs
        body, local = self.rail_place(xs, np.zeros(xs.size), rail_s)
        moving = (body != self.ground) | (body != self.creep_body) | (self.irregularity is not None)
        if self.rail_line is not None:
            moving |= (xs > -self.rail_line.reach) & (xs < self.length + self.rail_line.reach)
        moving = np.flatnonzero(moving)
        for k in moving[body[moving] != self.creep_body[moving]]:
            ws = self.wheelsets[k]
            system.retarget(ws.rail_marker, int(body[k]))
            for flange in ws.flanges:
                system.retarget(flange.marker, int(body[k]), int(self.vehicles.bodies[ws.body]))
            self.creep_body[k] = body[k]
        system.move_points([self.wheelsets[k].rail_marker for k in moving], local[moving], None)
        flanges = [(flange.marker, k) for k in moving for flange in self.wheelsets[k].flanges]
        if flanges:
            system.move_points([m for m, _ in flanges], local[[k for _, k in flanges]], 0)

    def update_carried(self, system, xb: np.ndarray) -> None:
        """On the modal span the carriers follow the bodies (ModalSpan.update): the rail-side
        markers move only for a rail profile or irregularities (their height at the wheel)."""
        self.xs = xb[self.ws_body]
        if self.profile is None and self.irregularity is None:
            return
        local = self.carrier_place(self.xw, self.wheel_rail_y, self.wheel_offsets[:, 0], self.wheel_side)
        system.move_points(self.wheel_markers, local, 0)
        if not self.wheelsets or self.irregularity is None:
            return
        local = self.carrier_place(self.xs, np.zeros(self.xs.size), np.zeros(self.xs.size))
        system.move_points([ws.rail_marker for ws in self.wheelsets], local, None)
        flanges = [(flange.marker, k) for k, ws in enumerate(self.wheelsets) for flange in ws.flanges]
        if flanges:
            system.move_points([m for m, _ in flanges], local[[k for _, k in flanges]], 0)

    def static_wheel_loads(self) -> np.ndarray:
        """Normal force Q [N] of every wheel at the static equilibrium (after_static)."""
        return np.maximum(0.0, -self.static_stiffness * np.asarray(self.static_gap, dtype=float))

    def static_axle_loads(self, bodies) -> np.ndarray:
        """Static vertical load [N] of each of ``bodies`` (wheelset bodies): the sum of its
        wheels' static normal forces."""
        q0 = self.static_wheel_loads()
        return np.array([q0[self.wheel_body == k].sum() for k in bodies])

    def after_static(self, system) -> None:
        self.static_stiffness = self.stiffness.copy()   # the stiffness of the static solution
        self.static_done = True
        self.history.clear()
        self.static_gap = [float(np.atleast_1d(system.sensor_value(s))[0]) for s in self.s_gap]

    # --- outputs ---------------------------------------------------------------------------
    def add_sensors(self, system) -> None:
        self.s_gap = [system.object_sensor(w.contact.contact, "Distance") for w in self.wheels]
        self.s_creep = [system.object_sensor(ws.connector, "ForceLocal") for ws in self.wheelsets]

    def stiffness_at(self, t) -> np.ndarray:
        """(n, n_wheels) normal stiffness in force at each output time (constant for the linear
        law; the profile law rewrites it, and its history is recorded)."""
        k = np.tile(self.static_stiffness, (t.size, 1))
        for t_change, values in self.history:
            k[t >= t_change - 1e-12] = values
        return k

    def wheel_forces(self, system, t):
        """(Q (n, n_w) [N], lift (n, n_w) [m], Q at static equilibrium (n_w,) [N])."""
        gap = np.column_stack([system.history(s)[1][:, 0] for s in self.s_gap])
        rate = np.gradient(gap, t, axis=0) if t.size > 2 else np.zeros_like(gap)
        stiffness = self.stiffness_at(t)
        q = np.where(gap < 0, np.maximum(0.0, -stiffness * gap - self.damping * rate), 0.0)
        return q, np.maximum(gap, 0.0), self.static_wheel_loads()

    def outputs(self, system, t, earlier: dict) -> dict:
        spec = self.vehicles.spec
        ds = {}
        q, lift, q_static = self.wheel_forces(system, t)
        names = {"names": [w.name for w in spec.wheels]}
        ds["train/wheels/normal_force"] = series("train/wheels/normal_force", q, names)
        ds["train/wheels/static_normal_force"] = series("train/wheels/static_normal_force", q_static, names)
        ds["train/wheels/lift"] = series("train/wheels/lift", lift, names)
        y = np.zeros_like(q)
        for k, ws in enumerate(self.wheelsets):
            creep = -system.history(self.s_creep[k])[1][:, 1]     # the rail's on the wheelset, +y
            pair = [j for j in ws.wheels if j is not None]
            # Kalker's linear theory: a wheel's creep coefficients go with its contact area, ab ~ Q^(2/3)
            weight = np.column_stack([np.cbrt(q[:, j]) ** 2 for j in pair])
            total = weight.sum(axis=1)
            for i, j in enumerate(pair):
                share = np.where(total > 0, weight[:, i] / np.where(total > 0, total, 1.0), 1.0 / len(pair))
                y[:, j] = share * creep
        ds["train/wheels/lateral_force"] = series("train/wheels/lateral_force", y, names)
        irr = self.irregularity
        if irr is not None:
            attrs = {"spectrum": irr.name, "seed": -1 if irr.seed is None else irr.seed,
                     "wavelengths": list(irr.wavelengths) or [0.0, 0.0]}
            ds["track/irregularity/x"] = series("track/irregularity/x", irr.x, attrs)
            ds["track/irregularity/vertical"] = series("track/irregularity/vertical", irr.vertical)
            ds["track/irregularity/lateral"] = series("track/irregularity/lateral", irr.lateral)
            ds["track/irregularity/cross_level"] = series("track/irregularity/cross_level", irr.cross_level)
            ds["track/irregularity/gauge"] = series("track/irregularity/gauge", irr.gauge)
        return ds

    def summary(self, ds) -> dict:
        """max_wheel_unloading [-]: largest (Q0 - Q)/Q0; max_Y_over_Q [-] over the wheels of
        wheelsets (a sprung mass's wheel has no lateral force: NaN, not 0) while the wheel is
        loaded, Q > Y_OVER_Q_LOAD x Q0 (Y/Q of an unloaded wheel is no derailment quotient); NaN
        where no wheel qualifies."""
        q = ds["train/wheels/normal_force"].data
        q0 = ds["train/wheels/static_normal_force"].data
        y = ds["train/wheels/lateral_force"].data
        unloading = float(np.max((q0[None, :] - q) / q0[None, :])) if q.size else np.nan
        lateral = sorted({j for ws in self.wheelsets for j in ws.wheels if j is not None})
        yq = np.full(q.shape, np.nan)
        if lateral and q.size:
            cols = np.array(lateral)
            with np.errstate(divide="ignore", invalid="ignore"):
                loaded = q[:, cols] > Y_OVER_Q_LOAD * q0[None, cols]
                yq[:, cols] = np.where(loaded, np.abs(y[:, cols]) / q[:, cols], np.nan)
        finite = np.isfinite(yq)
        return {"max_wheel_unloading": unloading,
                "max_Y_over_Q": float(yq[finite].max()) if finite.any() else np.nan}


class LinearContact(Component):
    """The linear law (1:20 cone, linearised Hertz, Kalker creep): constant creep stiffness;
    the creep damping ~ 1/V is rewritten when the speed changes by more than 1 %."""

    name = "linear_contact"
    updates_before_static = True
    update_priority = 1   # after the drives, which set the step's speed

    def build(self, system, ctx: Context) -> None:
        self.contact = ctx["wheel_rail"]
        self.last_speed = ctx.case.motion.velocity(0.0)

    def update(self, system, step) -> None:
        if not self.contact.wheelsets:
            return
        v = step.speed
        if abs(v - self.last_speed) > 0.01 * max(abs(self.last_speed), 1.0):
            for ws in self.contact.wheelsets:
                system.set_damping(ws.connector, ws.law.creep_matrices(v)[1])
            self.last_speed = v


class ProfileContact(Component):
    """The profile law (nonlinear/profile_contact.py), once per lagged update for all wheelsets
    at once: secant conicity in the creep matrices, creep saturation, Hertz normal stiffness from
    the local curvatures in series with the track, the tread contact angles' lateral force (and
    the contact-angle spin force) on the wheelset and reversed on the rail, and flange stops."""

    name = "profile_contact"
    updates_before_static = True
    update_priority = 1

    def __init__(self, case):
        nl = case.config["nonlinear"]
        self.table = table_from_config(case.config)
        self.mu, self.creep_law = nl["wheel_rail_friction"], nl["creep_law"]
        self.flange_stiffness = nl["flange_stiffness"]
        self.creep_state = None  # (saturation factor, K[5,1], speed) (3, n_wheelsets) last written (NaN: never)
        self.creep_cache, self.kalker_cache = {}, {}
        self.kalker_arrays = None
        self.tread_history = []  # (t, lateral tread force on each wheel [N]) at every update

    def build(self, system, ctx: Context) -> None:
        contact = self.contact = ctx["wheel_rail"]
        veh = ctx["vehicles"]
        zr = contact.zr
        for ws in contact.wheelsets:
            stops = []
            rail_body, rail_point = contact.rail_anchor(ws.body, [float(veh.positions[ws.body, 0]), 0.0, zr])
            for sign in (-1.0, 1.0):   # left flange: axis -y, right flange: axis +y (nonlinear.profile_contact)
                stops.append(system.add_unilateral_contact(
                    veh.ground_coordinate, rail_body, veh.bodies[ws.body], rail_point,
                    [0.0, 0.0, -ws.law.wheel_radius], [0.0, sign, 0.0], self.flange_stiffness,
                    1e-3 * self.flange_stiffness, offset=-self.table.flange_clearance))
            ws.flanges = tuple(stops)
            ws.tread_load = system.add_force(system.add_point(veh.bodies[ws.body], [0.0, 0.0, -ws.law.wheel_radius]))
        laws = [ws.law for ws in contact.wheelsets]
        self.wheel_index = (np.array([ws.wheels[0] for ws in contact.wheelsets], dtype=int),
                            np.array([ws.wheels[1] for ws in contact.wheelsets], dtype=int))
        self.tread_loads = [ws.tread_load for ws in contact.wheelsets]
        self.e0 = np.array([law.contact_half_spacing for law in laws])
        self.r0 = np.array([law.wheel_radius for law in laws])
        self.q0 = np.array([law.static_wheel_load for law in laws])
        self.track_stiffness = np.array([getattr(veh.spec.laws[w.name], "track_stiffness", 0.0)
                                         for w in veh.spec.wheels], dtype=float)

    def creep_base(self, law, speed: float):
        """Creep matrices of a law at a speed, cached (the speed changes only with braking)."""
        key = (id(law), round(speed, 3))
        if key not in self.creep_cache:
            if len(self.creep_cache) > 64:
                self.creep_cache.clear()
            self.creep_cache[key] = law.creep_matrices(speed)
        return self.creep_cache[key]

    def kalker(self, law):
        """(f11, f22, f23) of a law, cached."""
        if id(law) not in self.kalker_cache:
            self.kalker_cache[id(law)] = law.kalker_creep()
        return self.kalker_cache[id(law)]

    def kalker_coefficients(self) -> tuple[np.ndarray, np.ndarray]:
        """(f11, f23) [N, N m] of every wheelset's law (f23 0 without spin), made on first use."""
        if self.kalker_arrays is None:
            laws = [ws.law for ws in self.contact.wheelsets]
            self.kalker_arrays = (np.array([self.kalker(law)[0] for law in laws]),
                                  np.array([self.kalker(law)[2] if law.spin else 0.0 for law in laws]))
        return self.kalker_arrays

    def update(self, system, step) -> None:
        contact = self.contact
        if contact.wheelsets and step.slow_due:
            self.apply(system, contact.xs, step.speed)

    def apply(self, system, xs: np.ndarray, speed: float) -> None:
        """The profile law at the wheelsets' current state (lateral shift, wheel loads): the normal contact
        stiffnesses (Hertz in series with the track) and the creep terms; xs: the wheels' x [m], speed [m s-1]."""
        contact, table = self.contact, self.table
        wheelsets = contact.wheelsets
        gap = system.contact_gaps(contact.unilateral)
        q_wheel = np.maximum(0.0, -contact.stiffness * gap)
        connectors = contact.creep_connectors
        u = np.array([v[1] for v in system.outputs(connectors, "DisplacementLocal")])
        fy = np.array([v[1] for v in system.outputs(connectors, "ForceLocal")])
        mz = np.array([v[2] for v in system.outputs(connectors, "TorqueLocal")])
        wl, wr = self.wheel_index
        n_left, n_right = q_wheel[wl], q_wheel[wr]
        e0, r0, q0 = self.e0, self.r0, self.q0
        secant = table.secant_conicity(u)
        n_mean = 0.5 * (n_left + n_right)
        n_mean = np.where(n_mean > 0.0, n_mean, q0)  # before the static solution: the nominal load
        f_wheel = 0.5 * np.hypot(fy, mz / e0)
        factor = SATURATION[self.creep_law](f_wheel, self.mu * n_mean)
        # Hertz with local curvatures, in series with the track: tangent stiffness at the current load
        kh_left, kh_right = table.hertz_constants(u)
        k_new = contact.stiffness.copy()
        for kh, idx, n_w in ((kh_left, wl, n_left), (kh_right, wr, n_right)):
            # before the static solution the loads are not known: the static wheel load; later a
            # nearly unloaded or lifted wheel keeps 20 % of it
            n_eff = np.maximum(n_w, 0.2 * q0) if contact.static_done else q0
            k_h = 1.5 * kh ** (2 / 3) * n_eff ** (1 / 3)
            k_t = self.track_stiffness[idx]
            k_new[idx] = np.where(k_t > 0, 1.0 / (1.0 / k_h + 1.0 / np.where(k_t > 0, k_t, 1.0)), k_h)
        changed_k = np.abs(k_new - contact.stiffness) > STIFFNESS_REWRITE * contact.stiffness
        for j in np.flatnonzero(changed_k):
            system.set_contact_stiffness(contact.wheels[j].contact, k_new[j])
        if np.any(changed_k):
            contact.stiffness = np.where(changed_k, k_new, contact.stiffness)
            contact.history.append((system.time(), contact.stiffness.copy()))
        a_left, a_right = table.tread_angles(u)
        f11, f23 = self.kalker_coefficients()
        spin = factor * spin_lateral_force(a_left, a_right, f23, r0)
        tread_left, tread_right = n_left * np.tan(a_left) + 0.5 * spin, -n_right * np.tan(a_right) + 0.5 * spin
        f_tread = tread_left + tread_right
        on_wheel = np.zeros(contact.stiffness.size)
        on_wheel[wl], on_wheel[wr] = tread_left, tread_right
        t_now = system.time()
        if self.tread_history and self.tread_history[-1][0] >= t_now:
            self.tread_history[-1] = (t_now, on_wheel)
        else:
            self.tread_history.append((t_now, on_wheel))
        k51 = 2 * f11 * e0 * secant / r0
        if self.creep_state is None:
            self.creep_state = np.full((3, k51.size), np.nan)
        last_factor, last_k51, last_speed = self.creep_state
        rewrite = np.isnan(last_factor) | (np.abs(factor - last_factor) > CREEP_REWRITE * last_factor) \
            | (np.abs(k51 - last_k51) > CREEP_REWRITE * np.abs(last_k51)) | (speed != last_speed)
        for k in np.flatnonzero(rewrite):
            ws = wheelsets[k]
            K, D = self.creep_base(ws.law, speed)
            K = K.copy()
            K[5, 1] = k51[k]
            system.set_stiffness(ws.connector, factor[k] * K)
            system.set_damping(ws.connector, factor[k] * D)
        self.creep_state[0, rewrite], self.creep_state[1, rewrite], self.creep_state[2, rewrite] = \
            factor[rewrite], k51[rewrite], speed
        zero = np.zeros(xs.size)
        system.set_loads(self.tread_loads, np.array([zero, f_tread, zero]).T)
        contact.span.loads.add(xs, contact.ecc, contact.zr, np.array([zero, -f_tread, zero]).T)


    def add_sensors(self, system) -> None:
        self.s_flange = [[system.object_sensor(fl.contact, "Distance") for fl in ws.flanges]
                         for ws in self.contact.wheelsets]

    def outputs(self, system, t, earlier: dict) -> dict:
        """The whole lateral wheel force: the creep share (WheelRailContact) plus the tread
        normal force's lateral part (lagged, as applied) and the flange force; the flange force
        on its own (spring and damping part of the stop, >= 0)."""
        contact = self.contact
        n_w = contact.stiffness.size
        tread = np.zeros((t.size, n_w))
        if self.tread_history:
            th = [h[0] for h in self.tread_history]
            tread = held(th, [h[1] for h in self.tread_history], t)
            tread[t < th[0] - 1e-12] = 0.0
        flange = np.zeros((t.size, n_w))
        c = 1e-3 * self.flange_stiffness     # the stops' damping (build)
        for ws, sensors in zip(contact.wheelsets, self.s_flange):
            # the stop with axis -y is the left wheel's flange, +y the right one's (build)
            for j, sn in zip(ws.wheels, sensors):
                if j is None:
                    continue
                d = system.history(sn)[1][:, 0]
                rate = np.gradient(d, t) if t.size > 2 else np.zeros_like(d)
                flange[:, j] = np.where(d < 0, np.maximum(0.0, -self.flange_stiffness * d - c * rate), 0.0)
        # the rail pushes a flange towards the track centre: -y on the left wheel, +y on the right
        toward_centre = np.where(contact.wheel_side > 0, -1.0, 1.0)[None, :]
        names = earlier["train/wheels/lateral_force"].attrs
        lateral = earlier["train/wheels/lateral_force"].data + tread + toward_centre * flange
        return {"train/wheels/lateral_force": series("train/wheels/lateral_force", lateral, names),
                "train/wheels/flange_force": series("train/wheels/flange_force", flange, names),
                "train/wheels/tread_lateral_force": series("train/wheels/tread_lateral_force", tread, names)}

    def summary(self, ds) -> dict:
        """flange_angle [rad] of the profile on the rail, nadal_limit [-] with the wheel-rail mu."""
        gamma = float(np.max(np.abs(self.table.angle_left)))
        return {"flange_angle": gamma, "nadal_limit": nadal_limit(gamma, self.mu)}


def nadal_limit(flange_angle: float, mu: float) -> float:
    """Nadal's flange-climb limit Y/Q = (tan g - mu) / (1 + mu tan g) [-] (Nadal 1908: the flange
    slides down unless Y/Q exceeds it), g the flange contact angle [rad], mu the wheel-rail friction."""
    tg = np.tan(flange_angle)
    return float((tg - mu) / (1.0 + mu * tg))


class RailProfileDamping(Component):
    """The rail's slope beyond the segment's own: of a rail profile h(x) and of the smooth rail
    line (components/rail_line.py), s = h' + (smooth - segment slope). The contact element's
    normal is the segment's vertical, which turns with the segment, so its force and relative
    rate already hold the segment's own train-induced slope; for the rest, applied as force pairs
    on the wheel and, reversed, on the rail (the span under the wheel):

    - damping: the rate of penetration has the rail part x' dz_rail/dx, so c_n x' s up on the
      wheel (down on the rail, shared by the rail line when there is one);
    - the normal's tilt: the rail pushes the wheel along -x by Q s (Q the wheel's normal force
      at the start of the step, spring part), the wheel the rail along +x by as much."""

    name = "rail_profile_damping"
    updates_before_static = True
    update_priority = 2

    def build(self, system, ctx: Context) -> None:
        self.contact = ctx["wheel_rail"]
        self.vehicles = ctx["vehicles"]
        self.written = np.zeros(len(self.contact.wheels), dtype=bool)

    def rail_slope(self, xw: np.ndarray) -> np.ndarray:
        """Slope dz/dx [-] of the rail profile under each wheel (derivative of its linear interpolation)."""
        px, _, slopes = self.contact.profile
        piece = np.searchsorted(px, xw, side="right") - 1
        inside = (piece >= 0) & (piece < slopes.size)
        return np.where(inside, slopes[np.clip(piece, 0, slopes.size - 1)], 0.0)

    def update(self, system, step) -> None:
        contact = self.contact
        if (contact.profile is None and contact.rail_slope is None and contact.irregularity is None) \
                or all(w.damping_load is None for w in contact.wheels):
            return
        xw = contact.xw
        gap = contact.gap if contact.rail_line is not None else system.contact_gaps(contact.unilateral)
        in_contact = np.asarray(gap, dtype=float).ravel() < 0
        slope = self.rail_slope(xw) if contact.profile is not None else np.zeros(xw.size)
        if contact.irregularity is not None:
            slope = slope + contact.irregularity.slope(xw, contact.wheel_side)
        if contact.rail_slope is not None:
            slope = slope + contact.rail_slope
        f, fx = np.zeros(xw.size), np.zeros(xw.size)
        use = np.flatnonzero(in_contact & (slope != 0.0))     # the wheels on a sloped rail
        if use.size:
            vw = system.velocities()[self.vehicles.x_index][contact.wheel_body[use]]
            f[use] = contact.damping[use] * slope[use] * vw
            q = np.maximum(0.0, -contact.stiffness[use] * np.asarray(gap, dtype=float).ravel()[use])
            fx[use] = -q * slope[use]
        # only the loads that are or were nonzero are written (the others stay 0)
        active = (f != 0.0) | (fx != 0.0)
        changed = np.flatnonzero(active | self.written)
        self.written = active
        write = [k for k in changed if contact.wheels[k].damping_load is not None]
        if write:
            system.set_loads([contact.wheels[k].damping_load for k in write],
                             np.column_stack([fx[write], np.zeros(len(write)), f[write]]))
        y = contact.wheel_rail_y + contact.ecc
        zero = np.zeros_like(f)
        if contact.rail_line is not None and contact.wheel_rows is not None:   # down on the rail, spread by it
            contact.rail_line.share_loads(xw, y, f, contact.wheel_rows, take_back=False)
            contact.span.loads.add(xw, y, contact.zr, np.column_stack([-fx, zero, zero]))
            return
        contact.span.loads.add(xw, y, contact.zr, np.column_stack([-fx, zero, -f]))
