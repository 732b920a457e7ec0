"""One run: the case's components (toolbox/components/), put into a system (toolbox/system.py),
solved, and a Result with every output measured from the dead-load equilibrium.

Sequence, phase by phase over the components in order (toolbox/components/base.py):
build -> sensors -> assemble -> after_assemble -> one update at t = 0 of the components that
need it before the statics (rail markers placed, laws evaluated) -> dead-load static solution
(the initial state) -> after_static (friction on, static supports released, static values) ->
one step at rest (dead-load reactions) -> start (initial velocities, first loads) -> the
dynamic run with one update per step and a correction after each Newton solve (generalized-alpha; the time Exudyn passes to the
pre-step function is the end of the step, so per-step loads are consistent with the implicit
step) -> outputs -> summary.
"""
from __future__ import annotations

import time as _time

from bridgetrain.case import Case
from bridgetrain.catalogue import series
from bridgetrain.components import components_for
from bridgetrain.components.base import Component, Context, Step
from bridgetrain.errors import SolverError
from bridgetrain.result import Result
from bridgetrain.solver_settings import MODAL_RUN_KINDS
from bridgetrain.system import System


class Simulation:
    """The components of one case in one system, and the per-step loop over them."""

    def __init__(self, case: Case, progress=None):
        self.case, self.progress = case, progress
        self.settings = case.solver     # time step, output step, lagged-update interval, ... (solver_settings.py)
        self.system = System()
        self.ctx = Context(case)
        self.components = components_for(case)
        order = sorted(range(len(self.components)), key=lambda k: (self.components[k].update_priority, k))
        self.updating = [self.components[k] for k in order if type(self.components[k]).update is not Component.update]
        self.updating_before_static = [c for c in self.updating if c.updates_before_static]
        self.ending = [c for c in self.components if type(c).end_step is not Component.end_step]
        self.correcting = [c for c in self.components if type(c).correct is not Component.correct]
        self.last_slow = -1.0
        self.dt = 0.0       # s, the step of the dynamic solves (0 before them: the statics)

    def each(self, phase: str, *args) -> None:
        """Call phase ``phase`` of every component, in order."""
        for component in self.components:
            getattr(component, phase)(self.system, *args)

    def step(self, t: float, before_static: bool = False) -> None:
        """One step's updates: every component (those flagged ``updates_before_static`` only,
        before the statics), then their end-of-step work, then the system's index lists; the lagged
        updates are due as the case's solver settings say (SolverSettings.lagged_update_due)."""
        slow = self.settings.lagged_update_due(t, self.last_slow)
        if slow:
            self.last_slow = t
        step = Step(t, slow, 0.0 if before_static else self.dt)
        for component in (self.updating_before_static if before_static else self.updating):
            component.update(self.system, step)
        for component in self.ending:
            component.end_step(self.system, step)
        self.system.finish_step()

    def correct(self) -> float:
        """After a Newton solve: every component's correction; the largest change of force [N]."""
        return max((component.correct(self.system) for component in self.correcting), default=0.0)

    def pre_step(self, t: float) -> None:
        """Exudyn's pre-step call at end-of-step time t [s]: the step's updates, then the progress."""
        self.step(t)
        if self.progress is not None:
            self.progress(t)

    def assemble(self) -> None:
        """Build every component, add its sensors, assemble the system (the phases before the
        static solution; tests that inspect the built model stop here)."""
        for component in self.components:
            component.build(self.system, self.ctx)
        self.each("add_sensors")
        self.system.assemble()
        self.each("after_assemble")

    def run(self, result: Result) -> None:
        """Assemble, solve the statics, one step at rest and the crossing, then put every component's
        outputs and summary metrics into ``result``."""
        system, s = self.system, self.settings
        self.assemble()
        self.step(0.0, before_static=True)
        system.solve_static()            # dead load of span and train; becomes the initial state
        self.each("after_static")
        self.dt = s.time_step
        system.solve_dynamic(s.time_step, s.time_step, s.spectral_radius)   # one step at rest
        self.each("after_rest")
        self.each("start")
        system.set_pre_step(self.pre_step)
        if self.correcting:
            system.set_post_newton(self.correct)
        end_time = s.end_time
        solve_start = _time.perf_counter()
        try:
            system.solve_dynamic(end_time, s.time_step, s.spectral_radius, s.output_step,
                                 s.discontinuous_iterations, s.discontinuous_tolerance)
        finally:
            result.solver_stats = {**system.solver_statistics(), "solve_time": _time.perf_counter() - solve_start}
        result.time_reached = end_time
        t = self.ctx["span"].output_times(system)
        ds = result.datasets
        ds["time"] = series("time", t)
        for component in self.components:
            ds.update(component.outputs(system, t, ds))
        summary = {}
        for component in self.components:
            summary.update(component.summary(ds))
        result.summary = summary


def run(case: Case, name: str = "run", progress=None) -> Result:
    """Simulate one crossing of ``case``; never raises for a solver failure.

    A failed run returns a Result with status "failed", the message and the time reached.
    ``progress``, if given, is called with the simulated time [s] once per step. The case's
    input files are read from its data (bridgetrain.inputs), and the Result carries them (the
    results file stores them).
    """
    from bridgetrain.inputs import using_case
    with using_case(case):
        result = _run(case, name, progress)
    result.inputs = dict(case.inputs)
    result.solver_settings = case.solver.datasets()
    return result


def _run(case: Case, name: str, progress) -> Result:
    start = _time.perf_counter()
    result = Result(name=name, config_toml=case.toml, speed=case.speed)
    from bridgetrain.tbi_run import CROSSING_CASES
    crossing_tbi = case.config["tbi"]["load_case"] in CROSSING_CASES
    if case.config["tbi"]["load_case"] and not crossing_tbi:
        from bridgetrain.tbi_run import run_tbi
        run_tbi(case, result)
        result.wall_time = _time.perf_counter() - start
        return result
    if case.config["bridge"]["model"] == "modal" and case.config["train"]["kind"] in MODAL_RUN_KINDS:
        from bridgetrain.modal_run import run_modal
        run_modal(case, result)
        result.wall_time = _time.perf_counter() - start
        return result
    simulation = Simulation(case, progress)
    try:
        simulation.run(result)
    except SolverError as exc:
        result.status, result.message, result.time_reached = "failed", str(exc), exc.time_reached
    finally:
        result.solver_messages = list(simulation.system.messages)
        simulation.system.close()      # the outputs are numpy copies: the system's memory is freed now
    if crossing_tbi and result.ok:
        from bridgetrain.tbi_crossing import run_tbi_crossing
        try:
            run_tbi_crossing(case, result)
        except SolverError as exc:
            result.status, result.message = "failed", f"track-bridge interaction of the crossing: {exc}"
    result.wall_time = _time.perf_counter() - start
    return result

