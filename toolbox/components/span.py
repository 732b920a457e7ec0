"""The span and its bearings as components, and the span-load accumulator every load on the
rail (moving axle forces, brake forces, tread forces, convective damping) goes through."""
from __future__ import annotations

import numpy as np

from bridgetrain import deck_twist
from bridgetrain.catalogue import series
from bridgetrain.components.base import Component, Context
from bridgetrain.components.friction_limits import StepLimits
from bridgetrain.crossing import COMPLETE, complete, crossing_state
from bridgetrain.deck_acceleration import deck_points, envelope, interval_mean, track_line_acceleration
from bridgetrain.declarations.components import span as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.models.moving_loads import add_equivalent_loads
from bridgetrain.models.span import add_span, span_geometry
from bridgetrain.models.supports import add_bearings, default_bearings, line_friction, sticking_stiffness
from bridgetrain.nonlinear.friction import FrictionSpec, add_friction
from bridgetrain.nonlinear.friction_rules import rule_of
from bridgetrain.signals import en1990_cutoff

_KINEMATICS = {"Position": "displacement", "Velocity": "velocity", "Acceleration": "acceleration"}
_SEGMENT = {"Displacement": "displacement", "Rotation": "rotation", "Velocity": "velocity", "Acceleration": "acceleration",
            "AngularVelocity": "angular_velocity", "AngularAcceleration": "angular_acceleration"}


def max_deflection(ds) -> float:
    """Largest downward midspan displacement [m] (positive) of a run's datasets, NaN without
    samples: the summary's max_deflection (Span) and the design envelope's (SpanLinks)."""
    w = ds["bridge/midspan/displacement"].data
    return float(max(0.0, -w[:, 2].min())) if w.shape[0] else np.nan


def twist_gauge(case) -> float:
    """Track gauge [m] of the twist (toolbox/deck_twist.py): the vehicles' ``track.gauge``;
    for force trains (moving forces, HSLM) 1.435 m unless ``track.gauge`` is set."""
    from bridgetrain.config import MULTIBODY_KINDS
    if case.config["train"]["kind"] in MULTIBODY_KINDS or "gauge" in (case.user.get("track") or {}):
        return float(case.config["track"]["gauge"])
    return deck_twist.STANDARD_GAUGE


class SpanLoads:
    """Loads on the span accumulated during a step as the statically equivalent force and moment
    at each segment's reference point (models/moving_loads.add_equivalent_loads), written once per
    step by ``flush`` (only the segments loaded now or at the last flush)."""

    def __init__(self, geometry, handles, rail=None):
        self.geometry, self.handles = geometry, handles
        self.rail = rail        # RailCoupling: the x-components go into the rail (components/rail_track.py)
        self.length = float(geometry.x_ref[-1])
        self.n = geometry.x_ref.size
        self.forces = self.moments = None     # nothing this step yet
        self.loaded = np.zeros(self.n, dtype=bool)

    def _arrays(self):
        if self.forces is None:
            self.forces, self.moments = np.zeros((self.n, 3)), np.zeros((self.n, 3))
        return self.forces, self.moments

    def add(self, x, y, z: float, force) -> None:
        """Point forces ``force`` (n, 3) [N] at (x, y, z) [m] (z above the span axis); points off
        the span (x <= 0 or x >= L, on the rigid approach) and zero forces are skipped."""
        x = np.asarray(x, dtype=float)
        force = np.asarray(force, dtype=float)
        if self.rail is not None:
            self.rail.collect(x, force[:, 0])
            force = force.copy()
            force[:, 0] = 0.0
        on = (x > 0.0) & (x < self.length) & np.any(force != 0.0, axis=1)
        if np.any(on):
            forces, moments = self._arrays()
            add_equivalent_loads(self.geometry, x[on], y[on] if np.ndim(y) else y, z, force[on], forces, moments)

    def add_segment_loads(self, forces: np.ndarray, moments: np.ndarray) -> None:
        """Add per-segment force (N, 3) [N] and moment (N, 3) [N m] at the reference points (the
        arrays are taken over when nothing else was added this step)."""
        if self.forces is None:
            self.forces, self.moments = forces, moments
        else:
            self.forces = self.forces + forces
            self.moments = self.moments + moments

    def flush(self, system) -> None:
        """Write the step's accumulated span loads to the segments (those loaded now or before)."""
        if self.forces is None:
            rows, active = np.flatnonzero(self.loaded), np.zeros(self.n, dtype=bool)
            forces = moments = np.zeros((rows.size, 3))
        else:
            active = np.any(self.forces != 0.0, axis=1) | np.any(self.moments != 0.0, axis=1)
            rows = np.flatnonzero(active | self.loaded)
            forces, moments = self.forces[rows], self.moments[rows]
        if rows.size:
            system.set_loads([self.handles.force_loads[i] for i in rows], forces)
            system.set_loads([self.handles.torque_loads[i] for i in rows], moments)
        self.loaded = active
        self.forces = self.moments = None


