"""The modal span under vehicles with bodies (``[bridge] model = "modal"``, freight trains,
sprung masses, wheelsets): the span's kept modes as one reduced elastic body in the Exudyn
system, and per wheel-carrying vehicle body a *rail carrier* that the wheel-rail contact acts on.

Modal body: q'' + 2 zeta w q' + w^2 q = Q (Exudyn ObjectGenericODE2, mass-normalised modes of
the segment model with its bearings projected out, toolbox/modal_run.ModalModel), Q = Phi^T f
of the span loads Python applies (tread, brake, convective forces: ``ModalSpanLoads``).

Rail carrier: a small rigid body travelling with its vehicle body, held by a linear constraint
(Exudyn ObjectConnectorCoordinateVector) to the rail's rigid motion at its x:

    q_c = Psi(x) Phi q + (x - X_c, 0, 0, 0, 0, 0),

Psi(x) (6, n_ode2) the translation and rotation, at the span axis under x, of the rail line
over the span's segment coordinates: with ``track.rail_line = "segments"`` the rigid motion of
the segment under x (u_i + theta_i x (x - x_i, 0, 0); zero off the span), with "smooth" the
smooth rail line's rows (models/rail_line.RailLineRows: vertical z, lateral y, the
cross-level's roll, also over the approach within the kernel's reach), so a rail point
(0, y, z_r) on the carrier moves as that rail point does. The carrier rolls and yaws with the
rail but neither pitches nor follows the span's own motion along x: its z follows the rail line
along x, so the rail slope's convective rate V dz/dx is in the carrier's own velocity (the
contact damping sees it), and the contact normal stays vertical; no connection on the carrier
acts along x (the creep connector has lateral and yaw terms only, braking and traction reach
the span as span loads, components/drive.py), so an x row would only pass the carrier's own
inertia to the span, and the segments' rotations that the rail top's x would follow step at
every link (measured: the default modes' EN deck acceleration on R1 rose 11 % from 13 to 40
modes with it, the higher modes rung at every link crossing).
(Measured: with the pitch row as well, the normal tilting with the span's slope, one loaded
wagon at 80 km/h went unstable on the segments' rail line, the deck acceleration growing to
12 m/s2, and the smooth line's deflection came out 5 % above the segment span's; without it
the deflection agrees with the segment span to 0.01 %. What is left out is the normal force's
longitudinal part N dz/dx on the deflected span, below 0.1 % of N.) The wheels' contacts,
the creep connector and the flange stops are built on the carrier and never change body (no
marker re-targeting, no index-list rebuilds); each step Psi Phi and the offset of the
carriers are rewritten at the predicted x (Step.x_bodies). The constraint force passes the
contact forces to the modes through Psi^T exactly (the smooth rail's load spread included,
without the segment model's one-step lag). The carrier's mass (CARRIER_MASS) is negligible
against a wheelset's (1 kg against 1.4 t; its inertia force is part of the load on the span).

Outputs: the segment coordinates by the mode-acceleration method (toolbox/modal_run.py),
u = G f + Phi (q - Q / w^2) with G the static compliance of the segment model and f the load on
the span at every output time, from the modal body's reference, the span's dead-load state
without the train (the segment span measures from its static state with the train where it
starts: the same while the train starts before the span, as freight trains do) (constraint forces mapped by Psi^T plus
the span loads), v = Phi q', a = Phi q''; then the Span, Bearings and SpanLinks components'
own output code gives every span dataset and summary.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridgetrain.components.base import Component, Context, held
from bridgetrain.components.span import SpanLoads
from bridgetrain.declarations.components import modal_span as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.models.rail_line import grid_interpolate

CARRIER_MASS = 1.0        # kg, each rail carrier (negligible: its inertia load is in the span load)
CARRIER_INERTIA = 0.1     # kg m2, about each axis
ROW_GRID = 0.02           # m, grid of the carriers' row table
# this component's numerics, in time steps (not solver settings, toolbox/solver_settings.py: they
# change how fast a step is computed, not which steps are computed or sampled)
FAR_INTERVAL = 10         # steps between offset writes of carriers far from the span (their rows are 0)
JACOBIAN_INTERVAL = 10    # steps between Newton Jacobian updates while rows change (measured, bench/bench_r1.py)


@dataclass(frozen=True)
class ModalHandles:
    """What the vehicle components read of the span's handles: the ground body."""

    ground: int


