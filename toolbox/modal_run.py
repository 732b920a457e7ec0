"""One run of a modal span (``[bridge] model = "modal"``) under moving forces or an HSLM train.

The span's components (Span, Bearings, SpanLinks; toolbox/components/) are built into an
Exudyn system as for a segment run, so the span is the same model; instead of Exudyn's time
integration, the linearised system (bearings projected out) gives the mass-normalised modes,
models/modal.py integrates the kept modes exactly, and the components read their sensors from
the modal solution (``ModalSystem.history``), so every output and summary is computed by the
same code as in a segment run.

Response (mode-acceleration method): displacements u(t) = U f(t) + sum_j phi_j (q_j - Q_j /
w_j^2), with U f the static response of the full segment model to the moving loads (one
factorisation, pre_analysis.unit_load_response) and the modal part the dynamic correction of
the kept modes, so section forces and reactions carry the quasi-static part of every mode;
velocities and accelerations from the kept modes (v = sum phi_j q_j', a = sum phi_j q_j'').
Link forces: K (p1 - p0) + beta K (p1' - p0') at each cut, as the links' spring-dampers;
bearing reactions from the dynamic equilibrium of the unprojected system, C^T lambda = M a +
D v + K u - f (C the bearings' constraint rows at their points).
"""
from __future__ import annotations

import time as _time

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.system import System

_SPAN_CACHE: dict = {}     # span configuration -> the modal model (one per process)


class ModalSystem(System):
    """A System whose in-memory sensors are answered from a modal solution: sensors are
    recorded (kind, item, local point, variable) and ``history`` computes them from the ODE2
    displacement, velocity and acceleration histories set by ``set_solution``."""

    def __init__(self):
        super().__init__()
        self.sensors = []
        self.solution = None

    def body_sensor(self, body, local, variable):
        """A sensor of a body point's ``variable``, computed from the modal solution; its handle."""
        self.sensors.append(("body", int(body), np.asarray(local, float), variable))
        return len(self.sensors) - 1

    def node_sensor(self, node, variable):
        """A sensor of a node's ``variable``, computed from the modal solution; its handle."""
        self.sensors.append(("node", int(node), None, variable))
        return len(self.sensors) - 1

    def object_sensor(self, obj, variable):
        """A sensor of an object's ``variable`` (a connection's force...), computed from the modal solution; its handle."""
        self.sensors.append(("object", int(obj), None, variable))
        return len(self.sensors) - 1

    def sensor_value(self, sensor):
        """At the static state: the kinematics are measured from the dead-load state (zero, but
        a point's position); a connection's output is its dead-load value (the solution's
        "static_objects", span_outputs)."""
        kind, item, local, variable = self.sensors[sensor]
        if kind == "body" and variable == "Position":
            return self.solution["body_x"][item] + local
        if kind == "object" and item in self.solution.get("static_objects", {}):
            return np.asarray(self.solution["static_objects"][item][variable][0], dtype=float)
        return np.zeros(3)

    def history(self, sensor):
        """(t, values (n, 3)) of a sensor from the modal solution (small rotations)."""
        sol = self.solution
        kind, item, local, variable = self.sensors[sensor]
        if kind == "object":
            return sol["t"], sol["objects"][item][variable]
        u, v, a = sol["u"], sol["v"], sol["a"]
        if kind == "node":
            i = sol["node_index"][item]
            src, off = {"Displacement": (u, 0), "Rotation": (u, 3), "Velocity": (v, 0), "Acceleration": (a, 0),
                        "AngularVelocity": (v, 3), "AngularAcceleration": (a, 3)}[variable]
            return sol["t"], src[:, i + off:i + off + 3]
        i = sol["body_index"][item]
        src = {"Position": u, "Displacement": u, "Velocity": v, "Acceleration": a}[variable]
        out = src[:, i:i + 3] + np.cross(src[:, i + 3:i + 6], local)
        if variable == "Position":
            out = out + sol["body_x"][item] + local
        return sol["t"], out


