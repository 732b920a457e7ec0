"""The continuous welded rail in a crossing (``track.rail_coupling = true``): the span's
longitudinal loads at rail level go into the rail (models/rail_track.py RailTrack), and the rail
passes them to the deck and the embankments through the track's bilinear resistance, so the
fixed bearing carries only the deck's share (EN 1991-2 6.5.4, UIC 774-3).

Coupling (segment span): the rail is quasi-static (massless). Its elastic condensation with the
loaded resistance everywhere, K_c on the deck points' rail-level displacement d = u_x + phi_y z
(z = bridge.rail_height), is in the Exudyn system as one linear stiffness over the segment
nodes (ObjectGenericODE2, K = T^T K_c T, unloaded in the dead-load state), active from the
static solution on (the track is laid on the loaded deck: d is measured from there). Every step the rail's nonlinear
equilibrium is solved for the step's deck state and wheel forces (the actual resistance: loaded
under the train, unloaded elsewhere, elastic-plastic), and the difference to the implicit part,
F(d) + K_c d, is the step's load on the reference points (force x and moment z F about y),
lagged one step like every per-step load: it is a softening (the true track is never stiffer
than K_c), which the lag damps rather than excites.

Intercepted loads: every x-component that components add to the span loads (SpanLoads.add, at
the contact height: drive, brake and creep forces) goes to the rail at its x, on or off the
span; the y and z parts stay on the span. The loaded stretch is the span loads' points of the
step (the axles). Outputs: ``track/rail/force_on_span`` (the rail's force on the deck),
``track/rail/wheel_force`` (the wheels' x-force on the rail, all of it on the modelled
track), ``track/rail/coupled_x`` and ``track/rail/coupled_stress_envelope`` (the rail elements'
smallest and largest additional stress over the run); summary ``max_rail_stress_coupled`` and
``max_rail_force_on_span``.
"""
from __future__ import annotations

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.declarations.components import rail_track as _declared  # noqa: F401 (this module's outputs and metrics)


class RailCoupling:
    """The rail of one segment span (module docstring); owned by the Span component."""

    def __init__(self, case, geometry):
        from bridgetrain.models.rail_track import RailTrack

        cfg = case.config
        self.z = float(cfg["bridge"]["rail_height"])
        self.rail = RailTrack(np.asarray(geometry.x_ref, dtype=float), rail=cfg["track"]["rail_section"],
                              track=cfg["tbi"]["track_resistance"].replace("-", "_"),
                              embankment=float(cfg["tbi"]["embankment_length"]))
        self.k_c = self.rail.condensed_stiffness()
        self.active = False
        self.xs, self.fs, self.points = [], [], []
        self.history = []       # (t, force on span, wheel force)
        n_el = self.rail.x.size - 1
        self.low, self.high = np.zeros(n_el), np.zeros(n_el)

    def build(self, system, handles) -> None:
        n = len(handles.nodes)
        T = np.zeros((n, 6 * n))
        T[np.arange(n), 6 * np.arange(n)] = 1.0           # u_x
        T[np.arange(n), 6 * np.arange(n) + 4] = self.z    # phi_y z: the rail level
        self.T = T
        self.obj = system.add_linear_stiffness(handles.nodes)
        self.nodes = handles.nodes

    def after_static(self, system) -> None:
        """From the dead-load state on: the implicit part, and d measured from here."""
        index = np.array([system.node_index(nd) for nd in self.nodes])
        self.ix, self.iphi = index, index + 4
        q = system.coordinates()
        self.d_static = q[self.ix] + self.z * q[self.iphi]
        nodes_q = np.concatenate([q[i:i + 6] for i in index])       # the object's coordinates, node by node
        system.set_linear_stiffness(self.obj, self.T.T @ self.k_c @ self.T, nodes_q)   # unloaded in this state
        self.active = True

    def collect(self, x, fx) -> None:
        """The x-forces [N] of a SpanLoads.add call at x [m] (all its points: the loaded stretch)."""
        x = np.asarray(x, dtype=float).ravel()
        self.points.append(x)
        fx = np.broadcast_to(np.asarray(fx, dtype=float).ravel(), x.shape)
        keep = fx != 0.0
        if keep.any():
            self.xs.append(x[keep])
            self.fs.append(fx[keep])

    def apply(self, system, loads, t: float) -> None:
        """The step's lagged load on the reference points (module docstring)."""
        xs = np.concatenate(self.xs) if self.xs else np.zeros(0)
        fs = np.concatenate(self.fs) if self.fs else np.zeros(0)
        pts = np.concatenate(self.points) if self.points else np.zeros(0)
        self.xs, self.fs, self.points = [], [], []
        if not self.active:
            return
        q = system.coordinates()
        level = q[self.ix] + self.z * q[self.iphi]
        d = level - self.d_static
        f_rail = self.rail.nodal_forces(xs, fs)
        train = (float(pts.min()), float(pts.max())) if pts.size else None
        on_deck = self.rail.solve(d, f_rail, train=train, commit=True)
        lagged = on_deck + self.k_c @ d       # the implicit -K_c d plus this: on_deck
        n = lagged.size
        forces, moments = np.zeros((n, 3)), np.zeros((n, 3))
        forces[:, 0] = lagged
        moments[:, 1] = self.z * lagged
        loads.add_segment_loads(forces, moments)
        stress = self.rail.rail_stress()
        np.minimum(self.low, stress, out=self.low)
        np.maximum(self.high, stress, out=self.high)
        if not self.history or t > self.history[-1][0]:
            self.history.append((t, float(on_deck.sum()), float(fs.sum())))

    def outputs(self, t: np.ndarray) -> dict:
        from bridgetrain.components.base import held

        if not self.history:
            return {}
        times = [h[0] for h in self.history]
        on_span = held(times, [h[1] for h in self.history], t)
        wheels = held(times, [h[2] for h in self.history], t)
        x = self.rail.x
        return {"track/rail/force_on_span": series("track/rail/force_on_span", on_span),
                "track/rail/wheel_force": series("track/rail/wheel_force", wheels),
                "track/rail/coupled_x": series("track/rail/coupled_x", 0.5 * (x[:-1] + x[1:])),
                "track/rail/coupled_stress_envelope": series("track/rail/coupled_stress_envelope",
                                                             np.column_stack([self.low, self.high]))}

    def summary(self, ds) -> dict:
        """max_rail_stress_coupled [Pa], max_rail_force_on_span [N] (declared above)."""
        on_span = ds["track/rail/force_on_span"].data if "track/rail/force_on_span" in ds else np.zeros(0)
        return {"max_rail_stress_coupled": float(max(np.abs(self.low).max(initial=0.0), np.abs(self.high).max(initial=0.0))),
                "max_rail_force_on_span": float(np.abs(on_span).max()) if on_span.size else np.nan}
