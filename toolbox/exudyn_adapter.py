"""Thin adapter around Exudyn: the only module that speaks Exudyn's camelCase solver API.

Solver choices (measured, see bench/ and shared/exudyn-notes.md): generalized-alpha with a
sparse linear solver (Exudyn 1.13's default is dense, ~24x slower at train size), modified
Newton with Jacobian reuse, no solution file (sensors are stored in memory).
"""
from __future__ import annotations

import exudyn as exu
import numpy as np

from bridgetrain.errors import SolverError

OVT = exu.OutputVariableType
VERSION = exu.__version__


def new_system():
    """A fresh (SystemContainer, MainSystem) pair; keep the container alive while mbs is used."""
    sc = exu.SystemContainer()
    return sc, sc.AddSystem()


def _silence(settings) -> None:
    settings.solution.file.write = False
    settings.solution.sensors.active = True  # needed for storeInternal sensors
    settings.solution.restart.write = False
    settings.timeIntegration.verboseMode = 0
    settings.staticSolver.verboseMode = 0
    settings.show.computationTime = False
    settings.show.statistics = False


def static_settings(relative_tolerance: float = 1e-7):
    """Settings for the dead-load static solution (sparse, tight tolerance)."""
    s = exu.SimulationSettings()
    _silence(s)
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.staticSolver.newton.relativeTolerance = relative_tolerance
    s.staticSolver.newton.absoluteTolerance = 1e-6
    return s


def dynamic_settings(end_time: float, time_step: float, spectral_radius: float, output_step: float):
    """Implicit generalized-alpha settings for a fixed-step run."""
    s = exu.SimulationSettings()
    _silence(s)
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ti = s.timeIntegration
    ti.endTime = float(end_time)
    ti.numberOfSteps = max(1, int(round(end_time / time_step)))
    ti.generalizedAlpha.spectralRadius = float(spectral_radius)
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.useModifiedNewton = True
    ti.newton.relativeTolerance = 1e-6  # measured: deck and wheel peaks change < 1e-5 vs 1e-8, 30 % faster
    ti.newton.absoluteTolerance = 1e-2  # N; round-off floor of the span system is ~1e-3 N
    ti.adaptiveStep = False
    ti.discontinuous.useRecommendedStepSize = False
    s.solution.sensors.writePeriod = float(output_step) if output_step > 0 else float(time_step)
    return s


def solve_static(mbs) -> None:
    """Static equilibrium under the current loads, written to the initial values.

    Relative residual 1e-7 first; long trains with many stiff nonlinear elements reach a
    round-off floor near 1e-6 (measured: 10 wagons with every nonlinear element), so a second
    attempt accepts 1e-5 (a residual of ~10 N against MN of dead load)."""
    message = ""
    for tolerance in (1e-7, 1e-5):
        try:
            if mbs.SolveStatic(static_settings(tolerance), updateInitialValues=True):
                return
        except Exception as exc:  # Exudyn raises its own SolverError from C++
            message = f": {exc}"
    raise SolverError(f"static equilibrium under dead load not found{message}", 0.0)


def solve_dynamic(mbs, settings) -> None:
    """Run the dynamic solver; raise SolverError with the time reached if it fails."""
    try:
        ok = mbs.SolveDynamic(settings)
    except Exception as exc:  # Exudyn raises plain exceptions from C++
        raise SolverError(f"dynamic solver failed: {exc}", mbs.systemData.GetTime()) from None
    if not ok:
        raise SolverError("dynamic solver did not converge", mbs.systemData.GetTime())


def solver_statistics(mbs) -> dict:
    """Steps, Newton iterations, Jacobian updates and discontinuous iterations of the last run."""
    solver = mbs.sys.get("dynamicSolver") if hasattr(mbs, "sys") else None
    if solver is None:
        return {}
    it = solver.it
    return {"steps": int(it.currentStepIndex), "newton_iterations": int(it.newtonStepsCount),
            "jacobian_updates": int(it.newtonJacobiCount),
            "discontinuous_iterations": int(it.discontinuousIterationsCount)}


def body_sensor(mbs, body: int, local, variable) -> int:
    """In-memory sensor of a body point's Position/Velocity/Acceleration (global axes)."""
    return mbs.AddSensor(exu.itemInterface.SensorBody(
        bodyNumber=body, localPosition=[float(v) for v in local], outputVariableType=variable,
        storeInternal=True, writeToFile=False))


def node_sensor(mbs, node: int, variable) -> int:
    """In-memory sensor of a node quantity (Displacement, Rotation, Velocity, ...)."""
    return mbs.AddSensor(exu.itemInterface.SensorNode(
        nodeNumber=node, outputVariableType=variable, storeInternal=True, writeToFile=False))


def object_sensor(mbs, obj: int, variable) -> int:
    """In-memory sensor of an object output (e.g. a connector's Force)."""
    return mbs.AddSensor(exu.itemInterface.SensorObject(
        objectNumber=obj, outputVariableType=variable, storeInternal=True, writeToFile=False))


def sensor_history(mbs, sensor: int) -> tuple[np.ndarray, np.ndarray]:
    """(time (n,), values (n, k)) stored by an in-memory sensor."""
    data = np.asarray(mbs.GetSensorStoredData(sensor))
    return data[:, 0], data[:, 1:]


def sensor_value(mbs, sensor: int) -> np.ndarray:
    """Current value of a sensor (e.g. at the static equilibrium)."""
    return np.asarray(mbs.GetSensorValues(sensor), dtype=float)


def linearized_modes(mbs):
    """Undamped modes of the assembled system at its initial configuration.

    Returns (frequencies [Hz], mode shapes (n_ode2, n_modes)) of the system projected into the
    null space of its algebraic constraints (bearings): M_r, K_r from Exudyn's linearisation,
    shapes mapped back to the ODE2 coordinates.
    """
    from scipy.linalg import eigh

    M, K, _D, _C, N = mbs.ComputeLinearizedSystem(
        projectIntoConstraintNullspace=True, returnConstraintJacobian=True,
        returnConstraintNullspace=True)
    w2, v = eigh(np.asarray(K), np.asarray(M))
    order = np.argsort(w2)
    w2, v = w2[order], v[:, order]
    N = np.asarray(N)
    shapes = N.T @ v if N.size else v
    return np.sqrt(np.abs(w2)) / (2 * np.pi), shapes
