"""The system layer: the only module that imports Exudyn and writes into an Exudyn system.

Components (span, bearings, vehicles, contact laws, nonlinear elements, drives) describe what
they need in the project's own terms (rigid bodies, body points, spring-dampers, joints,
unilateral contacts, scalar coordinate elements, loads) and call the methods of ``System``; laws
compute numbers only. Every method takes and returns SI values and plain indices.

Solver choices (measured, see bench/ and shared/exudyn-notes.md): generalized-alpha with a
sparse linear solver (Exudyn 1.13's default is dense, ~24x slower at train size), modified
Newton with Jacobian reuse, no solution file (sensors are stored in memory).
"""
from __future__ import annotations

import contextlib
import io
import logging
import math
import os
import sys
import tempfile
from dataclasses import dataclass
from typing import Any

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np

from bridgetrain.errors import SolverError
from bridgetrain.state_outputs import RecordedSensors

_OVT = exu.OutputVariableType
VERSION = exu.__version__

# True: the stop of a sliding friction element is an event decided by the force balance
# (System._friction_stops, issue 25); False: Exudyn's own switch, kept as the baseline of
# bench/bench_coulomb_accuracy.py and bench/bench_friction_convergence.py --exudyn-stops
FRICTION_STOPS = True
# the end-of-step force that ends a stop's step as an exact event would, at most this many
# times the friction limit (the excess over the limit is the integrator's, see _friction_stops)
STOP_FORCE_BOUND = 4.0
# a wheel re-targeted to the next segment has the Newton Jacobian renewed within this many
# steps (System.finish_step): the modified Newton otherwise keeps the one that couples the wheel
# to the segment it left. Measured (issue 29, the first 3 s of R1, one core, best of 2): Newton
# iterations per step / Jacobians / solve time, linear: never renewed 2.96 / 1 / 5.98 s, at
# every re-targeting 1.70 / 265 / 7.29 s, within 25 steps 1.81 / 68 / 4.65 s, within 50 steps
# 1.84 / 35 / 4.87 s; every nonlinear element: 4.28 / 1 / 19.3 s, 2.27 / 265 / 19.6 s,
# 2.48 / 68 / 15.8 s, 2.60 / 36 / 14.4 s
RETARGET_JACOBIAN_INTERVAL = 25


class _Variables(dict):
    """Exudyn output variable types by name, looked up once (outputs are read every step)."""

    def __missing__(self, name):
        value = self[name] = getattr(_OVT, name)
        return value


_VAR = _Variables()
log = logging.getLogger("bridgetrain.system")


@contextlib.contextmanager
def _captured_output():
    """Capture what Exudyn prints while solving (its C++ banners and warnings reach stdout
    through Python's print or the C runtime): nothing reaches the user's terminal; the lines are
    kept (yielded list, filled on exit) and logged at DEBUG level."""
    lines: list[str] = []
    python_out = io.StringIO()
    saved_stdout = sys.stdout
    try:
        saved_stdout.flush()
    except (OSError, ValueError):
        pass
    try:
        fd = saved_stdout.fileno()
    except (OSError, ValueError, AttributeError):
        fd = None
    saved_fd = os.dup(fd) if fd is not None else None
    with tempfile.TemporaryFile() as tmp:
        if saved_fd is not None:
            os.dup2(tmp.fileno(), fd)
        sys.stdout = python_out
        try:
            yield lines
        finally:
            sys.stdout = saved_stdout
            if saved_fd is not None:
                os.dup2(saved_fd, fd)
                os.close(saved_fd)
            tmp.seek(0)
            text = tmp.read().decode(errors="replace") + python_out.getvalue()
            lines.extend(line.strip() for line in text.splitlines() if line.strip() and set(line.strip()) != {"*"})
            for line in lines:
                log.debug("exudyn: %s", line)
_POSITION = {None: "localPosition", 0: "localPosition0", 1: "localPosition1"}


@dataclass
class CoordinateElement:
    """Indices of one scalar coordinate element (gap stops and/or dry friction): its relative-
    coordinate marker, its connector and the data node holding the bristle state."""

    marker: int
    connector: int
    data_node: int


@dataclass
class UnilateralContact:
    """Indices of one unilateral contact along an axis: its relative-coordinate marker and the
    contact object (its ``Distance`` output is the gap, < 0 in contact)."""

    marker: int
    contact: int


class _FrictionTable:
    """The dry-friction elements of a system: connector, limit as last written [N or N m],
    sticking stiffness and damping, and (after assembly) the indices of their bristle mode and
    anchor among the data coordinates."""

    def __init__(self):
        self.elements: list[CoordinateElement] = []
        self.connectors: list[int] = []
        self.position: dict[int, int] = {}
        self.limit = np.zeros(0)
        self.stiffness = np.zeros(0)
        self.damping = np.zeros(0)
        self.geometry: list[tuple] = []
        self.loads: list[int] = []
        self.mode_index = self.anchor_index = None
        self.trial: dict[int, dict] = {}                        # stops of this step being decided
        self.decided: set[int] = set()                          # stops of this step decided
        self.trial_time = None

    def add(self, element: CoordinateElement, load: int, limit: float, stiffness: float, damping: float,
            geometry: tuple) -> None:
        """``geometry`` = (body0, body1, local0, local1, axis in body-0 axes, rotation), of the
        element's relative coordinate, for its relative acceleration."""
        self.geometry.append(geometry)
        self.loads.append(load)
        self.position[int(element.connector)] = len(self.elements)
        self.elements.append(element)
        self.connectors.append(int(element.connector))
        self.limit = np.append(self.limit, limit)
        self.stiffness = np.append(self.stiffness, stiffness)
        self.damping = np.append(self.damping, damping)
        self.mode_index = None

    def index(self, system_data) -> None:
        ltg = [system_data.GetNodeLTGData(e.data_node) for e in self.elements]
        self.mode_index = np.array([i[0] for i in ltg], dtype=int)
        self.anchor_index = np.array([i[1] for i in ltg], dtype=int)


def _floats(values) -> list[float]:
    if isinstance(values, np.ndarray):
        return values.astype(float).tolist()
    return [float(v) for v in values]


