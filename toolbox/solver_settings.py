"""The solver settings of a case: one immutable object (``SolverSettings``, ``Case.solver``) that
decides the time step, the output sampling, the interval of the lagged updates, the
generalized-alpha and discontinuous-iteration settings, the simulated time and gravity. It is
resolved once from the validated configuration; the simulation, the modal run and the
components read it from there, and every results file stores it (``/runs/<name>/solver/``).

The rules, each in one place here:

- time step h [s] (``solver.time_step``; when not given, ``default_time_step``, which the
  configuration's resolution calls to fill the key, so the stored configuration reruns exactly
  and validation checks the step it runs with);
- output step [s] (``output_step``): ``solver.output_step`` when given, for freight trains k h with
  k the most steps within FREIGHT_OUTPUT_STEP (2 ms: >= 500 Hz; 1.5 ms: every step, 1 ms: every 2nd),
  else h (every step); the solver and the modal run take it to the nearest whole number of steps;
- lagged-update interval [s] (``lagged_update_interval`` = LAGGED_UPDATE_INTERVAL, 2 ms): the
  profile law's profile-dependent terms (nonlinear/profile_contact.py) are rewritten at t = 0 and
  then at the first step at least this long after the last rewrite (every 2nd step at h = 1.5 ms
  and 1 ms, every 4th at 0.5 ms); every other per-step load is written every step;
- discontinuous iteration: Exudyn's defaults (at most 5 solutions of a step, 1 N post-Newton
  tolerance), on the modal span under vehicles at most 2 solutions and 1 kN (MODAL_DISCONTINUOUS).

A component's own step counts (the modal span's FAR_INTERVAL and JACOBIAN_INTERVAL, in steps, in
toolbox/components/modal_span.py) are its numerics, not solver settings: they change how fast a
step is computed, not which steps are computed or sampled.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

from bridgetrain.catalogue import series

# the two intervals are named with the settings' declarations (imported by the catalogue without this module)
from bridgetrain.declarations.solver_settings import FREIGHT_OUTPUT_STEP, LAGGED_UPDATE_INTERVAL

# s, the steps the multibody default is chosen from: the largest that the wheel-rail contact
# (1/(8 f_contact)) and the span (1/(100 n0)) allow, at most SMOOTH_FREIGHT_STEP for freight trains
# on a smooth track, SMOOTH_STEP for the sprung mass on a smooth track and EXCITED_STEP where the
# wheels are excited (irregularities, a rail profile) and for the single wheelset (its flange).
# Step study (bench/bench_step.py, each at h and h/2): freight on a smooth track at 1.5 ms within
# 0.6 % (R1 linear and every nonlinear element, 3 braking wagons, 2ES6 + 5 wagons, 10 empty
# wagons: EN deck acceleration, dQ/Q, deflection, M_y); a 2 mm rail step at 1 ms EN +4.7 %, dQ/Q
# +5.0 %, at 0.5 ms +0.9 %, -0.4 %; the wheelset's dQ/Q -2.2 % at 1 ms, -0.9 % at 0.5 ms; the VBI
# sprung mass EN -1.0 % at 1 ms
MULTIBODY_STEPS = (1.5e-3, 1.25e-3, 1.0e-3, 7.5e-4, 5.0e-4, 2.5e-4, 1.0e-4)
SMOOTH_FREIGHT_STEP = 1.5e-3    # s
SMOOTH_STEP = 1.0e-3            # s
EXCITED_STEP = 5.0e-4           # s
MOVING_FORCE_STEP = 1.0e-3      # s, moving forces and HSLM trains on the segment span

# s, the modal span's default step under moving forces and HSLM trains: its integration is exact
# for a load linear between steps, so the step only samples the moving load; but an axle's entry
# and exit are kinks in its modal load that the samples round: HSLM-A2 at 164 km/h on the 15 m
# benchmark, EN deck acceleration -4.2 % at 2 ms, -2.9 % at 0.5 ms against the continuous beam
# (21 segments; -1.9 % at 41 segments and 0.5 ms, the rest the EN filter)
MODAL_STEP = 5.0e-4


# Exudyn's discontinuous iteration re-solves a step while post-Newton errors exceed 1 N (at most
# 5 solutions of a step: its defaults); on the modal span the running gear's sticking friction
# elements (no element slid or changed stop state: counted from their outputs) kept returning
# 100-1000 N between a step's solutions, so most steps took the 5 solutions allowed (3 wagons,
# every nonlinear element: 4.33 per step; 1.22 on the segment span). A 1 kN tolerance (a wheel
# contact changing state within 1 um of gap at 1e9 N/m still re-solves) and at most two
# solutions: 1.00 per step, 13.2 s -> 8.0 s, no summary value changed beyond 0.1 % (EN 0.2621 -> 0.2618)
DISCONTINUOUS = (5, 1.0)           # (solutions of a step, tolerance [N])
MODAL_DISCONTINUOUS = (2, 1.0e3)   # the same on the modal span under vehicles

MODAL_RUN_KINDS = ("moving-forces", "hslm")   # train kinds the modal span solves without Exudyn (modal_run.py)


def default_time_step(cfg: dict, spec=None) -> float:
    """The default integration step [s]: moving forces MOVING_FORCE_STEP (1 ms) on the segment
    span, on the modal span MODAL_STEP (0.5 ms: its exact integration only samples the moving
    load), both within 1/(100 n0); vehicles with bodies (``spec``, their VehicleSpec) the
    largest of MULTIBODY_STEPS within 1/(8 f_contact), 1/(100 n0) (n0 the span's first vertical
    frequency [Hz]) and the cap of its excitation: on a smooth track (no irregularity, no rail
    profile) SMOOTH_FREIGHT_STEP for freight trains, SMOOTH_STEP for the sprung mass;
    EXCITED_STEP on an excited track and for the single wheelset. ``cfg``: the configuration
    being resolved (every key but the time step filled)."""
    from bridgetrain.models.span import SpanParameters
    h_span = 1.0 / (100.0 * SpanParameters.from_config(cfg["bridge"]).vertical_frequency(1))
    if spec is None:     # moving forces: on the segment span too within 1/(100 n0) (short or continuous spans)
        return min(MODAL_STEP if cfg["bridge"]["model"] == "modal" else MOVING_FORCE_STEP, h_span)
    from bridgetrain.models.train_builder import contact_step_limit
    track = cfg["track"]
    smooth = track["irregularity"] == "none" and track["profile_x"] is None
    kind = cfg["train"]["kind"]
    cap = EXCITED_STEP if not smooth or kind == "wheelset" else \
        SMOOTH_FREIGHT_STEP if kind == "freight" else SMOOTH_STEP
    limit = min(h_span, contact_step_limit(spec)[0], cap)
    return next((h for h in MULTIBODY_STEPS if h <= limit * (1.0 + 1e-9)), limit)


def output_step(cfg: dict) -> float:
    """The output sampling interval [s] of a resolved configuration: solver.output_step when
    given (> 0), for freight trains k h with k the most steps within FREIGHT_OUTPUT_STEP, else
    the time step h (every step)."""
    s = cfg["solver"]
    h = s["time_step"]
    if s["output_step"] > 0:
        return float(s["output_step"])
    if cfg["train"]["kind"] == "freight":
        return h * max(1, int(FREIGHT_OUTPUT_STEP / h + 1e-9))
    return float(h)


@dataclass(frozen=True)
class SolverSettings:
    """What the solver runs with (module docstring): time step [s], output step [s] (taken to
    ``output_every`` whole steps), lagged-update interval [s], generalized-alpha spectral radius at
    infinite frequency [-], the discontinuous iteration's most solutions of a step [-] and its
    post-Newton tolerance [N], simulated time [s] and gravitational acceleration [m s-2]."""

    time_step: float
    output_step: float
    lagged_update_interval: float
    spectral_radius: float
    discontinuous_iterations: int
    discontinuous_tolerance: float
    end_time: float
    gravity: float

    @classmethod
    def from_config(cls, cfg: dict, end_time: float) -> SolverSettings:
        """The settings of a resolved, validated configuration whose run lasts ``end_time`` [s]
        (Case.end_time: solver.end_time, or the crossing plus solver.after_time)."""
        s = cfg["solver"]
        modal_vehicles = cfg["bridge"]["model"] == "modal" and cfg["train"]["kind"] not in MODAL_RUN_KINDS
        iterations, tolerance = MODAL_DISCONTINUOUS if modal_vehicles else DISCONTINUOUS
        return cls(time_step=float(s["time_step"]), output_step=output_step(cfg),
                   lagged_update_interval=LAGGED_UPDATE_INTERVAL, spectral_radius=float(s["spectral_radius"]),
                   discontinuous_iterations=int(iterations), discontinuous_tolerance=float(tolerance),
                   end_time=float(end_time), gravity=float(s["gravity"]))

    @property
    def output_every(self) -> int:
        """Steps between two outputs: the whole number nearest output_step / time_step (>= 1)."""
        return max(1, int(round(self.output_step / self.time_step)))

    def lagged_update_due(self, t: float, last: float) -> bool:
        """Whether the lagged updates are due at end-of-step time t [s], the last at ``last`` [s]
        (t = 0: always)."""
        return t - last >= self.lagged_update_interval - 1e-9 or t == 0.0

    def datasets(self) -> dict:
        """{path: Series} of every setting under ``solver/`` (units from the output catalogue)."""
        return {f"solver/{f.name}": series(f"solver/{f.name}", getattr(self, f.name)) for f in fields(self)}
