"""The component interface: every physical part of a run (span, bearings, vehicles, contact
laws, nonlinear element families, drives) is a ``Component``; the simulation
(toolbox/simulation.py) is a loop over them, phase by phase, in the order given.

Phases (each optional):
    build(system, ctx)          add items to the system (before assembly)
    add_sensors(system)         in-memory sensors for the outputs
    after_assemble(system)      first per-step state (e.g. rail markers at their places)
    after_static(system)        after the dead-load static solution: switch friction on,
                                release static supports, record static values
    after_rest(system)          after one step at rest (dead-load reactions of the dynamic solver)
    start(system)               initial velocities before the dynamic run
    update(system, step)        once per time step (``Step``), before the solver's step
    correct(system) -> error    after every Newton solve of a step: parameters that depend on
                                the solved state (friction limits) rewritten from it; the
                                change of force it made [N] (> the solver's discontinuous
                                tolerance: the step is solved again)
    end_step(system, step)      after every component's update (e.g. flush the span loads)
    outputs(system, t)          its datasets {path: Series} at the output times t [s]
    summary(ds)                 its per-run metrics {name: value} (declared in the catalogue)
Laws (models/, nonlinear/) compute numbers; only toolbox/system.py writes into Exudyn.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from bridgetrain.case import Case


@dataclass
class Step:
    """What one time step's updates share: end-of-step time t [s], whether the lagged (slow)
    updates are due (SolverSettings.lagged_update_due: at least its lagged_update_interval, 2 ms,
    after the last), the step size dt [s] (the state the updates read is the one at t - dt:
    Exudyn calls the pre-step function with the end time, before the step), and the train
    kinematics once computed (predicted x of every train body [m] at t, their current
    x-velocities [m/s], the train speed [m/s])."""

    t: float
    slow_due: bool = True
    dt: float = 0.0
    x_bodies: np.ndarray | None = None
    v_bodies: np.ndarray | None = None
    speed: float = 0.0


@dataclass
class Context:
    """What components built earlier offer to those built after them (span handles and
    geometry, the span-load accumulator, the train's bodies...), keyed by name."""

    case: Case
    parts: dict = field(default_factory=dict)

    def __getitem__(self, name):
        return self.parts[name]

    def get(self, name, default=None):
        """The part ``name``, or ``default`` if no component offered it."""
        return self.parts.get(name, default)


class Component:
    """Base class with every phase a no-op; see the module docstring."""

    name = "component"
    updates_before_static = False   # True: update() also runs once at t = 0 before the static solution
    update_priority: float = 0      # update() order: by priority, then by position in the list

    def build(self, system, ctx: Context) -> None:
        """Add the component's items to the system (before assembly); offer parts in ``ctx``."""

    def add_sensors(self, system) -> None:
        """Ask for the in-memory sensors its outputs need."""

    def after_assemble(self, system) -> None:
        """Set the first per-step state (e.g. rail markers at their places)."""

    def after_static(self, system) -> None:
        """After the dead-load static solution: switch friction on, release static supports, record values."""

    def after_rest(self, system) -> None:
        """After one step at rest (the dead-load reactions of the dynamic solver)."""

    def start(self, system) -> None:
        """Set initial velocities before the dynamic run."""

    def update(self, system, step: Step) -> None:
        """Once per time step, before the solver's step (``step``: Step)."""

    def end_step(self, system, step: Step) -> None:
        """After every component's update of the step (e.g. flush the span loads)."""

    def correct(self, system) -> float:
        """After every Newton solve of a step: rewrite state-dependent parameters; the change of force [N]."""
        return 0.0

    def outputs(self, system, t: np.ndarray, earlier: dict) -> dict:
        """Its datasets {path: Series} at the output times t [s] (``earlier``: those of the components before it)."""
        return {}

    def summary(self, ds: dict) -> dict:
        """Its per-run metrics {name: value} from the run's datasets ``ds`` (declared in the catalogue)."""
        return {}


def held(times, values, t: np.ndarray) -> np.ndarray:
    """The value in force at each output time t [s] of a per-step load written at ``times``
    (ascending) with ``values`` (one row each): the last one written at or before t."""
    th = np.asarray(times, dtype=float)
    k = np.clip(np.searchsorted(th, t + 1e-12, side="right") - 1, 0, th.size - 1)
    return np.asarray(values)[k]
