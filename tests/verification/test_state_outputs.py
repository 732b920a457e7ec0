"""Outputs computed from the recorded state (toolbox/state_outputs.py) against Exudyn's own
sensors of the same quantities in the same run.

The rigid-body nodes' displacement, velocity, acceleration, angles, angular velocity and
acceleration, the modal coordinates, and the force and torque of every fixed spring-damper
(span links, suspension, bearings) are served from the recorded q, q_t, q_tt instead of Exudyn
sensors; each gets an Exudyn sensor twin here, and the histories and the static values must
agree. Tolerance 1e-9 of each history's largest value: the formulas are Exudyn's own, so only
round-off differs (products in another order, positions of ~1e2 m differenced to ~1e-4 m:
1e-16 x 1e6 = 1e-10 at worst; measured: nodes exact, forces <= 3e-12). The cases cover the
freight wagon with rigid cargo (its host's angular acceleration), braking with every nonlinear
element (forces rewritten during the run, rail points moving), and the modal span.
"""
from __future__ import annotations

import numpy as np
import pytest

import bridgetrain as bt
import bridgetrain.system as system_layer
from bridgetrain.result import Result
from bridgetrain.simulation import Simulation

_NL = {"friction": True, "clearances": True, "wheel_profile": "S1002"}
CASES = {
    "freight-1": {"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "60 km/h"},
                  "solver": {"end_time": 0.5}},
    "braking-nonlinear": {"train": {"kind": "freight", "wagons": 2}, "motion": {"speed": "60 km/h", "driving": "forces"},
                          "braking": {"enabled": True, "start_position": -20.0}, "nonlinear": _NL,
                          "solver": {"end_time": 0.6}},
    "modal-span": {"bridge": {"model": "modal"}, "train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "80 km/h"},
                   "nonlinear": {**_NL, "bearing_friction": 0.0}, "solver": {"end_time": 0.5}},
}


def run_with_twins(raw: dict, monkeypatch):
    """Run a case with an Exudyn sensor next to every recorded one: (system, [(recorded, twin, label)])."""
    twins = []
    node_sensor, object_sensor = system_layer.System.node_sensor, system_layer.System.object_sensor

    def add_twin(self, handle, exudyn_sensor, label):
        if type(handle) is int and handle < 0:
            twins.append((handle, self.mbs.AddSensor(exudyn_sensor), label))
        return handle

    def node_twin(self, node, variable):
        return add_twin(self, node_sensor(self, node, variable), system_layer.ei.SensorNode(
            nodeNumber=int(node), outputVariableType=system_layer._VAR[variable], storeInternal=True, writeToFile=False),
            f"node {variable}")

    def object_twin(self, obj, variable):
        return add_twin(self, object_sensor(self, obj, variable), system_layer.ei.SensorObject(
            objectNumber=int(obj), outputVariableType=system_layer._VAR[variable], storeInternal=True, writeToFile=False),
            f"spring-damper {variable}")

    monkeypatch.setattr(system_layer.System, "node_sensor", node_twin)
    monkeypatch.setattr(system_layer.System, "object_sensor", object_twin)
    case = bt.Case.from_dict(raw)
    sim = Simulation(case)
    result = Result(name="twins", config_toml=case.toml, speed=case.speed)
    statics = {}
    after_static = sim.each

    def each(phase, *args):     # the static values, where the outputs take them (after the statics)
        after_static(phase, *args)
        if phase == "after_static":
            for handle, twin, _ in twins:
                statics[handle] = (sim.system.sensor_value(handle), sim.system.sensor_value(twin))
    monkeypatch.setattr(sim, "each", each)
    sim.run(result)
    return sim.system, twins, statics


@pytest.mark.parametrize("name", list(CASES))
def test_recorded_outputs_equal_exudyn_sensors(name, monkeypatch):
    system, twins, statics = run_with_twins(CASES[name], monkeypatch)
    kinds = {label for _, _, label in twins}
    assert {"node Displacement", "node Rotation", "spring-damper ForceLocal", "spring-damper TorqueLocal"} <= kinds, kinds
    for handle, twin, label in twins:
        t, recorded = system.history(handle)
        t_exudyn, exudyn = system.history(twin)
        assert np.array_equal(t, t_exudyn), label
        scale = max(float(np.abs(exudyn).max()), 1e-12)
        assert np.abs(recorded - exudyn).max() <= 1e-9 * scale, (label, np.abs(recorded - exudyn).max(), scale)
        static, static_exudyn = statics[handle]
        assert np.allclose(static, static_exudyn, rtol=1e-9, atol=1e-9 * max(float(np.abs(static_exudyn).max()), 1e-12)), label


