"""A friction element slides at mu N of the same step's normal force (issue 25), through the
mechanism every load-dependent friction element uses (toolbox/components/friction_limits.py:
the pre-step's extrapolated limit, corrected after each Newton solve from the solved state).

Rig: a block (1 t) free in x and z, pressed on the ground by a vertical spring (its force is
the normal force N) under a vertical load that changes within every step, and pushed along x by
a constant force larger than every mu N, so it slides all the time. Reference (Coulomb): the
friction force is mu N(t) at every step, N(t) the spring's force at that same step.

Tolerance 0.5 % (the issue's): the iteration stops when a limit changes by less than the
solver's discontinuous tolerance (1 N, 3e-4 of the smallest limit here); measured: 0 (the
vertical spring does not feel the friction force, so one correction is the fixed point). The same rig with the
limit written once per step from the state at its start (the lagged update before issue 25)
misses by up to 4.8 % on the ramp and 3.8 % on the oscillation (measured); both are checked to fail
the tolerance, so the test can tell the two apart.
"""
from __future__ import annotations

import numpy as np
import pytest

from bridgetrain.components.friction_limits import StepLimits
from bridgetrain.nonlinear.friction import FrictionSpec, add_friction
from bridgetrain.system import System

MU, MASS, K_NORMAL = 0.3, 1000.0, 1e7
STEP = 5e-3      # s: the normal force changes by up to 2.7 % of itself within a step
END = 1.0


def ramp(t):
    """N(t) [N]: 10 kN rising to 210 kN in 1 s."""
    return 1e4 + 2e5 * t


def oscillation(t):
    """N(t) [N]: 60 kN +- 50 % at 2 Hz (not linear within a step: the extrapolation alone misses)."""
    return 6e4 * (1.0 + 0.5 * np.sin(2 * np.pi * 2.0 * t))


def slide(normal, same_step: bool):
    """(times [s], friction force [N], mu x spring force [N]) of the block sliding under the
    vertical load ``normal(t)``."""
    system = System()
    ground = system.add_ground()
    node, body = system.add_rigid_body([0.0, 0.0, 0.0], MASS, (10.0, 10.0, 10.0, 0.0, 0.0, 0.0))
    system.add_joint(system.add_frame(ground, [0.0, 0.0, 0.0]), system.add_frame(body, [0.0, 0.0, 0.0]),
                     [0, 1, 0, 1, 1, 1])            # free in x and z
    spring = system.add_cartesian_spring(system.add_point(ground, [0.0, 0.0, 0.0]),
                                         system.add_point(body, [0.0, 0.0, 0.0]), (0.0, 0.0, K_NORMAL), (0.0, 0.0, 2e4))
    press = system.add_force(system.add_point(body, [0.0, 0.0, 0.0]))
    push = system.add_force(system.add_point(body, [0.0, 0.0, 0.0]))
    element = add_friction(system, ground, body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0],
                           FrictionSpec(limit=MU * normal(0.0), sticking_stiffness=1e8, sticking_damping=1e5))
    s_friction = system.object_sensor(element.connector, "Force")
    s_spring = system.object_sensor(spring, "Force")

    def limit_now(s):
        return np.array([MU * abs(float(np.asarray(s.output(spring, "Force"))[2]))])

    limits = StepLimits([element], limit_now)
    system.assemble()
    system.set_load(press, [0.0, 0.0, -normal(0.0)])
    system.solve_static()
    limits.start(system)

    def pre_step(t):
        system.set_load(press, [0.0, 0.0, -normal(t)])
        system.set_load(push, [1.5 * MU * normal(END), 0.0, 0.0])
        if same_step:
            limits.predict(system)
        else:       # the lagged update: the limit of the state at the start of the step
            system.set_friction_limit(element, limit_now(system)[0])

    system.set_pre_step(pre_step)
    if same_step:
        system.set_post_newton(lambda: limits.correct(system))
    system.solve_dynamic(END, STEP, 0.6)
    t, f = system.history(s_friction)
    _, n = system.history(s_spring)
    system.close()
    return t, np.abs(f[:, 0]), MU * np.abs(n[:, 2])


@pytest.mark.parametrize("normal", [ramp, oscillation], ids=["ramp", "oscillation"])
def test_sliding_friction_is_mu_n_of_the_same_step(normal):
    t, friction, mu_n = slide(normal, same_step=True)
    sliding = t > 0.05        # after the first sticking stretch (the push starts at t = 0)
    error = np.abs(friction[sliding] / mu_n[sliding] - 1.0)
    assert error.max() <= 5e-3
    _, friction_lagged, mu_n_lagged = slide(normal, same_step=False)
    assert np.abs(friction_lagged[sliding] / mu_n_lagged[sliding] - 1.0).max() > 5e-3
