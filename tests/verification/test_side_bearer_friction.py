"""Side-bearer friction (nonlinear/side_bearer_friction.py), verified like the other friction
rules: a car body resting on one side bearer (vertical spring, weight N = m g, free in x and z)
over a fixed bolster, pushed along x by a slowly rising force F = r t, through the real
components (Vehicles, FrictionElements with the family's element and rule).

Reference (Coulomb): the bearer sticks while F < mu N (the body moves only by the bristle
stretch F / k_stick), then slides with the friction force mu N. Tolerances: 0.5 % on the
sliding force (the limit is exact here: N is constant; what remains is the bristle model's transition); while sticking the body follows
the bristle spring's ramp response, within r/(k w) of F/k (+10 %).
"""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain.components.base import Context, Step
from bridgetrain.components.elements import FrictionElements, GapElements
from bridgetrain.components.span import Bearings, Span
from bridgetrain.components.vehicles import Guidance, Vehicles
from bridgetrain.models.vehicle import BodySpec, ConnectionSpec, VehicleSpec
from bridgetrain.nonlinear.families import ConnectionSite, extra_elements
from bridgetrain.system import System

MU, MASS, G = 0.25, 10e3, 9.81   # any g: set in the case below
K_STICK = 2e7


def rig():
    spec = VehicleSpec()
    spec.bodies += [BodySpec("bolster", 500.0, (50.0, 50.0, 50.0), (0.0, 0.0, 0.5)),
                    BodySpec("body", MASS, (1e4, 1e4, 1e4), (0.0, 0.0, 1.0))]
    spec.fixed["bolster"] = (0, 1, 2, 3, 4, 5)
    spec.fixed["body"] = (1, 3, 4, 5)          # free in x and z
    position = (0.0, 0.762, 0.8)
    spec.connections.append(ConnectionSpec("side_bearer", "sb", "body", "bolster", position,
                                           (1e6, 0, 1e7, 0, 0, 0), (1e3, 0, 5e4, 0, 0, 0)))
    spec.static_support["sb"] = (0,)            # x held for the static solution only, as in the wagon
    site = ConnectionSite("side_bearer", "sb", "body", "bolster", position,
                          {"side_bearer_mu": MU, "side_bearer_sticking_stiffness": K_STICK}, {}, False, True)
    spec.frictions += extra_elements(site)
    return spec


def test_family_adds_the_element_only_with_friction_at_side_bearers():
    site = ConnectionSite("side_bearer", "sb", "body", "bolster", (0, 0, 0), {}, {}, False, True)
    (element,) = extra_elements(site)
    assert element.rule == "side_bearer" and element.source == "sb" and element.axis == (1.0, 0.0, 0.0)
    assert element.params["mu"] == 0.25    # the module's default
    assert extra_elements(ConnectionSite("side_bearer", "sb", "a", "b", (0, 0, 0), {}, {}, True, False)) == []
    assert extra_elements(ConnectionSite("centre_plate", "cp", "a", "b", (0, 0, 0), {}, {}, False, True)) == []


def test_side_bearer_sticks_then_slides_at_mu_n():
    case = bt.Case.from_dict({"solver": {"gravity": G}})
    system, ctx = System(), Context(case)
    vehicles, frictions = Vehicles(case, rig()), FrictionElements()
    parts = [Span(case), Bearings(case), vehicles, GapElements(), frictions, Guidance(case)]
    for part in parts:
        part.build(system, ctx)
    for part in parts:
        part.add_sensors(system)
    body = vehicles.bodies[vehicles.index["body"]]
    push = system.add_force(system.add_point(body, [0.0, 0.0, 0.0]))
    x_sensor = system.node_sensor(vehicles.nodes[vehicles.index["body"]], "Displacement")
    system.assemble()
    for part in parts:
        part.after_assemble(system)
    system.solve_static()
    for part in parts:
        part.after_static(system)
    n = MASS * G
    rate = MU * n / 2.0       # reaches mu N at t = 2 s

    def pre_step(t):
        frictions.update(system, Step(t, slow_due=True))
        system.set_load(push, [rate * t, 0.0, 0.0])

    system.set_pre_step(pre_step)
    system.solve_dynamic(3.0, 1e-3, 0.6, 1e-2)
    t, x = system.history(x_sensor)
    x = x[:, 0] - x[0, 0]
    _, f = system.history(frictions.s_fr[0])
    f = np.abs(f[:, 0])
    push_force = rate * t
    sticking = push_force < 0.95 * MU * n
    sliding = push_force > 1.05 * MU * n
    # sticking: the body on the bristle spring under a ramp, x = (r/k)(t - sin(w t)/w), w = sqrt(k/m):
    # within r/(k w) of the quasi-static stretch F/k
    w = np.sqrt(K_STICK / MASS)
    assert np.abs(x[sticking] - push_force[sticking] / K_STICK).max() <= 1.1 * rate / (K_STICK * w)
    assert f[sliding] == pytest.approx(MU * n, rel=5e-3)
    assert f.max() <= MU * n * 1.005
    # sliding: m a = F - mu N, the body runs away from the bristle range
    assert x[-1] > 10 * MU * n / K_STICK
    # the element's state by its force (issue 12): sticking below the limit, sliding at it
    out = frictions.outputs(system, t, {})
    slip = out["train/connections/side_bearer_friction/slip"].data[:, 0]
    limit = out["train/connections/side_bearer_friction/limit"].data[:, 0]
    # the limit is mu N of the spring's force: its dynamic part while the body slides is < 0.1 %
    assert limit[-1] == pytest.approx(MU * n, rel=1e-3)
    assert not slip[sticking].any() and slip[sliding].all()