class Span(Component):
    """The girder: rigid segments, elastic links, Rayleigh damping and gravity (models/span.py);
    outputs the midspan and segment kinematics from the dead-load equilibrium."""

    name = "span"

    def __init__(self, case, gravity: bool = True):
        self.case = case
        self.params = case.span
        self.geometry = span_geometry(self.params)
        self.gravity = case.solver.gravity if gravity else 0.0
        self.rail = None
        if case.config["track"]["rail_coupling"]:
            from bridgetrain.components.rail_track import RailCoupling
            self.rail = RailCoupling(case, self.geometry)

    def build(self, system, ctx: Context) -> None:
        self.handles = add_span(system, self.params, self.geometry, self.gravity)
        if self.rail is not None:
            self.rail.build(system, self.handles)
        self.loads = SpanLoads(self.geometry, self.handles, self.rail)
        ctx.parts["span"] = self

    def midspans(self) -> np.ndarray:
        """x [m] of every span's midspan."""
        supports = self.params.support_positions()
        return 0.5 * (supports[:-1] + supports[1:])

    def _point(self, x: float) -> tuple[int, list]:
        i = int(self.geometry.segment_of(x))
        return i, [x - self.geometry.x_ref[i], 0.0, 0.0]

    def midspan(self) -> tuple[int, list]:
        """(segment index, local position [m]) of the span axis point at the first span's midspan
        (x = L/2 for one span)."""
        return self._point(float(self.midspans()[0]))

    def add_sensors(self, system) -> None:
        i_mid, local = self.midspan()
        self.s_mid = {v: system.body_sensor(self.handles.bodies[i_mid], local, v) for v in _KINEMATICS}
        self.s_spans = {v: [system.body_sensor(self.handles.bodies[i], loc, v)
                            for i, loc in map(self._point, self.midspans())] for v in _KINEMATICS}
        self.s_seg = {v: [system.node_sensor(n, v) for n in self.handles.nodes] for v in _SEGMENT}

    def after_static(self, system) -> None:
        sensors = [*self.s_mid.values(), *sum(self.s_seg.values(), []), *sum(self.s_spans.values(), [])]
        self.static = {s: system.sensor_value(s) for s in sensors}
        if self.rail is not None:
            self.rail.after_static(system)

    def end_step(self, system, step) -> None:
        if self.rail is not None:
            self.rail.apply(system, self.loads, step.t)
        self.loads.flush(system)

    def output_times(self, system) -> np.ndarray:
        """The output times t [s] of the run (those of the span's sensors)."""
        return system.history(self.s_mid["Position"])[0]

    def outputs(self, system, t, earlier: dict) -> dict:
        ds = {}
        x_mid = float(self.midspans()[0])

        def hist(sensor):
            return system.history(sensor)[1] - self.static[sensor]

        for v, sensor in self.s_mid.items():
            ds[f"bridge/midspan/{_KINEMATICS[v]}"] = series(f"bridge/midspan/{_KINEMATICS[v]}", hist(sensor), {"x": x_mid})
        ds["bridge/midspan/acceleration"].attrs["en1990_cutoff_Hz"] = self.en1990_cutoff()
        for v, sensors in self.s_spans.items():
            path = f"bridge/spans/midspan/{_KINEMATICS[v]}"
            ds[path] = series(path, np.stack([hist(sn) for sn in sensors], axis=1))
        ds["bridge/spans/midspan/x"] = series("bridge/spans/midspan/x", self.midspans())
        ds["bridge/spans/length"] = series("bridge/spans/length", np.asarray(self.params.span_lengths(), float))
        for v, sensors in self.s_seg.items():
            path = f"bridge/segments/{_SEGMENT[v]}"
            ds[path] = series(path, np.stack([hist(sn) for sn in sensors], axis=1))
        ds["bridge/segments/x"] = series("bridge/segments/x", self.geometry.x_ref.copy())
        w = ds["bridge/segments/displacement"].data[:, :, 2]
        ds["bridge/segments/deflection_envelope"] = series("bridge/segments/deflection_envelope", np.stack(
            [w.min(axis=0), w.max(axis=0)], axis=1) if w.shape[0] else np.full((w.shape[1], 2), np.nan))
        x, seg = deck_points(self.geometry)
        step = self.case.solver.time_step
        dt = float(t[1] - t[0]) if t.size > 1 else step
        acc, ang = ds["bridge/segments/acceleration"].data, ds["bridge/segments/angular_acceleration"].data
        if dt > 1.5 * step:     # outputs every k-th step: interval means, no aliasing (deck_acceleration.py)
            acc = interval_mean(ds["bridge/segments/velocity"].data, acc, dt)
            ang = interval_mean(ds["bridge/segments/angular_velocity"].data, ang, dt)
        a = track_line_acceleration(acc, ang, self.geometry.x_ref, x, seg, self.params.track_eccentricity)
        cutoff = {"en1990_cutoff_Hz": self.en1990_cutoff()}
        ds["bridge/deck/x"] = series("bridge/deck/x", x)
        ds["bridge/deck/acceleration"] = series("bridge/deck/acceleration", a, cutoff)
        ds["bridge/deck/acceleration_envelope"] = series("bridge/deck/acceleration_envelope",
                                                         envelope(a, dt, cutoff["en1990_cutoff_Hz"]), cutoff)
        ds["bridge/deck/acceleration_envelope_raw"] = series("bridge/deck/acceleration_envelope_raw",
                                                             envelope(a, dt, None))
        starts = deck_twist.base_starts(self.geometry.x_ref)
        gauge = twist_gauge(self.case)
        ds["bridge/deck/twist_x"] = series("bridge/deck/twist_x", starts)
        ds["bridge/deck/twist"] = series("bridge/deck/twist", deck_twist.twist(
            ds["bridge/segments/rotation"].data[:, :, 0], self.geometry.x_ref, self.geometry.girder, gauge, starts),
            {"gauge": gauge})
        if self.rail is not None:
            ds.update(self.rail.outputs(t))
        return ds

    def en1990_cutoff(self) -> float:
        """Cut-off frequency [Hz] of the EN 1990 deck acceleration: from the span's f1 and f3 (bridgetrain.signals)."""
        p = self.params
        return en1990_cutoff(p.vertical_frequency(1), p.vertical_frequency(3))

    def summary(self, ds) -> dict:
        """max_deflection [m] (largest downward midspan displacement), max_acceleration and
        max_acceleration_en1990 [m s-2] (the largest of the deck envelopes, raw and in the EN
        range) with the latter's x [m], the EN-range midspan value, static_deflection [m] of the
        same train (influence line of the same span model, toolbox/static_deflection.py) and
        daf [-] = max_deflection / static_deflection."""
        from bridgetrain.static_deflection import static_midspan_deflection

        t = ds["time"].data
        dt = float(t[1] - t[0]) if t.size > 1 else self.case.solver.time_step
        w = ds["bridge/midspan/displacement"].data
        env, raw = ds["bridge/deck/acceleration_envelope"].data, ds["bridge/deck/acceleration_envelope_raw"].data
        ok = w.shape[0] > 0 and np.all(np.isfinite(env))
        out: dict       # numbers, and the crossing state (a word)
        out = {"max_deflection": max_deflection(ds),
               "max_acceleration": float(raw.max()) if ok else np.nan,
               "max_acceleration_en1990": float(env.max()) if ok else np.nan,
               "max_acceleration_en1990_x": float(ds["bridge/deck/x"].data[np.argmax(env)]) if ok else np.nan,
               "max_acceleration_en1990_midspan":
                   float(envelope(ds["bridge/midspan/acceleration"].data[:, 2:], dt, self.en1990_cutoff())[0])
                   if w.shape[0] else np.nan}
        twist = ds["bridge/deck/twist"].data
        out["max_twist"] = float(np.abs(twist).max()) if twist.size and np.all(np.isfinite(twist)) else np.nan
        out["twist_gauge"] = twist_gauge(self.case)
        out["first_lateral_frequency"] = self.params.lateral_frequency(1)
        from bridgetrain.design_check import factors, lm71_deck_effects
        out["lm71_twist"] = float(factors(self.case)["Phi"] * lm71_deck_effects(self.case)["twist"].max())
        out["static_deflection"] = static_midspan_deflection(self.case)
        out["crossing"] = crossing_state(self.case, ds)
        out["daf"] = (out["max_deflection"] / out["static_deflection"]
                      if out["static_deflection"] > 0 and out["crossing"] == COMPLETE else np.nan)
        if self.rail is not None:
            out.update(self.rail.summary(ds))
        return out