class System:
    """One Exudyn system (container and main system) behind project-level methods."""

    def __init__(self):
        self._container = exu.SystemContainer()
        self.mbs = self._container.AddSystem()
        self._retargeted = False
        self._jacobian_due = False      # a marker changed body since the last Jacobian renewal
        self._steps_since_jacobian = 0  # steps finished since then (finish_step)
        self._interrupted = False
        self._indices: dict = {}        # cached coordinate indices of contacts and constraints (after assemble)
        self.messages: list[str] = []   # what Exudyn printed while solving (kept, never shown)
        self._recorded = RecordedSensors()   # node and spring-damper sensors served from the recorded state
        self._time_sensor = None        # the Exudyn sensor whose times the recorded sensors share
        self._last_written = None       # Exudyn's time of its last sensor write, as last seen
        self._pre_step = None           # the function given to set_pre_step
        self._pre_step_installed = False
        self._post_newton = None        # the function given to set_post_newton
        self._friction = _FrictionTable()   # every dry-friction element, for their stops
        self._discontinuous_tolerance = 1.0
        self._time_step = 0.0

    # --- building --------------------------------------------------------------------
    def add_ground(self) -> int:
        """The ground body (global frame); returns its object index."""
        ground = self.mbs.AddObject(ei.ObjectGround())
        self._recorded.body_node[int(ground)] = None
        return ground

    def add_ground_coordinate(self) -> int:
        """A fixed scalar coordinate (ground node) to attach coordinate connectors to; returns its marker."""
        node = self.mbs.AddNode(ei.NodePointGround())
        return self.mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))

    def add_rigid_body(self, position, mass: float, inertia, center_of_mass=None) -> tuple[int, int]:
        """A rigid body with its reference point at ``position`` [m] (Tait-Bryan xyz rotation
        node: the rotations stay small here, far from the singularity at +-90 deg, and need no
        Euler-parameter constraint), mass [kg], inertia tensor [kg m2] as (Ixx, Iyy, Izz, Iyz,
        Ixz, Ixy) and the COG at ``center_of_mass`` [m] from the reference point; (node, body)."""
        node = self.mbs.AddNode(ei.NodeRigidBodyRxyz(referenceCoordinates=[*_floats(position), 0, 0, 0]))
        extra = {} if center_of_mass is None else {"centerOfMass": _floats(center_of_mass)}
        body = self.mbs.AddObject(ei.ObjectRigidBody(nodeNumber=node, mass=float(mass), inertia=_floats(inertia), **extra))
        self._recorded.nodes[int(node)] = ("rxyz", tuple(_floats(position)), (0.0, 0.0, 0.0))
        self._recorded.body_node[int(body)] = int(node)
        return node, body

    def add_frame(self, body: int, local) -> int:
        """A body-fixed frame (position and orientation) at ``local`` [m] in body axes; its marker."""
        marker = self.mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=int(body), localPosition=_floats(local)))
        if int(body) in self._recorded.body_node:
            self._recorded.frames[int(marker)] = (int(body), tuple(_floats(local)))
        return marker

    def add_point(self, body: int, local) -> int:
        """A body point (position only) at ``local`` [m] in body axes; its marker."""
        return self.mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=int(body), localPosition=_floats(local)))

    def add_gravity(self, body: int, gravity: float) -> int:
        """Weight of a body, acceleration ``gravity`` [m s-2] along -z; its load."""
        mm = self.mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=int(body)))
        return self.mbs.AddLoad(ei.LoadMassProportional(markerNumber=mm, loadVector=[0, 0, -float(gravity)]))

    def add_force(self, marker: int, vector=(0.0, 0.0, 0.0)) -> int:
        """A force [N] (global axes) at a frame or point marker; its load (rewritten by ``set_load``)."""
        return self.mbs.AddLoad(ei.LoadForceVector(markerNumber=int(marker), loadVector=_floats(vector)))

    def add_torque(self, marker: int, vector=(0.0, 0.0, 0.0), body_fixed: bool = False) -> int:
        """A torque [N m] at a frame marker (global axes, or body axes with ``body_fixed``); its load."""
        return self.mbs.AddLoad(ei.LoadTorqueVector(markerNumber=int(marker), loadVector=_floats(vector),
                                                    bodyFixed=bool(body_fixed)))

    def add_spring_damper(self, frame0: int, frame1: int, stiffness, damping, fixed: bool = True) -> int:
        """A 6-DOF linear spring-damper between two frames: force and moment = K (u, phi) + D rates,
        K and D (6, 6) in frame-0 axes [N/m, N m/rad, ...]; its object. ``fixed``: its matrices
        and frames stay as they are during the dynamic run (then its force and torque sensors
        are computed from the recorded state, toolbox/state_outputs.py); False for one rewritten
        during the run (e.g. a creep connector on a moving rail point)."""
        obj = self.mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[int(frame0), int(frame1)], stiffness=np.asarray(stiffness, dtype=float),
            damping=np.asarray(damping, dtype=float)))
        rec = self._recorded
        if fixed and int(frame0) in rec.frames and int(frame1) in rec.frames:
            rec.springs[int(obj)] = (int(frame0), int(frame1))
            for f in (int(frame0), int(frame1)):
                rec.frame_springs.setdefault(f, set()).add(int(obj))
        return obj

    def add_joint(self, frame0: int, frame1: int, constrained) -> int:
        """A rigid joint holding the translations (first three) and rotations (last three) flagged
        in ``constrained`` (six 0/1); its object (the reaction is ``output(o, "ForceLocal")``)."""
        return self.mbs.AddObject(ei.ObjectJointGeneric(markerNumbers=[int(frame0), int(frame1)],
                                                        constrainedAxes=[int(c) for c in constrained]))

    def add_cartesian_spring(self, point0: int, point1: int, stiffness, damping=(0.0, 0.0, 0.0)) -> int:
        """Three uncoupled springs (x, y, z) [N/m] between two points; its object (output ``Force``)."""
        return self.mbs.AddObject(ei.ObjectConnectorCartesianSpringDamper(
            markerNumbers=[int(point0), int(point1)], stiffness=_floats(stiffness), damping=_floats(damping)))

    def add_coordinate_constraint(self, ground_coordinate: int, node: int, coordinate: int, offset: float = 0.0) -> int:
        """Hold one node coordinate at ``offset`` (rewritten by ``set_offset``); its object."""
        mq = self.mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=int(node), coordinate=int(coordinate)))
        return self.mbs.AddObject(ei.ObjectConnectorCoordinate(markerNumbers=[int(ground_coordinate), mq],
                                                               offset=float(offset)))

    def add_unilateral_contact(self, ground_coordinate: int, body0: int, body1: int, local0, local1, axis,
                               stiffness: float, damping: float, offset: float = 0.0) -> UnilateralContact:
        """Penalty contact on g = (p1 - p0) . axis - offset (axis in body-0 axes): force
        -k g - c g' while g < 0, none while g > 0 (Exudyn ObjectContactCoordinate, active set)."""
        rel = self.mbs.AddMarker(ei.MarkerBodiesRelativeTranslationCoordinate(
            bodyNumbers=[int(body0), int(body1)], localPosition0=_floats(local0), localPosition1=_floats(local1),
            axis0=_floats(axis)))
        data = self.mbs.AddNode(ei.NodeGenericData(initialCoordinates=[0.0], numberOfDataCoordinates=1))
        extra = {"offset": float(offset)} if offset else {}
        obj = self.mbs.AddObject(ei.ObjectContactCoordinate(
            markerNumbers=[int(ground_coordinate), rel], nodeNumber=data, contactStiffness=float(stiffness),
            contactDamping=float(damping), **extra))
        return UnilateralContact(rel, obj)

    def add_coordinate_element(self, body0: int, body1: int, local0, local1, axis, rotation: bool = False,
                               spring: float = 0.0, stops=None, friction=None) -> CoordinateElement:
        """A scalar element on s = (p1 - p0) . axis (axis in body-0 axes), or with ``rotation``
        on the relative rotation about that axis (force -> torque [N m], per radian), in C++
        (Exudyn CoordinateSpringDamperExt): a linear ``spring`` [N/m], limit ``stops`` = (lower,
        upper, stiffness, damping) and bristle ``friction`` = (limit, sticking stiffness,
        sticking damping); nothing runs Python in the Newton loop."""
        ground = self.add_ground_coordinate()
        marker = ei.MarkerBodiesRelativeRotationCoordinate if rotation else ei.MarkerBodiesRelativeTranslationCoordinate
        rel = self.mbs.AddMarker(marker(
            bodyNumbers=[int(body0), int(body1)], localPosition0=_floats(local0), localPosition1=_floats(local1),
            axis0=_floats(axis)))
        data = self.mbs.AddNode(ei.NodeGenericData(initialCoordinates=[0.0, 0.0, 0.0], numberOfDataCoordinates=3))
        params: dict[str, Any] = {"stiffness": float(spring)}
        if stops is not None:
            lower, upper, k, c = stops
            params.update(useLimitStops=True, limitStopsLower=float(lower), limitStopsUpper=float(upper),
                          limitStopsStiffness=float(k), limitStopsDamping=float(c))
        if friction is not None:
            limit, k_stick, c_stick = friction
            # Exudyn decides at assembly whether the element has friction at all: the limit must
            # be > 0 (1e-6 N stands in for 0) for the bristle state to exist
            params.update(dynamicFrictionForce=max(float(limit), 1e-6), stickingStiffness=float(k_stick),
                          stickingDamping=float(c_stick), frictionProportionalZone=0.0, exponentialDecayStatic=1e-3)
        obj = self.mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamperExt(
            markerNumbers=[ground, rel], nodeNumber=data, **params))
        element = CoordinateElement(rel, obj, data)
        if friction is not None:   # the load on the coordinate carries a stop's correction (_friction_stops)
            self._friction.add(element, self.mbs.AddLoad(ei.LoadCoordinate(markerNumber=rel, load=0.0)),
                               max(float(limit), 1e-6), float(k_stick), float(c_stick),
                               (int(body0), int(body1), _floats(local0), _floats(local1), np.asarray(axis, float),
                                bool(rotation)))
        return element

    def add_damper(self, body0: int, body1: int, local0, local1, axis, damping: float,
                   blow_off: float = math.inf) -> CoordinateElement:
        """A viscous damper on s = (p1 - p0) . axis (axis in body-0 axes) with a blow-off force:
        F = clip(c s', -F_b, F_b) [N] (c = ``damping`` [N s/m], F_b = ``blow_off`` [N]; inf: a
        linear damper), in C++: Exudyn's CoordinateSpringDamperExt with velocity-regularised
        friction F_b over |s'| < F_b / c and no bristle (stickingStiffness 0), which is exactly
        the clipped line. No data node (``data_node`` -1)."""
        ground = self.add_ground_coordinate()
        rel = self.mbs.AddMarker(ei.MarkerBodiesRelativeTranslationCoordinate(
            bodyNumbers=[int(body0), int(body1)], localPosition0=_floats(local0), localPosition1=_floats(local1),
            axis0=_floats(axis)))
        if math.isinf(blow_off):
            params: dict[str, Any] = {"damping": float(damping)}
        else:
            params = {"dynamicFrictionForce": float(blow_off), "frictionProportionalZone": float(blow_off / damping),
                      "stickingStiffness": 0.0, "stickingDamping": 0.0}
        obj = self.mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamperExt(markerNumbers=[ground, rel], **params))
        return CoordinateElement(rel, obj, -1)

    def add_modal_body(self, omega, zeta) -> tuple[int, int, int]:
        """Modal coordinates q (m,) of mass-normalised modes as one Exudyn ODE2 object:
        q'' + 2 zeta w q' + w^2 q = Q, w [rad/s], zeta [-] per mode, Q its ``forceVector``
        (``set_modal_forces``); (node, object, coordinates marker)."""
        omega, zeta = np.asarray(omega, dtype=float), np.asarray(zeta, dtype=float)
        m = omega.size
        node = self.mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0] * m, initialCoordinates=[0.0] * m,
                                                   initialCoordinates_t=[0.0] * m, numberOfODE2Coordinates=m))
        obj = self.mbs.AddObject(ei.ObjectGenericODE2(
            nodeNumbers=[node], massMatrix=np.eye(m), stiffnessMatrix=np.diag(omega ** 2),
            dampingMatrix=np.diag(2.0 * zeta * omega), forceVector=[0.0] * m))
        self._recorded.nodes[int(node)] = ("generic", m)
        return node, obj, self.mbs.AddMarker(ei.MarkerNodeCoordinates(nodeNumber=node))

    def add_linear_stiffness(self, nodes) -> int:
        """A linear stiffness over the coordinates of ``nodes`` (Exudyn ObjectGenericODE2, no
        mass or damping), zero until ``set_linear_stiffness``; its object."""
        n = sum(len(self.mbs.GetNode(int(nd))["referenceCoordinates"]) for nd in nodes)
        return self.mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[int(nd) for nd in nodes], massMatrix=np.zeros((n, n)),
                                                       stiffnessMatrix=np.zeros((n, n)), dampingMatrix=np.zeros((n, n))))

    def set_linear_stiffness(self, obj: int, K, q0=None) -> None:
        """The stiffness matrix K [N/m, N, N m] (n, n) of an ``add_linear_stiffness`` object:
        generalized force -K (q - q0) on its nodes' coordinates q (displacements from the
        reference; q0 (n,) a state where it is unloaded, default the reference)."""
        K = np.asarray(K, dtype=float)
        self.mbs.SetObjectParameter(int(obj), "stiffnessMatrix", K)
        if q0 is not None:
            self.mbs.SetObjectParameter(int(obj), "forceVector", K @ np.asarray(q0, dtype=float))

    def add_node_coordinates(self, node: int) -> int:
        """A marker on all coordinates of a node (for ``add_linear_constraint``)."""
        return self.mbs.AddMarker(ei.MarkerNodeCoordinates(nodeNumber=int(node)))

    def add_linear_constraint(self, marker0: int, marker1: int, rows0, rows1, offset) -> int:
        """Linear constraint X1 q1 - X0 q0 - offset = 0 between the coordinates of two
        node-coordinate markers (X0 = ``rows0`` (k, n0), X1 = ``rows1`` (k, n1), offset (k,)),
        Exudyn ObjectConnectorCoordinateVector; its object (rewritten by ``set_linear_constraint``)."""
        return self.mbs.AddObject(ei.ObjectConnectorCoordinateVector(
            markerNumbers=[int(marker0), int(marker1)], scalingMarker0=np.asarray(rows0, dtype=float),
            scalingMarker1=np.asarray(rows1, dtype=float), offset=_floats(offset)))

    # --- per-step writes ---------------------------------------------------------------
    def set_load(self, load: int, vector) -> None:
        """New force [N] or torque [N m] vector of a load."""
        self.mbs.SetLoadParameter(int(load), "loadVector", _floats(vector))

    def set_loads(self, loads, vectors: np.ndarray) -> None:
        """``set_load`` for many loads at once: ``vectors`` (n, 3), one row per load."""
        set_parameter = self.mbs.SetLoadParameter
        for load, row in zip(loads, np.asarray(vectors, dtype=float).tolist()):
            set_parameter(load, "loadVector", row)

    def set_modal_forces(self, obj: int, forces) -> None:
        """New modal forces Q (m,) of a modal body (add_modal_body)."""
        self.mbs.SetObjectParameter(int(obj), "forceVector", _floats(forces))

    def set_linear_constraint(self, obj: int, rows0=None, offset=None) -> None:
        """New X0 (k, n0) and/or offset (k,) of a linear constraint (add_linear_constraint)."""
        if rows0 is not None:
            self.mbs.SetObjectParameter(int(obj), "scalingMarker0", np.asarray(rows0, dtype=float))
        if offset is not None:
            self.mbs.SetObjectParameter(int(obj), "offset", _floats(offset))

    def set_active(self, obj: int, active: bool) -> None:
        """Switch a connector or joint on or off."""
        self._recorded.changed(obj=obj)
        self.mbs.SetObjectParameter(int(obj), "activeConnector", bool(active))

    def set_offset(self, obj: int, offset: float) -> None:
        """New prescribed value [m] of a coordinate constraint."""
        self.mbs.SetObjectParameter(int(obj), "offset", float(offset))

    def connector_matrices(self, obj: int) -> tuple[np.ndarray, np.ndarray]:
        """(stiffness, damping) of a spring-damper."""
        k = np.asarray(self.mbs.GetObjectParameter(int(obj), "stiffness"), dtype=float).copy()
        c = np.asarray(self.mbs.GetObjectParameter(int(obj), "damping"), dtype=float).copy()
        return k, c

    def set_stiffness(self, obj: int, stiffness) -> None:
        """New stiffness (6, 6) of a spring-damper."""
        self._recorded.changed(obj=obj)
        self.mbs.SetObjectParameter(int(obj), "stiffness", np.asarray(stiffness, dtype=float))

    def set_damping(self, obj: int, damping) -> None:
        """New damping (6, 6) of a spring-damper."""
        self._recorded.changed(obj=obj)
        self.mbs.SetObjectParameter(int(obj), "damping", np.asarray(damping, dtype=float))

    def set_contact_stiffness(self, contact: UnilateralContact, stiffness: float) -> None:
        """New penalty stiffness [N/m] of a unilateral contact."""
        self.mbs.SetObjectParameter(contact.contact, "contactStiffness", float(stiffness))

    def set_friction_limit(self, element: CoordinateElement, limit: float) -> None:
        """New friction limit mu N [N] (torque [N m] for a rotational element), at least 0."""
        self.set_friction_limits([element], [limit])

    def set_friction_limits(self, elements, limits) -> None:
        """New friction limits mu N [N] (torques [N m] for rotational elements), at least 0, one
        per element (CoordinateElement), kept in the friction table for the stops too."""
        set_parameter, table = self.mbs.SetObjectParameter, self._friction
        for element, limit in zip(elements, np.maximum(np.asarray(limits, dtype=float), 0.0).tolist()):
            set_parameter(element.connector, "dynamicFrictionForce", limit)
            position = table.position.get(int(element.connector))     # keyed by int (an ObjectIndex hashes apart)
            if position is not None:
                table.limit[position] = limit

    def friction_sliding(self, elements) -> np.ndarray:
        """Whether each friction element (CoordinateElement) slides in the state being solved
        (its bristle mode, data coordinate 0: 0 sticks, 1 slides), as a bool array."""
        index = self._first_index(self.mbs.systemData.GetNodeLTGData, elements, lambda e: e.data_node)
        return np.asarray(self.mbs.systemData.GetDataCoordinates())[index] != 0.0

    def move_point(self, marker: int, local, which: int = 0) -> None:
        """Move a frame marker's point (``which`` None) or a relative marker's point ``which``
        (0 or 1) to ``local`` [m] in its body's axes."""
        self._recorded.changed(marker=marker)
        self.mbs.SetMarkerParameter(marker, _POSITION[which], _floats(local))

    def move_points(self, markers, local: np.ndarray, which: int | None = 0) -> None:
        """``move_point`` for many markers at once: ``local`` (n, 3) [m], one row per marker."""
        set_parameter, name = self.mbs.SetMarkerParameter, _POSITION[which]
        self._recorded.moved(markers)
        for marker, row in zip(markers, np.asarray(local, dtype=float).tolist()):
            set_parameter(marker, name, row)

    def retarget(self, marker: int, body0: int, body1: int | None = None) -> None:
        """Put a frame marker on ``body0`` or a relative marker between ``body0`` and ``body1``;
        the system's index lists are rebuilt at the end of the step (``finish_step``)."""
        self._recorded.changed(marker=marker)
        if body1 is None:
            self.mbs.SetMarkerParameter(int(marker), "bodyNumber", int(body0))
        else:
            self.mbs.SetMarkerParameter(int(marker), "bodyNumbers", [int(body0), int(body1)])
        self._retargeted = True

    def set_axis(self, marker: int, axis) -> None:
        """New axis (body-0 axes) of a relative-coordinate marker."""
        self.mbs.SetMarkerParameter(int(marker), "axis0", _floats(axis))

    def request_jacobian(self) -> None:
        """Have the dynamic solver recompute its Newton Jacobian at the next iteration (its
        modified Newton keeps one until convergence slows; items whose coefficients change
        every step, e.g. the rail carriers' constraint rows, make it stale)."""
        solver = self._dynamic_solver()
        if solver is not None:
            solver.conv.jacobianUpdateRequested = True

    def _dynamic_solver(self):
        """Exudyn's dynamic solver of the current or last solve (None before any)."""
        return self.mbs.sys.get("dynamicSolver") if hasattr(self.mbs, "sys") else None

    def finish_step(self) -> bool:
        """After a step's writes: rebuild the local-to-global lists if a marker changed body
        (mandatory in Exudyn: results are silently wrong otherwise); True when it did. A
        change of body also has the Newton Jacobian renewed, at the latest
        RETARGET_JACOBIAN_INTERVAL steps after the last renewal: the modified Newton keeps its
        Jacobian while it converges, and the kept one couples the re-targeted wheel to the
        segment it left (more iterations every step). The summaries move within the Newton
        tolerance (tests/verification/test_newton_convergence.py)."""
        self._steps_since_jacobian += 1
        rebuilt = self._retargeted
        if rebuilt:
            self.mbs.AssembleLTGLists()
            self._retargeted = False
            self._jacobian_due = True
        if self._jacobian_due and self._steps_since_jacobian >= RETARGET_JACOBIAN_INTERVAL:
            self.request_jacobian()
            self._jacobian_due = False
            self._steps_since_jacobian = 0
        return rebuilt

    # --- reading the state -----------------------------------------------------------
    def time(self) -> float:
        """Current simulated time [s]."""
        return self.mbs.systemData.GetTime()

    def coordinates(self) -> np.ndarray:
        """Current ODE2 coordinates (displacements from the reference)."""
        return np.asarray(self.mbs.systemData.GetODE2Coordinates())

    def velocities(self) -> np.ndarray:
        """Current ODE2 velocities."""
        return np.asarray(self.mbs.systemData.GetODE2Coordinates_t())

    def node_index(self, node: int) -> int:
        """Index of a node's first coordinate in the ODE2 vector."""
        return int(self.mbs.GetNodeODE2Index(int(node)))

    def output(self, obj: int, variable: str):
        """An object's output (``variable`` an Exudyn output name, e.g. "ForceLocal", "Distance")."""
        return self.mbs.GetObjectOutput(obj, _VAR[variable])

    def outputs(self, objects, variable: str) -> list:
        """``output`` of many objects at once (one lookup of the variable, no per-call overhead)."""
        get, var = self.mbs.GetObjectOutput, _VAR[variable]
        return [get(o, var) for o in objects]

    def contact_gaps(self, contacts) -> np.ndarray:
        """Gaps g [m] (< 0 in contact) of unilateral contacts (UnilateralContact) as of the end of
        the last step: their data coordinates, which Exudyn's contact sets to the gap after each
        step (equal to the ``Distance`` output until a marker moves), read in one call without
        the per-object output vector Exudyn allocates."""
        index = self._first_index(self.mbs.systemData.GetObjectLTGData, contacts, lambda c: c.contact)
        return np.asarray(self.mbs.systemData.GetDataCoordinates())[index]

    def _first_index(self, ltg, objects, number=int) -> np.ndarray:
        """Each object's first coordinate index in its vector (``ltg``: Exudyn's GetObjectLTG...;
        ``number`` maps an item of ``objects`` to its object index),
        cached per list: callers pass the same list object every step (its identity is the key,
        checked against the list kept with the index; building a key from its items cost more
        than the read itself). A list changed in place after its first read is not noticed."""
        key = (ltg.__name__, id(objects))
        entry = self._indices.get(key)
        if entry is None or entry[0] is not objects:
            entry = self._indices[key] = (objects, np.array([ltg(int(number(o)))[0] for o in objects], dtype=int))
        return entry[1]

    def constraint_forces(self, objects) -> np.ndarray:
        """Forces [N] of coordinate constraints (add_coordinate_constraint) at the end of the last
        step: their Lagrange multipliers, the same as their ``Force`` output, in one call."""
        index = self._first_index(self.mbs.systemData.GetObjectLTGAE, objects)
        return np.asarray(self.mbs.systemData.GetAECoordinates())[index]

    def constraint_vectors(self, objects, size: int) -> np.ndarray:
        """Lagrange multipliers (n, size) of constraints with ``size`` equations each (e.g.
        add_linear_constraint) at the end of the last step, in one call."""
        index = self._first_index(self.mbs.systemData.GetObjectLTGAE, objects)
        return np.asarray(self.mbs.systemData.GetAECoordinates())[index[:, None] + np.arange(size)[None, :]]

    def node_output(self, node: int, variable: str) -> np.ndarray:
        """The current value of a node's output ``variable`` (SI)."""
        return np.asarray(self.mbs.GetNodeOutput(int(node), _VAR[variable]))

    def initial_velocities(self) -> np.ndarray:
        """A copy of the initial ODE2 velocities (SI)."""
        return np.asarray(self.mbs.systemData.GetODE2Coordinates_t(configuration=exu.ConfigurationType.Initial)).copy()

    def set_initial_velocities(self, v) -> None:
        """Set the initial ODE2 velocities (SI)."""
        self.mbs.systemData.SetODE2Coordinates_t(_floats(v), configuration=exu.ConfigurationType.Initial)

    def initial_coordinates(self) -> np.ndarray:
        """A copy of the initial ODE2 coordinates (SI)."""
        return np.asarray(self.mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial)).copy()

    def set_initial_coordinates(self, q) -> None:
        """Set the initial ODE2 coordinates (SI)."""
        self.mbs.systemData.SetODE2Coordinates(_floats(q), configuration=exu.ConfigurationType.Initial)

    def start_sticking(self, elements) -> None:
        """Start friction elements sticking at their current relative coordinate (call after the
        static solution): the bristle state otherwise starts at 0 and the first step would see
        the whole static deflection as a bristle stretch."""
        if not elements:
            return
        initial = exu.ConfigurationType.Initial
        sd = self.mbs.systemData
        data = np.array(sd.GetDataCoordinates(configuration=initial), dtype=float)
        for el in elements:
            idx = sd.GetNodeLTGData(el.data_node)
            data[idx[0]] = 0.0  # stick
            data[idx[1]] = float(self.output(el.connector, "Displacement"))
        sd.SetDataCoordinates(data.tolist(), configuration=initial)

    # --- sensors ---------------------------------------------------------------------
    def body_sensor(self, body: int, local, variable: str) -> int:
        """In-memory sensor of a body point's Position/Velocity/Acceleration (global axes)."""
        return self.mbs.AddSensor(ei.SensorBody(
            bodyNumber=int(body), localPosition=_floats(local), outputVariableType=_VAR[variable],
            storeInternal=True, writeToFile=False))

    def node_sensor(self, node: int, variable: str) -> int:
        """In-memory sensor of a node quantity (Displacement, Rotation, Velocity, ...); of a
        rigid-body or modal node served from the recorded state (a handle < 0)."""
        handle = self._recorded.node_sensor(node, variable)
        if handle is not None:
            return handle
        return self.mbs.AddSensor(ei.SensorNode(
            nodeNumber=int(node), outputVariableType=_VAR[variable], storeInternal=True, writeToFile=False))

    def object_sensor(self, obj: int, variable: str) -> int:
        """In-memory sensor of an object output (e.g. a connector's Force); a fixed
        spring-damper's ForceLocal and TorqueLocal are served from the recorded state."""
        handle = self._recorded.spring_sensor(obj, variable)
        if handle is not None:
            return handle
        return self.mbs.AddSensor(ei.SensorObject(
            objectNumber=int(obj), outputVariableType=_VAR[variable], storeInternal=True, writeToFile=False))

    def history(self, sensor: int) -> tuple[np.ndarray, np.ndarray]:
        """(time (n,), values (n, k)) stored by an in-memory sensor (or computed from the
        recorded state, at the output times of the Exudyn sensor kept for them)."""
        if type(sensor) is int and sensor < 0:     # recorded (Exudyn's are SensorIndex)
            t = self.history(self._time_sensor)[0]
            values = self._recorded.history(sensor, self._spring_matrices)
            if values.shape[0] != t.size:
                raise RuntimeError(f"recorded state has {values.shape[0]} output times, the sensors {t.size}")
            return t, values
        data = np.asarray(self.mbs.GetSensorStoredData(sensor))
        return data[:, 0], data[:, 1:]

    def sensor_value(self, sensor: int) -> np.ndarray:
        """Current value of a sensor (e.g. at the static equilibrium)."""
        if type(sensor) is int and sensor < 0:     # recorded (Exudyn's are SensorIndex)
            sd = self.mbs.systemData
            q, v, a = (np.asarray(f())[None, :] for f in (sd.GetODE2Coordinates, sd.GetODE2Coordinates_t,
                                                        sd.GetODE2Coordinates_tt))
            return self._recorded.values(sensor, q, v, a, self._spring_matrices)[0]
        return np.asarray(self.mbs.GetSensorValues(sensor), dtype=float)

    def _spring_matrices(self, obj: int):
        """(stiffness, damping, offset) of a spring-damper as Exudyn has them now."""
        k, c = self.connector_matrices(obj)
        return k, c, np.asarray(self.mbs.GetObjectParameter(int(obj), "offset"), dtype=float)

    def _record_if_written(self) -> None:
        """Record the state if Exudyn wrote its sensors at the end of the last step (its time
        of the last write moved; always at the first call of a solve: the initial state)."""
        if not self._recorded.recording:
            return
        solver = self._dynamic_solver()
        written = solver.output.lastSensorsWritten if solver is not None else None
        if written is None or written != self._last_written:
            sd = self.mbs.systemData
            self._recorded.record(sd.GetODE2Coordinates(), sd.GetODE2Coordinates_t(), sd.GetODE2Coordinates_tt())
            self._last_written = written

    # --- solving ---------------------------------------------------------------------
    def assemble(self) -> None:
        """Assemble the Exudyn system (with the time sensor of the recorded sensors, if any)."""
        rec = self._recorded
        if rec.sensors and self._time_sensor is None:   # the output times of the recorded sensors
            node = next(iter(rec.nodes))
            self._time_sensor = self.mbs.AddSensor(ei.SensorNode(
                nodeNumber=node, outputVariableType=_VAR["Coordinates"], storeInternal=True, writeToFile=False))
        self.mbs.Assemble()
        rec.index = {n: int(self.mbs.GetNodeODE2Index(n)) for n in rec.nodes}

    def set_pre_step(self, function) -> None:
        """Call ``function(t)`` at the start of every step (t = end-of-step time [s])."""
        self._pre_step = function
        self._install_pre_step()

    def _install_pre_step(self) -> None:
        """Exudyn's pre-step function: Ctrl-C, the record of the state written at the last
        step (recorded sensors), then the function given to set_pre_step, if any."""
        from bridgetrain import interrupt

        function = self._pre_step

        def pre_step(_mbs, t):
            if interrupt.stop_now():      # Ctrl-C: stop at this step (solve_dynamic raises KeyboardInterrupt)
                self._interrupted = True
                return False
            self._record_if_written()
            if function is not None:
                function(t)
            return True
        self.mbs.SetPreStepUserFunction(pre_step)
        self._pre_step_installed = True

    def set_post_newton(self, function) -> None:
        """Call ``function()`` after every Newton solve of a step, on the solved state; it returns
        how much the parameters it rewrote from that state changed the step's forces [N]:
        above the solver's discontinuous tolerance the step is solved again (Exudyn's
        discontinuous iteration, with the objects' own stick/slip and contact switching), so
        what it writes (e.g. friction limits mu N) agrees with the state it acts on."""
        self._post_newton = function
        self._install_post_newton()

    def _install_post_newton(self) -> None:
        """Exudyn's post-Newton function: the one given to set_post_newton, then the friction
        elements' stops; the larger of their changes [N]."""
        if self._post_newton is None and not (FRICTION_STOPS and self._friction.elements):
            self.mbs.SetPostNewtonUserFunction(0)
            return
        function, friction = self._post_newton, FRICTION_STOPS and bool(self._friction.elements)

        def post_newton(_mbs, _t):
            change = float(function()) if function is not None else 0.0
            if friction:
                change = max(change, self._friction_stops())
            return [change, -1.0]
        self.mbs.SetPostNewtonUserFunction(post_newton)

    def _relative_acceleration(self, k: int) -> float:
        """d2s/dt2 of friction element k in the solved state [m s-2] (or [rad s-2]): the
        accelerations of its two points (angular accelerations for a rotational element) along
        its axis in global axes; the axis's own rotation is left out (the same in the solves
        this is compared between)."""
        body0, body1, local0, local1, axis, rotation = self._friction.geometry[k]
        get = self.mbs.GetObjectOutputBody
        variable = _VAR["AngularAcceleration" if rotation else "Acceleration"]
        grounds = self._recorded.body_node

        def acceleration(body, local):
            if body in grounds and grounds[body] is None:
                return np.zeros(3)
            return np.asarray(get(body, variable, localPosition=local))
        rotation_matrix = np.asarray(get(body0, _VAR["RotationMatrix"], localPosition=[0.0, 0.0, 0.0])).reshape(3, 3)
        return float((acceleration(body1, local1) - acceleration(body0, local0)) @ (rotation_matrix @ axis))

    def _friction_stops(self) -> float:
        """The stop of a sliding friction element as an event inside its step: stick or slip
        decided by the force balance, the step ended as the exact motion would end it.

        An element that slid at the start of the step with force F1 = sign(mode) F_max and
        whose relative velocity has reversed in the solved state (v1, acceleration a1) stopped
        at theta h, theta = 1 - v1 / (a1 h). (1) The step is solved again with it sliding the
        new way, force -F1 (v2, a2). (2) If it still accelerates the new way against -F1
        (a2 v1 > 0) it slips through, else it sticks; the force that holds it at rest is
        F_bal = F1 - 2 F1 a1 / (a1 - a2) (the acceleration is linear in the element force).
        The step is solved a third time with the end force F_end = F1 - 2 F1 (v_end - v1) /
        (v2 - v1) that gives the event's end velocity, v_end = 0 for a stick, a2 (1 - theta) h
        for a slip-through (the element sliding in the direction Exudyn's own switch keeps, a
        load on its coordinate carrying the rest). (3) A stick starts at the end of that step,
        the bristle anchored to carry F_bal; the load is taken off. Returns the largest change
        of an element force [N] (above the discontinuous tolerance the step is solved again):
        a stop costs two more solves of its step.

        F_end may exceed F_max (up to STOP_FORCE_BOUND F_max): generalized-alpha carries the
        acceleration of the start of the step (sliding the old way) into the end velocity, so
        an end force within the limit does not stop an element in a step that began sliding;
        the excess stands for the part of the step before the stop, not for a friction force.

        Why not Exudyn's own switch (CObjectConnectorCoordinateSpringDamperExt::PostNewtonStep):
        it starts sticking at the end of the stop's step with that step's velocity overshoot
        v1 and the bristle carrying F1, so the sticking force has to swing from F1 to F_bal (of
        the other sign) while the bristle damping takes v1 out; near the stick-slip boundary
        (a margin of a few % of F_max) it exceeds the limit on the way and the element slides
        off in the new direction, creeping at the small net force, until the load reverses.
        Den Hartog's oscillator lost its sticks within 2 % of the boundary that way, and the
        reversal, late by about a step, put its amplitude 0.6 % off at T/4000 and 6 % at
        T/200 (tests/verification/test_coulomb_forced_oscillator.py)."""
        table, sd = self._friction, self.mbs.systemData
        if table.mode_index is None:
            table.index(sd)
        t = sd.GetTime()
        if t != table.trial_time:     # a new step: a stop left undecided (the solver's iterations ran out) ends
            for k, stop in table.trial.items():
                if stop["phase"] == 2:
                    self.mbs.SetLoadParameter(table.loads[k], "load", 0.0)
            table.trial, table.decided, table.trial_time = {}, set(), t
        data = np.asarray(sd.GetDataCoordinates()).copy()
        get = self.mbs.GetObjectOutput
        velocity, displacement = _VAR["Velocity"], _VAR["Displacement"]
        change, written = 0.0, False
        for k, stop in list(table.trial.items()):
            v = float(get(table.connectors[k], velocity))
            f1 = stop["f1"]
            if stop["phase"] == 1:                       # after the solve sliding the new way
                a2, v1, a1 = self._relative_acceleration(k), stop["v1"], stop["a1"]
                stick = a2 * v1 <= 0.0                   # -F1 stops it: it sticks (else slips through)
                # the end velocity of an exact event treatment: at rest, or sliding the new way
                # from the reversal at theta h (v interpolated to zero between the step's ends)
                v_end = 0.0 if stick else a2 * (1.0 - stop["theta"]) * self._time_step
                f_end = f1 - 2.0 * f1 * (v_end - v1) / (v - v1) if v != v1 else -f1
                # beyond the limit is allowed: generalized-alpha carries the start of the step's
                # acceleration (sliding the old way) into its end velocity, so an end force of up
                # to F_max does not stop the element in a step that started sliding
                bound = STOP_FORCE_BOUND * table.limit[k]
                f_end = float(np.clip(f_end, -bound, bound))
                sliding = -f1 if not stick or v * f1 <= 0.0 else f1   # Exudyn's switch keeps it
                data[table.mode_index[k]] = sliding
                self.mbs.SetLoadParameter(table.loads[k], "load", -(f_end - sliding))
                stop.update(phase=2, stick=stick, f_bal=f1 - 2.0 * f1 * a1 / (a1 - a2) if a1 != a2 else 0.0)
                change, written = max(change, abs(f_end + f1)), True
            else:                                        # after the solve ending the event
                self.mbs.SetLoadParameter(table.loads[k], "load", 0.0)
                if stop["stick"]:
                    s = float(get(table.connectors[k], displacement))
                    f_bal = float(np.clip(stop["f_bal"], -table.limit[k], table.limit[k]))
                    data[table.mode_index[k]] = 0.0
                    data[table.anchor_index[k]] = s - (f_bal - table.damping[k] * v) / table.stiffness[k]
                    written = True
                table.decided.add(k)
                del table.trial[k]
        mode = data[table.mode_index]
        start = np.asarray(sd.GetDataCoordinates(configuration=exu.ConfigurationType.StartOfStep))[table.mode_index]
        for k in np.flatnonzero((mode != 0.0) & (start != 0.0)).tolist():
            if k in table.trial or k in table.decided:
                continue
            v = float(get(table.connectors[k], velocity))
            if v * mode[k] >= 0.0:
                continue
            f1 = float(np.sign(mode[k]) * table.limit[k])   # it stopped: (1) slide the new way
            a1 = self._relative_acceleration(k)
            # the reversal at theta h: the overshoot v1 was gained at a1 since then
            theta = 1.0 - v / (a1 * self._time_step) if a1 * v > 0.0 else 1.0
            table.trial[k] = {"phase": 1, "f1": f1, "v1": v, "a1": a1, "theta": min(max(theta, 0.0), 1.0)}
            data[table.mode_index[k]] = -f1
            change, written = max(change, 2.0 * abs(f1)), True
        if written:
            sd.SetDataCoordinates(data.tolist())
        return change

    def close(self) -> None:
        """Release Exudyn's system and what it stored (sensor histories...). Needed: the pre-step
        function Exudyn holds refers back to this object, a cycle through C++ the garbage collector
        cannot break, so every run's system stayed in memory (measured: +50 MB per 3-wagon run,
        a study worker at 7 GB after 21 R1 runs). The system is unusable afterwards."""
        self.mbs.SetPreStepUserFunction(0)
        self.mbs.SetPostNewtonUserFunction(0)
        self._container.Reset()
        self._recorded = RecordedSensors()     # the recorded state goes with the system

    def solve_static(self) -> None:
        """Static equilibrium under the current loads, written to the initial values.

        Relative residual 1e-7 first; long trains with many stiff nonlinear elements reach a
        round-off floor near 1e-6 (measured: 10 wagons with every nonlinear element), so a
        second attempt accepts 1e-5 (a residual of ~10 N against MN of dead load)."""
        message = ""
        for tolerance in (1e-7, 1e-5):
            try:
                with _captured_output() as printed:
                    ok = self.mbs.SolveStatic(static_settings(tolerance), updateInitialValues=True)
                self.messages += printed
                if ok:
                    return
            except Exception as exc:  # Exudyn raises its own SolverError from C++
                message = f": {exc}"
        raise SolverError(f"static equilibrium under dead load not found{message}", 0.0)

    def solve_dynamic(self, end_time: float, time_step: float, spectral_radius: float, output_step: float = 0.0,
                      discontinuous_iterations: int = 5, discontinuous_tolerance: float = 1.0) -> None:
        """Fixed-step generalized-alpha run; raise SolverError with the time reached if it fails."""
        from bridgetrain import interrupt

        if interrupt.stop_now():
            raise KeyboardInterrupt
        settings = dynamic_settings(end_time, time_step, spectral_radius, output_step, discontinuous_iterations,
                                    discontinuous_tolerance)
        printed: list[str] = []
        if self._recorded.sensors and not self._pre_step_installed:   # the record needs a pre-step call
            self._install_pre_step()
        self._install_post_newton()
        self._discontinuous_tolerance = float(discontinuous_tolerance)
        self._time_step = float(time_step)
        self._recorded.start()
        self._last_written = None
        try:
            with _captured_output() as printed:
                ok = self.mbs.SolveDynamic(settings)
        except Exception as exc:  # Exudyn raises plain exceptions from C++
            if self._interrupted:
                raise KeyboardInterrupt from None
            raise SolverError(f"dynamic solver failed: {exc}", self.time()) from None
        finally:
            self.messages += printed
            self._record_if_written()     # the last step's write
            self._recorded.stop()
        if self._interrupted:
            raise KeyboardInterrupt
        if not ok:
            raise SolverError("dynamic solver did not converge", self.time())

    def solver_statistics(self) -> dict:
        """Steps, Newton iterations, Jacobian updates and discontinuous iterations of the last run."""
        solver = self._dynamic_solver()
        if solver is None:
            return {}
        it = solver.it
        return {"steps": int(it.currentStepIndex), "newton_iterations": int(it.newtonStepsCount),
                "jacobian_updates": int(it.newtonJacobiCount),
                "discontinuous_iterations": int(it.discontinuousIterationsCount)}

    def linear_static(self, loads: np.ndarray) -> np.ndarray:
        """Displacements (n_ode2, m) from the reference configuration under the load columns
        ``loads`` (n_ode2, m) (generalised forces on the ODE2 coordinates), for the system
        linearised there with its constraints projected out: u = N^T K_r^-1 N f. One
        factorisation for every column (the influence line of a span: 3 N unit loads)."""
        from scipy.linalg import LinAlgError, cho_factor, cho_solve, lu_factor, lu_solve

        _M, K, _D, N = self.linearized_system()
        rhs = N @ loads if N.size else loads
        try:
            y = cho_solve(cho_factor(K), rhs)
        except LinAlgError:     # not positive definite (e.g. an elastic mechanism): LU
            y = lu_solve(lu_factor(K), rhs)
        return N.T @ y if N.size else y

    def linearized_system(self, project: bool = True):
        """(M, K, D, N) of the assembled system linearised at its initial configuration (Exudyn's
        ComputeLinearizedSystem, what it prints kept in ``messages``): projected into the null
        space N of the algebraic constraints (bearings), or with ``project`` False the ODE2
        matrices as they are (N empty)."""
        with _captured_output() as printed:
            out = self.mbs.ComputeLinearizedSystem(projectIntoConstraintNullspace=project,
                                                   returnConstraintJacobian=True, returnConstraintNullspace=project)
        self.messages += printed
        M, K, D = (np.asarray(x) for x in out[:3])
        return M, K, D, (np.asarray(out[4]) if project else np.zeros((0, 0)))

    def linearized_modes(self, damping: bool = False):
        """Undamped modes of the assembled system at its initial configuration.

        Returns (frequencies [Hz], mode shapes (n_ode2, n_modes)) of the system projected into
        the null space of its algebraic constraints (bearings): M_r, K_r from Exudyn's
        linearisation, mass-normalised, shapes mapped back to the ODE2 coordinates; with
        ``damping`` also each mode's modal damping phi^T D phi [1/s] (D the system's)."""
        from scipy.linalg import eigh

        M, K, D, N = self.linearized_system()
        w2, v = eigh(K, M)
        order = np.argsort(w2)
        w2, v = w2[order], v[:, order]
        shapes = N.T @ v if N.size else v
        freqs = np.sqrt(np.abs(w2)) / (2 * np.pi)
        if damping:
            return freqs, shapes, np.einsum("ik,ij,jk->k", v, D, v)
        return freqs, shapes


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