@dataclass
class Carrier:
    """A rail carrier: its body, node, constraint, the vehicle body it follows and its reference x [m]."""

    node: int
    body: int
    constraint: int
    vehicle_body: int
    x_ref: float


class ModalSpanLoads(SpanLoads):
    """Span loads as on the segment span, written as modal forces Q = Phi_F^T F + Phi_M^T M and
    recorded (time, forces, moments) for the outputs."""

    def __init__(self, span: ModalSpan):
        super().__init__(span.geometry, None)
        self.span = span
        self.written = False
        self.history: list = []      # (t, forces (N, 3), moments (N, 3)) when they change

    def flush(self, system, t: float = 0.0) -> None:
        """Write the step's accumulated span loads as modal forces (zero once when none act); t [s] for the record."""
        if self.forces is None:
            if self.written:
                system.set_modal_forces(self.span.modal_object, np.zeros(self.span.n_modes))
                self.history.append((t, np.zeros((self.n, 3)), np.zeros((self.n, 3))))
                self.written = False
            return
        q = self.span.phi_force.T @ self.forces.ravel() + self.span.phi_moment.T @ self.moments.ravel()
        system.set_modal_forces(self.span.modal_object, q)
        self.history.append((t, self.forces, self.moments))
        self.written = True
        self.forces = self.moments = None