class Bearings(Component):
    """The bearings (models/supports.py) and, with ``nonlinear.friction``, stick-slip friction
    mu N along x in the sliding bearings (the vertical bearings of longitudinally free lines) (rule "coulomb", N the bearing's current vertical
    reaction in the state the friction acts in: components/friction_limits.py).

    The friction elements are inactive for the static solution (the free end finds its
    dead-load position free in x, as a sliding bearing does when the span is erected) and are
    switched on, sticking at that state, after it: were they active, the static solution would
    hold the chain's dead-load shortening (micrometres) in the stiff bristles, a stored force of
    tens of kN that the first step releases."""

    name = "bearings"

    def __init__(self, case):
        self.case = case
        nl = case.config["nonlinear"]
        self.mu = nl["bearing_friction"] if nl["friction"] else None     # each line's own: line_friction
        self.k_stick = nl["bearing_sticking_stiffness"]     # None: from the physical compliances
        self.rule = rule_of("coulomb")    # mu N, bound once (called every step)
        self.friction = []   # [(CoordinateElement, BearingHandles)]
        self.mu_of = np.zeros(0)   # friction coefficient of each, its line's (models/supports.py line_friction)
        self.limits = StepLimits([], self.bearing_limits)   # their mu N, from the state they act on

    def build(self, system, ctx: Context) -> None:
        span = ctx["span"]
        self.span = span
        self.handles = add_bearings(system, span.handles, span.geometry, default_bearings(span.params, span.geometry))
        ctx.parts["bearings"] = self
        if self.mu is None:
            return
        geo = span.geometry
        sliding = [bh for bh in self.handles if bh.bearing.sliding]
        vertical = sum(1 for bh in self.handles if bh.bearing.axes[2] is not None)
        n_estimate = float(geo.masses.sum()) * span.gravity / max(vertical, 1)  # dead load, until updated
        self.mu_of = np.array([line_friction(span.params, bh.bearing.line, self.mu) for bh in sliding])
        for bh, mu in zip(sliding, self.mu_of):
            br = bh.bearing
            k = self.k_stick or sticking_stiffness(span.params, sum(1 for o in sliding if o.bearing.line == br.line),
                                                   br.line)
            # sticking damping 1e-3 s x the stiffness (8.6 % of critical for the 33.6 m girder at 1e10 N/m)
            spec = FrictionSpec(limit=mu * n_estimate, sticking_stiffness=k, sticking_damping=1e-3 * k)
            el = add_friction(system, span.handles.ground, span.handles.bodies[br.point], [br.x, br.y, br.z],
                              [0.0, br.y, br.z], [1, 0, 0], spec)
            system.set_active(el.connector, False)
            self.friction.append((el, bh))
        self.limits = StepLimits([el for el, _ in self.friction], self.bearing_limits)

    def add_sensors(self, system) -> None:
        self.s_brg = [[(system.object_sensor(o.index, o.output), o.sign) for o in bh.objects] for bh in self.handles]
        self.s_fric = [system.object_sensor(el.connector, "Force") for el, _ in self.friction]

    def after_static(self, system) -> None:
        for el, _ in self.friction:
            system.set_active(el.connector, True)
        system.start_sticking([el for el, _ in self.friction])
        self.limits.start(system)

    def after_rest(self, system) -> None:
        # Dead-load reactions from the dynamic solver itself, one step at rest: Exudyn 1.13's
        # static solver reports constraint forces with the opposite sign of the dynamic solver's.
        self.dead = np.array([sum((sign * system.history(sn)[1][0] for sn, sign in objs), np.zeros(3))
                              for objs in self.s_brg])

    def bearing_limits(self, system) -> np.ndarray:
        """mu N [N] of each sliding bearing, N its vertical reaction in the current state."""
        normal = np.array([sum(abs(np.asarray(system.output(o.index, o.output))[2]) for o in bh.objects)
                           for _, bh in self.friction])
        return self.rule({"mu": self.mu_of}, normal, False)

    def update(self, system, step) -> None:
        self.limits.predict(system)

    def correct(self, system) -> float:
        return self.limits.correct(system)

    def outputs(self, system, t, earlier: dict) -> dict:
        ds = {}
        forces = np.stack([sum((sign * system.history(sn)[1] for sn, sign in objs), np.zeros((t.size, 3)))
                           for objs in self.s_brg], axis=1)
        names = [bh.bearing.name for bh in self.handles]
        ds["bridge/supports/force"] = series("bridge/supports/force", forces - self.dead[None], {"names": names})
        longitudinal = ds["bridge/supports/force"].data[:, :, 0].sum(axis=1)
        if self.s_fric:
            fnames = [bh.bearing.name for _, bh in self.friction]
            # the element's force output is the force on its first body (ground): minus that on the span
            friction = -np.column_stack([system.history(sn)[1][:, 0] for sn in self.s_fric])
            ds["bridge/supports/friction_force"] = series("bridge/supports/friction_force", friction, {"names": fnames})
            longitudinal = longitudinal + friction.sum(axis=1)
        ds["bridge/supports/longitudinal_force"] = series("bridge/supports/longitudinal_force", longitudinal)
        ds["bridge/supports/dead_load_force"] = series("bridge/supports/dead_load_force", self.dead, {"names": names})
        from bridgetrain.static_deflection import static_support_reactions
        lines = self.span.geometry.supports
        line_of = [int(np.argmin(np.abs(lines - bh.bearing.x))) for bh in self.handles]
        vertical = ds["bridge/supports/force"].data[:, :, 2]
        reaction = np.column_stack([vertical[:, [b for b, ln in enumerate(line_of) if ln == k]].sum(axis=1)
                                    for k in range(lines.size)])
        ds["bridge/supports/reaction"] = series("bridge/supports/reaction", reaction, {"x": np.asarray(lines, float)})
        ds["bridge/supports/static_reaction_envelope"] = series("bridge/supports/static_reaction_envelope",
                                                                static_support_reactions(self.case))
        total = vertical + self.dead[None, :, 2]
        extreme = (np.column_stack([total.min(axis=0), total.max(axis=0)]) if total.shape[0]
                   else np.full((len(names), 2), np.nan))
        extreme[[bh.bearing.axes[2] is None for bh in self.handles]] = np.nan   # guides: no vertical force
        ds["bridge/bearings/force"] = series("bridge/bearings/force", extreme, {"names": names})
        ds.update(self.deck_ends(earlier))
        return ds

    def deck_ends(self, earlier: dict) -> dict:
        """End rotations at the bearing lines and the deck ends' delta_H, delta_V (declared
        above) from the segments' displacement and rotation (Span's outputs)."""
        if "bridge/segments/rotation" not in earlier:     # a span without segments (modal)
            return {}
        geo = self.span.geometry
        points = [(k, i) for k, line in enumerate(geo.support_points) for i in line]
        ends = set(np.flatnonzero(~geo.inner_points()).tolist())
        seg = [i for _, i in points]
        phi = earlier["bridge/segments/rotation"].data
        u = earlier["bridge/segments/displacement"].data
        x = np.array([geo.x_ref[i] for i in seg], dtype=float)
        end_mask = np.array([i in ends for i in seg], dtype=bool)
        out = {"bridge/supports/end_rotation": series(
            "bridge/supports/end_rotation", phi[:, seg, 1], {"x": x, "deck_end": end_mask.astype(np.int8)})}
        z_top = float(self.case.config["bridge"]["rail_height"])
        at_end = [i for i in seg if i in ends]
        d_h = u[:, at_end, 0] + phi[:, at_end, 1] * z_top
        d_v = u[:, at_end, 2]
        out["bridge/supports/deck_end_displacement"] = series(
            "bridge/supports/deck_end_displacement", np.stack([d_h, d_v], axis=-1),
            {"x": np.array([geo.x_ref[i] for i in at_end], dtype=float), "z_top": z_top})
        return out

    def summary(self, ds) -> dict:
        """max_bearing_longitudinal [N] (largest |bridge/supports/longitudinal_force|),
        max_bearing_vertical [N] (largest train-induced vertical force of one bearing), the
        support shear [N] (bearing lines' reactions) and its ratio to the static one (NaN unless
        the crossing is complete, toolbox/crossing.py)."""
        f = ds["bridge/supports/force"].data
        lon = ds["bridge/supports/longitudinal_force"].data
        reaction = ds["bridge/supports/reaction"].data
        static = ds["bridge/supports/static_reaction_envelope"].data
        peak = np.abs(reaction).max(axis=0) if reaction.shape[0] else np.full(static.size, np.nan)
        loaded = static > 1e-9 * max(static.max(initial=0.0), 1.0)
        extreme = ds["bridge/bearings/force"].data
        deck = {"max_end_rotation": np.nan, "max_deck_end_displacement": np.nan, "max_deck_end_vertical": np.nan,
                "lm71_end_rotation": np.nan, "lm71_deck_end_displacement": np.nan, "lm71_deck_end_vertical": np.nan,
                "min_bearing_force": float(np.nanmin(extreme[:, 0])) if extreme.size else np.nan}
        if "bridge/supports/end_rotation" in ds:
            from bridgetrain.design_check import lm71_deck_effects
            lm = lm71_deck_effects(self.case)
            deck.update(lm71_end_rotation=float(lm["end_rotation"].max()),
                        lm71_deck_end_displacement=float(lm["delta_h"].max()),
                        lm71_deck_end_vertical=float(lm["delta_v"].max()))
            rot = ds["bridge/supports/end_rotation"]
            ends = np.asarray(rot.attrs["deck_end"], dtype=bool)
            dend = ds["bridge/supports/deck_end_displacement"].data
            if rot.data.shape[0] and ends.any():
                deck.update(max_end_rotation=float(np.abs(rot.data[:, ends]).max()),
                            max_deck_end_displacement=float(np.abs(dend[..., 0]).max()),
                            max_deck_end_vertical=float(np.abs(dend[..., 1]).max()))
        return {**deck, "max_bearing_longitudinal": float(np.abs(lon).max()) if lon.size else np.nan,
                "max_bearing_vertical": float(np.abs(f[:, :, 2]).max()) if f.size else np.nan,
                "max_support_shear": float(peak.max()) if peak.size else np.nan,
                "static_support_shear": float(static.max(initial=0.0)),
                "daf_support_shear": float(np.max(peak[loaded] / static[loaded]))
                if loaded.any() and complete(self.case, ds) else np.nan}