class ModalModel:
    """The modal model of one span configuration: modes, damping, static unit responses, the
    links' and bearings' kinematic rows (built once per process per configuration)."""

    def __init__(self, case):
        from bridgetrain.components.base import Context
        from bridgetrain.components.links import SpanLinks
        from bridgetrain.components.span import Bearings, Span
        from bridgetrain.models import modal
        from bridgetrain.modes import family_shares
        from bridgetrain.pre_analysis import unit_load_response
        from bridgetrain.static_deflection import _unit_axle_loads

        self.case = case
        system = ModalSystem()
        ctx = Context(case)
        # the modal span's bearings are linear (config: no friction in them with bridge.model = 'modal')
        self.span, self.bearings = Span(case, gravity=False), Bearings(case.without_friction())
        self.links = SpanLinks(case)
        for c in (self.span, self.bearings, self.links):
            c.build(system, ctx)
        system.assemble()
        self.system = system
        geo = self.span.geometry
        nodes = self.span.handles.nodes
        self.index = np.array([system.node_index(n) for n in nodes], dtype=int)
        M, K, D, _ = system.linearized_system(project=False)
        freqs, shapes, modal_damping = system.linearized_modes(damping=True)
        families = [family_shares(shapes[:, k], self.index, geo)[0] for k in range(shapes.shape[1])]
        kept = modal.select(freqs, families, case.span.vertical_frequency(1), case.config["bridge"]["modes"],
                            n3=case.span.vertical_frequency(3))
        self.frequencies, self.families = freqs[kept], [families[k] for k in kept]
        self.omega = 2 * np.pi * self.frequencies
        self.phi = shapes[:, kept]                                  # (n_ode2, m), mass-normalised
        self.zeta = modal_damping[kept] / (2 * self.omega)
        self.M, self.K, self.D = M, K, D
        self.steps = {}      # time step -> the modes' exact step coefficients
        self.links_map = None  # (6 n_links, n_ode2) link forces per ODE2 displacement, made on first use
        self._compliance = None
        self._dead = None      # (gravity, u, f) of dead_state, made on first use
        # static response to unit F_z, M_x, M_y at every reference point, and a unit axle's loads
        _span, _index, self.unit = unit_load_response(case)         # (n_ode2, 3 N)
        self.x_grid, self.unit_axle = _unit_axle_loads(case, geo, 0.02)   # (n_x, N, 3)
        self.dofs = (self.index[:, None] + np.array([2, 3, 4])[None, :]).ravel()   # F_z, M_x, M_y coordinates
        self._bearing_rows()
        for c in (self.span, self.bearings, self.links):
            c.add_sensors(system)

    def dead_state(self, gravity: float):
        """(u (n_ode2,), f (n_ode2,)): the linear static displacements [m, rad] with the bearings
        held under the span's dead load f: each segment's weight m_i g at its centre of mass
        (force (0, 0, -m_i g) and moment r_com x F at the reference point, the generalised forces
        of the rotation coordinates at zero angles) [N, N m]; cached per gravity [m s-2]."""
        key = float(gravity)
        if self._dead is None or self._dead[0] != key:
            f = np.zeros(self.M.shape[0])
            for i, m, r in zip(self.index, self.span.geometry.masses, self.span.geometry.com_offsets):
                weight = np.array([0.0, 0.0, -m * key])
                f[i:i + 3] += weight
                f[i + 3:i + 6] += np.cross([float(r), 0.0, 0.0], weight)   # r: the COM offset along x [m]
            self._dead = (key, self.system.linear_static(f[:, None])[:, 0], f)
        return self._dead[1], self._dead[2]

    def compliance(self) -> np.ndarray:
        """G (n_ode2, n_ode2): static displacements per unit generalised force on each segment
        coordinate, bearings held (one factorisation, System.linear_static), made on first use."""
        if self._compliance is None:
            self._compliance = self.system.linear_static(np.eye(self.M.shape[0]))
        return self._compliance

    def _bearing_rows(self):
        """Constraint rows (n_c, n_ode2) of the rigid bearing axes at their points (small
        rotations: delta p = delta x + delta theta x r), with the (bearing, axis) of each row."""
        rows, owner = [], []
        n_ode2 = self.M.shape[0]
        for b, bh in enumerate(self.bearings.handles):
            br = bh.bearing
            i = self.index[br.point]
            r = np.array([0.0, br.y, br.z])
            for axis, k in enumerate(br.axes):
                if k is None or k != 0.0:
                    continue
                e = np.eye(3)[axis]
                row = np.zeros(n_ode2)
                row[i:i + 3] = e
                row[i + 3:i + 6] = np.cross(r, e)
                rows.append(row)
                owner.append((b, axis))
        self.c_rows = np.array(rows).reshape(len(rows), n_ode2)
        self.c_owner = owner
        # lambda = P (M a + D v + K u - f), P the least-squares inverse of C^T: made once
        P = np.linalg.pinv(self.c_rows.T) if rows else np.zeros((0, n_ode2))
        self.reaction_maps = (P @ self.M, P @ self.D, P @ self.K, P)


def modal_model(case) -> ModalModel:
    """The modal model of the case's span, made once per span, track and kind of train in this
    process (its unit-axle loads depend on the track's rail line and on whether the train's
    wheels are spread by it: a key of the bridge alone let a run reuse a model of another
    rail line, measured: DAF +0.08 %)."""
    from bridgetrain.static_deflection import _span_key
    key = _span_key(case)
    if key not in _SPAN_CACHE:
        _SPAN_CACHE.clear()
        _SPAN_CACHE[key] = ModalModel(case)
    return _SPAN_CACHE[key]