def dynamic_settings(end_time: float, time_step: float, spectral_radius: float, output_step: float,
                     discontinuous_iterations: int = 5, discontinuous_tolerance: float = 1.0):
    """Implicit generalized-alpha settings for a fixed-step run; ``discontinuous_iterations``:
    at most this many solutions of a step while contacts, stops and friction elements change
    state (Exudyn's default 5), until their post-Newton errors (forces [N]: for a contact
    that changed state |gap| times its stiffness) are below ``discontinuous_tolerance`` [N]
    (Exudyn's default 1 N)."""
    s = exu.SimulationSettings()
    _silence(s)
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ti = s.timeIntegration
    ti.endTime = float(end_time)
    ti.numberOfSteps = steps = max(1, int(round(end_time / time_step)))
    ti.generalizedAlpha.spectralRadius = float(spectral_radius)
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.useModifiedNewton = True
    ti.newton.relativeTolerance = 1e-6  # measured: deck and wheel peaks change < 1e-5 vs 1e-8, 30 % faster
    ti.newton.absoluteTolerance = 1e-2  # N; round-off floor of the span system is ~1e-3 N
    ti.adaptiveStep = False
    ti.discontinuous.useRecommendedStepSize = False
    ti.discontinuous.maxIterations = int(discontinuous_iterations)
    ti.discontinuous.iterationTolerance = float(discontinuous_tolerance)
    s.solution.sensors.writePeriod = sensor_period(end_time / steps, output_step)
    return s


def sensor_period(step: float, output_step: float) -> float:
    """Exudyn's sensor write period [s] for sampling every k-th step of length ``step`` [s], k
    the whole number of steps nearest ``output_step`` (0: every step). Exudyn writes a sensor at
    the first step at or after each multiple of the period, so a period of exactly k steps
    loses a sample whenever round-off puts the k-th step a hair before it (an end time that is
    not a whole number of steps: 0.8127 s at 1 ms sampled at 2 ms came out 2 and 3 ms apart);
    k steps less one millionth write at every k-th step for runs of up to 1e6 steps."""
    k = max(1, int(round(output_step / step))) if output_step > 0 else 1
    return k * step * (1.0 - 1e-6)
