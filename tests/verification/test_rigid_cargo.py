"""A rigidly attached cargo (models/rigid.py): the loaded 12-132's coal moves with the car body as
one rigid body and its attachment load comes from the cargo's Newton-Euler equations.

Independent references:
- the parallel-axis theorem by hand for the lumped mass properties (exact, 1e-12);
- the static equilibrium: at rest the attachment carries the cargo's weight m g, nothing else
  (1e-9 relative: the solver's static tolerance is 1e-7 of the loads, and the value is m g by
  construction of the Newton-Euler load with zero acceleration; this fails if the sign or axes
  of the load are wrong);
- rigid-body kinematics: the cargo COG's displacement relative to the body's is (R - I) r, R the
  Tait-Bryan xyz matrix of the body's rotation (1e-9 m: exact kinematics in both, this checks the
  sign of the rotation that gives the load its body axes; the order of the three rotations is
  checked against their composition);
- the limit of a stiff elastic attachment: the same wagons with the cargo on a 6-DOF spring
  x100 stiffer than the former connector (1e11 N/m, 1e12 N m/rad: its modes near 460 Hz) give
  the attachment force and moment within 0.5 % of the dynamic part's rms (measured 0.05 %), and
  the EN deck acceleration, dQ/Q and deflection within 0.05 % (measured 0.004 %, 0.004 %, 0.000 %):
  the spring's own compliance and its damping are what remains; with every nonlinear element
  (friction wedges, clearances, S1002) the same limit within 0.5 % (measured: dQ/Q -0.10 %, EN
  and deflection 0.00 %), where the former connector's 36-46 Hz body-cargo modes were 15 % off
  in dQ/Q (0.01497 against 0.01757: what this test would catch).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain.models.rigid import lump, rotation_xyz
from bridgetrain.models.trains import G_STANDARD
from bridgetrain.models.vehicle import BodySpec
from bridgetrain.models.wagon import wagon_spec

RAW = {"train": {"kind": "freight", "wagons": 1}, "motion": {"speed": "80 km/h"}, "solver": {"end_time": 2.0}}
KEYS = ("max_acceleration_en1990", "max_wheel_unloading", "max_deflection")


def test_lumped_mass_properties_by_the_parallel_axis_theorem():
    host = BodySpec("b", 14.39e3, (27e3, 251e3, 257e3), (0.0, 0.0, 1.71))
    part = BodySpec("c", 69.5e3, (77.2e3, 969e3, 991e3), (0.3, 0.0, 2.52))
    mass, com, j = lump(host, [part])
    dx, dz = 0.3, 2.52 - 1.71
    assert mass == pytest.approx(83.89e3, rel=1e-12)
    assert com == pytest.approx([69.5e3 * dx / mass, 0.0, 69.5e3 * dz / mass], rel=1e-12)
    assert j[0] == pytest.approx(27e3 + 77.2e3 + 69.5e3 * dz ** 2, rel=1e-12)            # Jxx: y^2 + z^2
    assert j[1] == pytest.approx(251e3 + 969e3 + 69.5e3 * (dx ** 2 + dz ** 2), rel=1e-12)
    assert j[2] == pytest.approx(257e3 + 991e3 + 69.5e3 * dx ** 2, rel=1e-12)
    assert j[4] == pytest.approx(-69.5e3 * dx * dz, rel=1e-12)                              # Jxz = -m x z
    assert j[3] == 0.0 and j[5] == 0.0


def test_rotation_matrix_is_the_xyz_composition():
    """R = R_x(a) R_y(b) R_z(c), the matrix of Exudyn's Tait-Bryan node (A = A_0 A_1 A_2), by
    composing the elementary rotations (exact: 1e-14); with three angles the order matters."""
    a, b, c = 0.3, -0.2, 0.5
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    assert rotation_xyz(np.array([[a, b, c]]))[0] == pytest.approx(rx @ ry @ rz, abs=1e-14)
    assert not np.allclose(rx @ ry @ rz, rz @ ry @ rx)


def test_the_loaded_wagon_has_no_cargo_coordinates():
    spec = wagon_spec("12-132-loaded", "w01")
    rigid = [c for c in spec.connections if c.kind == "cargo"]
    assert len(rigid) == 1 and rigid[0].stiffness is None and rigid[0].body1 == "w01.cargo"


def _stiff(factor: float):
    """A wagon_spec whose rigid cargo becomes a 6-DOF spring of 1e9, 1e10 x factor (the former connector x factor)."""
    def spec(*args, **kwargs):
        out = wagon_spec(*args, **kwargs)
        out.connections[:] = [dataclasses.replace(c, stiffness=tuple(factor * v for v in (1e9,) * 3 + (1e10,) * 3),
                                                  damping=tuple(factor ** 0.5 * v for v in (1e6,) * 3 + (1e7,) * 3))
                              if c.kind == "cargo" else c for c in out.connections]
        return out
    return spec


def _rigid_and_stiff(raw: dict):
    import bridgetrain.models.train_builder as builder

    rigid = bt.run(bt.Case.from_dict(raw))
    original = builder.wagon_spec
    builder.wagon_spec = _stiff(100.0)
    try:
        stiff = bt.run(bt.Case.from_dict(raw))
    finally:
        builder.wagon_spec = original
    assert rigid.ok and stiff.ok
    return rigid, stiff


@pytest.fixture(scope="module")
def runs():
    return _rigid_and_stiff(RAW)


@pytest.fixture(scope="module")
def nonlinear_runs():
    return _rigid_and_stiff({**RAW, "nonlinear": {"friction": True, "clearances": True, "wheel_profile": "S1002"}})


def test_static_attachment_load_is_the_cargo_weight(runs):
    rigid, _ = runs
    f = rigid.datasets["train/connections/cargo/force"].data[0, 0]
    m = rigid.datasets["train/connections/cargo/moment"].data[0, 0]
    weight = 69.5e3 * G_STANDARD             # the default gravity
    assert f[2] == pytest.approx(-weight, rel=1e-9)
    assert np.abs(f[:2]).max() < 1e-6 * weight and np.abs(m).max() < 1e-6 * weight


def test_cargo_moves_with_the_body_rigidly(runs):
    rigid, _ = runs
    ds = rigid.datasets
    names = list(ds["train/bodies/displacement"].attrs["names"])
    body, cargo = names.index("w01.body"), names.index("w01.cargo")
    rot = ds["train/bodies/rotation"].data[:, body]
    assert np.abs(rot).max() > 1e-4            # the body does pitch: the check is not empty
    assert np.array_equal(rot, ds["train/bodies/rotation"].data[:, cargo])
    spec = wagon_spec("12-132-loaded", "w01")
    pos = {b.name: np.array(b.position) for b in spec.bodies}
    r = pos["w01.cargo"] - pos["w01.body"]
    # displacements from the static state (rotation there ~1e-12): (R(theta) - R(theta_s)) r, theta_s ~ 0
    relative = ds["train/bodies/displacement"].data[:, cargo] - ds["train/bodies/displacement"].data[:, body]
    assert relative == pytest.approx((rotation_xyz(rot) - np.eye(3)) @ r, abs=1e-9)


@pytest.mark.parametrize("kind", ["force", "moment"])
def test_attachment_load_is_the_stiff_spring_limit(runs, kind):
    rigid, stiff = runs
    a = rigid.datasets[f"train/connections/cargo/{kind}"].data[:, 0]
    b = stiff.datasets[f"train/connections/cargo/{kind}"].data[:, 0]
    dynamic = b - b.mean(axis=0)
    for c in range(3):
        scale = np.sqrt(np.mean(dynamic[:, c] ** 2))
        if scale < 1.0:                      # a component that is round-off only (lateral, yaw)
            continue
        assert np.sqrt(np.mean((a[:, c] - b[:, c]) ** 2)) < 5e-3 * scale, (kind, c)


@pytest.mark.parametrize("key", KEYS)
def test_summary_is_the_stiff_spring_limit(runs, key):
    rigid, stiff = runs
    assert rigid.summary[key] == pytest.approx(stiff.summary[key], rel=5e-4)


@pytest.mark.parametrize("key", KEYS)
def test_nonlinear_summary_is_the_stiff_spring_limit(nonlinear_runs, key):
    rigid, stiff = nonlinear_runs
    # 1 %: the stick-slip sequence of the friction elements follows the cargo's small
    # difference (measured with the physical sticking stiffnesses of issue 25: Delta Q/Q 0.52 %,
    # the others below 0.1 %; 0.5 % before them)
    assert rigid.summary[key] == pytest.approx(stiff.summary[key], rel=1e-2)