def _segment_loads(model: ModalModel, case, t: np.ndarray) -> np.ndarray:
    """(n_t, 3 N) F_z, M_x, M_y at the reference points of the case's axles at times t."""
    x0, dx = model.x_grid[0], model.x_grid[1] - model.x_grid[0]
    w = model.unit_axle.reshape(model.x_grid.size, -1)
    out = np.zeros((t.size, w.shape[1]))
    position = case.motion.position(t)
    for offset, p in zip(case.axle_positions, case.axle_loads):
        x = position - offset
        s = (x - x0) / dx
        on = (s >= 0) & (s <= model.x_grid.size - 1)
        if not on.any():
            continue
        j = np.clip(np.floor(s[on]).astype(int), 0, model.x_grid.size - 2)
        f = (s[on] - j)[:, None]
        out[on] += p * ((1 - f) * w[j] + f * w[j + 1])
    return out


def run_modal(case, result) -> None:
    """Solve ``case`` on its modal span into ``result`` (datasets, summary, solver stats)."""
    from bridgetrain.components.moving_forces import TrainMotion
    from bridgetrain.models import modal

    start = _time.perf_counter()
    model = modal_model(case)
    h, end = case.solver.time_step, case.solver.end_time
    t = np.arange(0.0, end + 0.5 * h, h)
    f_seg = _segment_loads(model, case, t)                        # (n_t, 3N)
    phi_seg = model.phi[model.dofs]                                # (3N, m)
    load = f_seg @ phi_seg                                         # modal loads (n_t, m)
    if h not in model.steps:
        model.steps[h] = modal.foh_coefficients(model.omega, model.zeta, h)
    q, qd, qdd = modal.integrate(load, model.omega, model.zeta, h, model.steps[h])
    every = case.solver.output_every
    sel = slice(0, None, every)
    t_out, q, qd, qdd, load, f_seg = t[sel], q[sel], qd[sel], qdd[sel], load[sel], f_seg[sel]
    f_full = np.zeros((t_out.size, model.M.shape[0]))
    f_full[:, model.dofs] = f_seg
    u = f_seg @ model.unit.T + (q - load / model.omega ** 2) @ model.phi.T        # mode-acceleration method
    v, a = qd @ model.phi.T, qdd @ model.phi.T
    motion = TrainMotion(case)
    ds = result.datasets
    ds["time"] = series("time", t_out)
    span_ds, summary = span_outputs(model, case, t_out, u, v, a, f_full, ds)
    ds.update(span_ds)
    ds.update(motion.outputs(model.system, t_out, ds))
    summary.update(motion.summary(ds))
    result.summary = summary
    result.time_reached = end
    result.solver_stats = {"steps": int(t.size - 1), "newton_iterations": 0, "jacobian_updates": 0,
                           "discontinuous_iterations": 0, "solve_time": _time.perf_counter() - start}


def segment_solution(model: ModalModel, q, qd, qdd, f):
    """(u, v, a) (n, n_ode2) of the segment coordinates from the modal histories q, q', q''
    (n, m) and the load f (n, n_ode2) on the segment coordinates (from the same reference
    state): mode-acceleration method u = G f + Phi (q - Phi^T f / w^2), G the segment model's
    static compliance (module docstring)."""
    load = f @ model.phi
    u = f @ model.compliance().T + (q - load / model.omega ** 2) @ model.phi.T
    return u, qd @ model.phi.T, qdd @ model.phi.T