class ModalSpan(Component):
    """The modal span with its rail carriers (module docstring); the span, bearings and links'
    outputs come from its modal solution."""

    name = "span"
    update_priority = 0.5       # after the vehicles' kinematics (Step.x_bodies), before the flush
    # its discontinuous-iteration settings (at most 2 solutions of a step, 1 kN): the case's
    # solver settings (toolbox/solver_settings.py MODAL_DISCONTINUOUS)

    def __init__(self, case):
        from bridgetrain.modal_run import modal_model

        self.case = case
        self.model = modal_model(case)
        self.params = case.span
        self.geometry = self.model.span.geometry
        b = case.config["bridge"]
        self.zr, self.ecc = b["rail_height"], b["track_eccentricity"]
        self.smooth = None
        if case.config["track"]["rail_line"] == "smooth":
            from bridgetrain.models.rail_line import rail_kernels, rail_line_rows
            vertical, lateral = rail_kernels(case.config["track"])
            self.reach = max(vertical.offsets[-1], lateral.offsets[-1])
            self.smooth = rail_line_rows(self.geometry, vertical, lateral, self.zr)
        else:
            self.reach = 0.0
        phi, index = self.model.phi, self.model.index
        self.n_modes = phi.shape[1]
        self.n_ode2 = phi.shape[0]
        self.phi_force = phi[(index[:, None] + np.arange(3)[None, :]).ravel()]        # (3N, m)
        self.phi_moment = phi[(index[:, None] + np.arange(3, 6)[None, :]).ravel()]
        self.carriers: list[Carrier] = []
        self.table = None               # the rows' table (rows)
        self.record: list = []          # (t, x of every carrier (n_c,), multipliers (n_c, 6)) per step

    # --- building ------------------------------------------------------------------------
    def build(self, system, ctx: Context) -> None:
        model = self.model
        self.modal_node, self.modal_object, self.modal_marker = system.add_modal_body(model.omega,
                                                                                       model.zeta)
        self.handles = ModalHandles(system.add_ground())
        self.loads = ModalSpanLoads(self)
        ctx.parts["span"] = self

    def add_carrier(self, system, vehicle_body: int, x_ref: float) -> int:
        """A rail carrier following vehicle body ``vehicle_body`` (its index in the Vehicles
        component), reference point on the span axis under the track's centre (y = -e, the
        track eccentricity e) at x_ref [m]; its body (rail points on it at (dx, y_rail + e, z_r))."""
        node, body = system.add_rigid_body([x_ref, -self.ecc, 0.0], CARRIER_MASS,
                                           [CARRIER_INERTIA] * 3 + [0.0, 0.0, 0.0])
        rows = self.rows(np.array([x_ref]))[0]
        constraint = system.add_linear_constraint(self.modal_marker, system.add_node_coordinates(node),
                                                  rows, np.eye(6), np.zeros(6))
        self.carriers.append(Carrier(node, body, constraint, int(vehicle_body), float(x_ref)))
        return body

    def after_assemble(self, system) -> None:
        self.c_vehicle = np.array([c.vehicle_body for c in self.carriers], dtype=int)
        self.c_x = np.array([c.x_ref for c in self.carriers])
        self.c_index = np.array([system.node_index(c.node) for c in self.carriers], dtype=int)
        self.constraints = [c.constraint for c in self.carriers]
        self.near = np.zeros(len(self.carriers), dtype=bool)
        self.x_written = self.c_x.copy()
        self.steps_rows = 0
        self.steps_done = 0

    # --- the rail's kinematic rows -------------------------------------------------------
    def segment_rows(self, x: np.ndarray) -> np.ndarray:
        """Psi(x) (n, 6, n_ode2): the carrier coordinates (u_x, u_y, u_z, theta_x, theta_y,
        theta_z) at each x [m] per segment ODE2 coordinate of the span model (module docstring)."""
        x = np.asarray(x, dtype=float)
        geo, index = self.geometry, self.model.index
        length = float(geo.x_ref[-1])
        out = np.zeros((x.size, 6, self.n_ode2))
        on = np.flatnonzero((x > 0.0) & (x < length))
        seg = geo.segment_of(x[on])
        lx = x[on] - geo.x_ref[seg]
        j = index[seg]
        # the segment's rigid motion at (lx, 0, 0): u + theta x (lx, 0, 0) = (u_x, u_y + th_z lx, u_z - th_y lx)
        # the carrier neither pitches nor follows the span along x (module docstring)
        out[on, 1, j + 1] = 1.0
        out[on, 1, j + 5] = lx
        out[on, 2, j + 2] = 1.0
        out[on, 2, j + 4] = -lx
        out[on, 3, j + 3] = 1.0
        out[on, 5, j + 5] = 1.0
        if self.smooth is None:
            return out
        near = np.flatnonzero((x > -self.reach) & (x < length + self.reach))
        r = self.smooth.at(x[near])             # (k, N, 7): C_w, C_tx, C_ty, S_ty, L_v, L_tz, L_tx
        rows = np.zeros((near.size, 6, self.n_ode2))
        cols = index[None, :]
        k = np.arange(near.size)[:, None]
        rows[k, 2, cols + 2] = r[:, :, 0]                      # z = C_w w + C_ty phi_y
        rows[k, 2, cols + 4] = r[:, :, 2]
        rows[k, 3, cols + 3] = r[:, :, 1]                      # roll: z(y) = z + y C_tx phi_x
        rows[k, 1, cols + 1] = r[:, :, 4]                      # y_rail = L_v v + L_tz phi_z + L_tx phi_x
        rows[k, 1, cols + 5] = r[:, :, 5]
        rows[k, 1, cols + 3] = r[:, :, 6]
        rows[:, 1] += self.zr * rows[:, 3]                     # the carrier's y at the axis: y_rail + z_r theta_x
        rows[:, 5] = out[near][:, 5]                           # about z the segment's own
        out[near] = rows
        return out

    def rows(self, x: np.ndarray) -> np.ndarray:
        """Psi(x) Phi (n, 6, m): the carrier coordinates per modal coordinate, interpolated
        linearly in a table on a ROW_GRID grid over the span and the rail line's reach (made
        on first use; zero beyond it). Interpolation error for a mode of wavelength lambda:
        (pi h / lambda)^2 / 2, below 1e-4 for lambda > 6 m; over a link of the segments' rail
        line the rows' step is spread over one grid interval."""
        if self.table is None:
            length = float(self.geometry.x_ref[-1])
            grid = np.arange(-self.reach - ROW_GRID, length + self.reach + 2 * ROW_GRID, ROW_GRID)
            self.table = np.concatenate([self.segment_rows(chunk) @ self.model.phi
                                         for chunk in np.array_split(grid, max(1, grid.size // 400))])
            self.table_x0 = float(grid[0])
        return grid_interpolate(self.table, self.table_x0, ROW_GRID, x)

    # --- per step ------------------------------------------------------------------------
    def update(self, system, step) -> None:
        """Record the constraint forces of the step just done, then place every carrier at its
        vehicle body's predicted x: rows rewritten for those over the span (or the rail line's
        reach) now or at the last step, the offset for all."""
        if not self.carriers:
            return
        if step.dt > 0.0:
            self.record.append((step.t - step.dt, self.x_written.copy(),
                                system.constraint_vectors(self.constraints, 6)))
        x = step.x_bodies[self.c_vehicle] if step.x_bodies is not None else self.c_x
        length = float(self.geometry.x_ref[-1])
        near = (x > -self.reach - 1.0) & (x < length + self.reach + 1.0)
        write = np.flatnonzero(near | self.near)
        rows = self.rows(x[write]) if write.size else None
        # a carrier more than 1 m beyond the rows' reach has no rows: no connection acts along x on
        # it (the contact normal is its z, the creep connector has no x terms), so its x may lag by
        # up to FAR_INTERVAL steps and 0.5 m; those near or coming near follow every step
        self.steps_done += 1
        lag = max(1, min(FAR_INTERVAL, int(0.5 / max(abs(step.speed) * step.dt, 1e-6))))   # <= 0.5 m behind
        moving = range(len(self.constraints)) if self.steps_done % lag == 0 else write
        offset = np.zeros(6)
        for k in moving:
            offset[0] = x[k] - self.c_x[k]
            system.set_linear_constraint(self.constraints[k], None, offset)
            self.x_written[k] = x[k]
        for n, k in enumerate(write):
            assert rows is not None     # computed when anything is written
            system.set_linear_constraint(self.constraints[k], rows[n], None)
        if write.size and step.dt > 0.0:
            self.steps_rows += 1
            if self.steps_rows % JACOBIAN_INTERVAL == 0:
                system.request_jacobian()
        self.near = near

    def end_step(self, system, step) -> None:
        self.loads.flush(system, step.t)

    def start(self, system) -> None:
        """The carriers travel at the train's initial speed."""
        if not self.carriers:
            return
        v = system.initial_velocities()
        v[self.c_index] = self.case.motion.velocity(0.0)
        system.set_initial_velocities(v)

    def add_sensors(self, system) -> None:
        self.s_q = {v: system.node_sensor(self.modal_node, v)
                    for v in ("Coordinates", "Coordinates_t", "Coordinates_tt")}

    def output_times(self, system) -> np.ndarray:
        """The output times [s] of the modal solution."""
        return system.history(self.s_q["Coordinates"])[0]

    # --- outputs ---------------------------------------------------------------------------
    def loads_at(self, t: np.ndarray) -> np.ndarray:
        """f (n, n_ode2) on the segment coordinates at the output times: the carriers' constraint
        forces through Psi^T and the span loads in force then."""
        f = np.zeros((t.size, self.n_ode2))
        if self.record:
            times = np.array([r[0] for r in self.record])
            k = np.clip(np.searchsorted(times, t - 1e-9), 0, times.size - 1)
            for row, j in enumerate(k):
                _t, x, lam = self.record[j]
                f[row] = np.einsum("nkj,nk->j", self.segment_rows(x), lam)
        h = self.loads.history
        if h:
            forces = held([e[0] for e in h], [e[1] for e in h], t)
            moments = held([e[0] for e in h], [e[2] for e in h], t)
            before = t < h[0][0] - 1e-12
            forces[before] = 0.0
            moments[before] = 0.0
            index = self.model.index
            for k in range(3):
                f[:, index + k] += forces[:, :, k]
                f[:, index + 3 + k] += moments[:, :, k]
        return f

    def outputs(self, system, t, earlier: dict) -> dict:
        from bridgetrain.modal_run import segment_solution, span_outputs

        q = system.history(self.s_q["Coordinates"])[1]
        qd = system.history(self.s_q["Coordinates_t"])[1]
        qdd = system.history(self.s_q["Coordinates_tt"])[1]
        f = self.loads_at(t)
        u, v, a = segment_solution(self.model, q, qd, qdd, f)
        ds, self._summary = span_outputs(self.model, self.case, t, u, v, a, f, earlier)
        return ds

    def summary(self, ds) -> dict:
        return dict(self._summary)