def test_a_fixed_spring_damper_rewritten_during_the_run_is_refused():
    """A spring-damper built fixed (its force computed from the recorded state) whose matrices
    change while the run records would give a history mixing two connectors: refused."""
    s = system_layer.System()
    ground = s.add_ground()
    _, body = s.add_rigid_body([0.0, 0.0, 1.0], 100.0, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0])
    obj = s.add_spring_damper(s.add_frame(ground, [0.0, 0.0, 1.0]), s.add_frame(body, [0.0, 0.0, 0.0]),
                              np.eye(6) * 1e5, np.eye(6) * 1e2)
    s.object_sensor(obj, "ForceLocal")
    s.assemble()
    s._recorded.start()
    with pytest.raises(RuntimeError, match="fixed spring-damper"):
        s.set_stiffness(obj, np.eye(6) * 2e5)
    with pytest.raises(RuntimeError, match="frame"):
        s.move_point(s._recorded.springs[int(obj)][0], [0.0, 0.0, 0.5], None)
    s.close()


def test_large_rotations_of_a_tumbling_body():
    """A body tumbling on a soft spring-damper (angles up to ~1 rad, where the second-order
    terms of G, dG/dt and the relative angles matter; in the train cases they are ~1e-3 rad):
    recorded node kinematics and spring force and torque against Exudyn's sensors, 1e-9."""
    s = system_layer.System()
    ground = s.add_ground()
    node, body = s.add_rigid_body([0.3, -0.2, 1.0], 50.0, [2.0, 3.0, 4.0, 0.1, 0.0, 0.2])
    k = np.diag([2e3, 3e3, 4e3, 50.0, 80.0, 60.0])
    k[0, 4] = k[4, 0] = 10.0      # a coupled term: K is applied as a full matrix
    obj = s.add_spring_damper(s.add_frame(ground, [0.0, 0.0, 1.2]), s.add_frame(body, [0.1, 0.2, 0.3]), k, 0.02 * k.T)
    s.add_gravity(body, 9.81)
    variables = ("Displacement", "Velocity", "Acceleration", "Rotation", "AngularVelocity", "AngularAcceleration")
    pairs = [(s.node_sensor(node, v), s.mbs.AddSensor(system_layer.ei.SensorNode(
        nodeNumber=node, outputVariableType=system_layer._VAR[v], storeInternal=True, writeToFile=False))) for v in variables]
    pairs += [(s.object_sensor(obj, v), s.mbs.AddSensor(system_layer.ei.SensorObject(
        objectNumber=obj, outputVariableType=system_layer._VAR[v], storeInternal=True, writeToFile=False)))
        for v in ("ForceLocal", "TorqueLocal")]
    assert all(type(h) is int and h < 0 for h, _ in pairs)
    s.assemble()
    v0 = s.initial_velocities()
    v0[3:6] = [3.0, -2.0, 4.0]       # rad/s
    s.set_initial_velocities(v0)
    s.solve_dynamic(0.8, 1e-3, 0.8, 3e-3)
    angles = s.history(pairs[3][1])[1]
    assert np.abs(angles).max() > 0.8
    for handle, twin in pairs:
        t, recorded = s.history(handle)
        t_exudyn, exudyn = s.history(twin)
        assert np.array_equal(t, t_exudyn)
        assert np.abs(recorded - exudyn).max() <= 1e-9 * np.abs(exudyn).max()
    s.close()


def test_moving_many_frames_of_a_fixed_spring_damper_is_refused():
    s = system_layer.System()
    ground = s.add_ground()
    _, body = s.add_rigid_body([0.0, 0.0, 1.0], 100.0, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0])
    free = s.add_frame(body, [0.5, 0.0, 0.0])
    fixed = s.add_frame(body, [0.0, 0.0, 0.0])
    s.add_spring_damper(s.add_frame(ground, [0.0, 0.0, 1.0]), fixed, np.eye(6) * 1e5, np.eye(6) * 1e2)
    s.move_points([free], np.array([[0.4, 0.0, 0.0]]), None)          # not a spring-damper's frame: fine
    with pytest.raises(RuntimeError, match="fixed spring-damper"):
        s.move_points([free, fixed], np.array([[0.4, 0.0, 0.0], [0.1, 0.0, 0.0]]), None)
    s.close()