def span_outputs(model: ModalModel, case, t: np.ndarray, u, v, a, f, earlier: dict):
    """(datasets, summary) of the span, its bearings and links from the segment coordinates'
    u, v, a (n, n_ode2) and the load f (n, n_ode2) at the output times t [s], by the
    components' own output code (ModalSystem answers their sensors) for ``case``: the model is
    shared by every case on the same span in this process, so its components are given the
    case whose train and step their static values (static deflection, section envelopes) are of."""
    sol = {"t": t, "u": u, "v": v, "a": a, "objects": {}, "node_index": {}, "body_index": {}, "body_x": {}}
    span = model.span
    for n, b, i, x in zip(span.handles.nodes, span.handles.bodies, model.index, span.geometry.x_ref):
        sol["node_index"][int(n)] = int(i)
        sol["body_index"][int(b)] = int(i)
        sol["body_x"][int(b)] = np.array([float(x), 0.0, 0.0])
    # the connections carry the dead load as in the segment span (the kinematics are measured
    # from the dead-load state): their outputs at u + u_dead under f + f_dead, and at the dead
    # state alone for the components' static values (ModalSystem.sensor_value)
    u0, f0 = model.dead_state(case.solver.gravity)
    _link_outputs(model, sol, u + u0, v)
    _bearing_outputs(model, sol, u + u0, v, a, f + f0)
    dead: dict[str, dict] = {"objects": {}}
    _link_outputs(model, dead, u0[None], np.zeros((1, u0.size)))
    _bearing_outputs(model, dead, u0[None], np.zeros((1, u0.size)), np.zeros((1, u0.size)), f0[None])
    sol["static_objects"] = dead["objects"]
    system = model.system
    system.solution = sol
    parts = (span, model.bearings, model.links)
    for c in parts:
        c.case = case
        c.after_static(system)
    model.bearings.dead = np.array([sum((sign * system.sensor_value(sn) for sn, sign in objs), np.zeros(3))
                                    for objs in model.bearings.s_brg])
    ds = {"time": earlier["time"]}
    for c in parts:
        ds.update(c.outputs(system, t, ds))
    summary = {}
    for c in parts:
        summary.update(c.summary(ds))
    summary["modes"] = float(model.omega.size)
    del ds["time"]
    return ds, summary


def link_map(model: ModalModel) -> np.ndarray:
    """(n_links, 6, n_ode2): the relative displacement (p1 - p0, phi1 - phi0) of every link's two
    marker points in the ODE2 coordinates (small rotations: p = x + theta x r)."""
    geo = model.span.geometry
    n_ode2 = model.M.shape[0]
    out = np.zeros((geo.pairs.shape[0], 6, n_ode2))

    def skew(r):      # theta x r = -[r]x theta
        return np.array([[0.0, r[2], -r[1]], [-r[2], 0.0, r[0]], [r[1], -r[0], 0.0]])

    for n, ((i0, i1), (a0, a1)) in enumerate(zip(geo.pairs, geo.link_offsets)):
        for j, r, sign in ((model.index[i0], np.array([a0, 0.0, 0.0]), -1.0), (model.index[i1], np.array([a1, 0.0, 0.0]), 1.0)):
            out[n, :3, j:j + 3] += sign * np.eye(3)
            out[n, :3, j + 3:j + 6] += sign * skew(r)
            out[n, 3:, j + 3:j + 6] += sign * np.eye(3)
    return out


def _link_outputs(model: ModalModel, sol: dict, u: np.ndarray, v: np.ndarray) -> None:
    """Each link's ForceLocal / TorqueLocal history: K (p1 - p0) + beta K (p1' - p0') (the
    spring-damper on its first body's frame, small rotations), all links by one linear map."""
    from bridgetrain.models.span import link_stiffnesses, span_damping
    span = model.span
    if model.links_map is None:
        k = link_stiffnesses(span.params, span.geometry)              # (n_links, 6)
        model.links_map = (link_map(model) * k[:, :, None]).reshape(-1, model.M.shape[0])
    beta = span_damping(span.params)[1]
    forces = ((u + beta * v) @ model.links_map.T).reshape(u.shape[0], -1, 6)
    for n, obj in enumerate(span.handles.links):
        sol["objects"][int(obj)] = {"ForceLocal": forces[:, n, :3], "TorqueLocal": forces[:, n, 3:]}


def _bearing_outputs(model: ModalModel, sol: dict, u, v, a, f) -> None:
    """The bearings' outputs: rigid axes from C^T lambda = M a + D v + K u - f (least squares
    over the constraint rows: exact when the residual is a constraint force), elastic axes from
    their springs."""
    PM, PD, PK, P = model.reaction_maps
    lam = a @ PM.T + v @ PD.T + u @ PK.T - f @ P.T
    forces = {b: np.zeros((u.shape[0], 3)) for b in range(len(model.bearings.handles))}
    for col, (b, axis) in enumerate(model.c_owner):
        forces[b][:, axis] = lam[:, col]                  # on the span
    for b, bh in enumerate(model.bearings.handles):
        br = bh.bearing
        i = model.index[br.point]
        r = np.array([0.0, br.y, br.z])
        disp = u[:, i:i + 3] + np.cross(u[:, i + 3:i + 6], r)
        springs = np.array([kk if (kk is not None and kk > 0) else 0.0 for kk in br.axes])
        for o in bh.objects:
            if o.output == "ForceLocal":          # the joint: its output times sign is the force on the span
                sol["objects"][int(o.index)] = {"ForceLocal": forces[b] / o.sign}
            else:                                 # the elastic axes' spring: force on the span -k disp
                sol["objects"][int(o.index)] = {"Force": (-springs * disp) / o.sign}
