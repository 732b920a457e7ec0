"""The solver settings (toolbox/solver_settings.py, Case.solver): the rules of the time step,
the output step, the lagged-update interval and the discontinuous iteration, checked against
values written out by hand from the rules' documented constants (and n0 of a simply supported
Euler-Bernoulli beam for the span cap); bad values are still refused by validation with the
messages (and the command line's exit 2) they had before the settings object."""
from __future__ import annotations

import dataclasses
import math

import pytest

import bridgetrain as bt
from bridgetrain.cli import main
from bridgetrain.config import to_toml
from bridgetrain.errors import ConfigError
from bridgetrain.solver_settings import SolverSettings

FREIGHT = {"train": {"kind": "freight", "wagons": 1}}


def _solver(raw: dict) -> SolverSettings:
    return bt.Case.from_dict(raw).solver


@pytest.mark.parametrize("raw,h", [
    ({}, 5e-4),                                                     # moving forces on the modal span: 0.5 ms
    ({"bridge": {"model": "segments"}}, 1e-3),                       # on the segment span: 1 ms
    (FREIGHT, 1.5e-3),                                               # freight on a smooth track
    ({**FREIGHT, "track": {"irregularity": "FRA-4"}}, 5e-4),         # excited track
    ({"train": {"kind": "sprung-mass"}}, 1e-3),
    ({"train": {"kind": "wheelset"}}, 5e-4),
])
def test_default_time_step(raw, h):
    assert _solver(raw).time_step == h


def test_default_time_step_within_a_hundredth_of_the_first_period():
    """An 8 m span of the default section: n0 = pi / (2 L^2) sqrt(EI / m) ~ 70 Hz, so moving
    forces on the segment span run at 1/(100 n0) < 1 ms, and a freight train at the largest
    multibody step below it (0.1 ms)."""
    case = bt.Case.from_dict({"bridge": {"length": 8.0, "model": "segments"}})
    b = case.config["bridge"]
    n0 = math.pi / (2 * b["length"] ** 2) * math.sqrt(b["EI_vertical"] / (b["mass_per_length"] * b["mass_factor"]))
    assert case.solver.time_step == pytest.approx(1.0 / (100.0 * n0), rel=1e-9)
    assert _solver({"bridge": {"length": 8.0}, **FREIGHT}).time_step == 1e-4


@pytest.mark.parametrize("raw,out,every", [
    (FREIGHT, 1.5e-3, 1),                                            # freight: k h within 2 ms
    ({**FREIGHT, "solver": {"time_step": 1e-3}}, 2e-3, 2),
    ({**FREIGHT, "solver": {"time_step": 7.5e-4}}, 1.5e-3, 2),
    ({**FREIGHT, "solver": {"time_step": 5e-4}}, 2e-3, 4),
    ({**FREIGHT, "solver": {"time_step": 1e-3, "output_step": 5e-3}}, 5e-3, 5),   # given
    ({"train": {"kind": "sprung-mass"}}, 1e-3, 1),                   # other vehicles: every step
    ({"bridge": {"model": "segments"}}, 1e-3, 1),                    # moving forces: every step
    ({"solver": {"output_step": 2e-3}}, 2e-3, 4),                    # the modal run at 0.5 ms, given 2 ms
])
def test_output_step(raw, out, every):
    s = _solver(raw)
    assert s.output_step == pytest.approx(out, rel=1e-12)
    assert s.output_every == every


def test_lagged_updates_at_least_the_interval_apart():
    s = _solver(FREIGHT)     # 1.5 ms: t = 0, then every 2nd step (3 ms apart), never closer than 2 ms
    assert s.lagged_update_interval == 2e-3
    due, last = [], -1.0
    for k in range(9):
        t = k * s.time_step
        if s.lagged_update_due(t, last):
            due.append(k)
            last = t
    assert due == [0, 2, 4, 6, 8]


def test_discontinuous_iteration_and_the_rest():
    segments = _solver({**FREIGHT, "solver": {"end_time": 1.25, "spectral_radius": 0.8}})
    assert (segments.discontinuous_iterations, segments.discontinuous_tolerance) == (5, 1.0)    # Exudyn's defaults
    assert (segments.end_time, segments.spectral_radius, segments.gravity) == (1.25, 0.8, 9.80665)
    modal = _solver({**FREIGHT, "bridge": {"model": "modal"}, "nonlinear": {"bearing_friction": 0.0}})
    assert (modal.discontinuous_iterations, modal.discontinuous_tolerance) == (2, 1.0e3)
    case = bt.Case.from_dict(FREIGHT)
    assert case.solver.end_time == case.end_time() > 0        # automatic: the crossing plus after_time


def test_resolved_once_and_immutable():
    case = bt.Case.from_dict(FREIGHT)
    assert case.solver is case.solver
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.solver.time_step = 1e-3  # type: ignore[misc]
    out = case.solver.datasets()
    assert {p: s.units for p, s in out.items()}["solver/discontinuous_tolerance"] == "N"
    assert out["solver/time_step"].data == 1.5e-3 and out["solver/time_step"].units == "s"


@pytest.mark.parametrize("raw,message", [
    ({"solver": {"output_step": 1e-4}}, "solver.output_step = 0.0001: 0 (every step) or >= solver.time_step = 0.0005 s"),
    ({**FREIGHT, "solver": {"output_step": 1e-3}},
     "solver.output_step = 0.001: 0 (every step) or >= solver.time_step = 0.0015 s"),
    ({"solver": {"time_step": 0.004}},
     "solver.time_step = 0.004: at most 0.0025 s = 1/(100 n0) to resolve the first vertical mode (n0 = 4 Hz)"),
    ({"solver": {"output_step": -1.0}}, "solver.output_step = -1.0: a number [s], >= 0 and <= 10"),
    ({"solver": {"end_time": 3600.0, "time_step": 1e-6}},
     "solver.time_step = 1e-06: a step that gives at most 1e+08 steps over the run (solver.end_time or the crossing: "
     "3600 s; here 3.6e+09 steps)"),
])
def test_bad_values_refused_as_before(raw, message, capsys, tmp_path):
    with pytest.raises(ConfigError) as err:
        bt.Case.from_dict(raw)
    assert str(err.value) == message
    path = tmp_path / "case.toml"
    path.write_text(to_toml(raw))
    assert main(["check", str(path)]) == 2
    assert capsys.readouterr().err.strip() == f"bridgetrain: error: {message}"
