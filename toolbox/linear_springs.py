"""Fixed 6-DOF spring-dampers between rigid-body frames as one sparse linear element: the
span's links and its mass-proportional dampers (models/span.py builds them with
``small_rotations=True``).

Each acts with its law linearised at the reference configuration (every node at its
reference position, identity rotation; the two frames of a spring-damper at one point there):

    w_k = C_k q = (u_b + theta_b x l_b - u_a - theta_a x l_a,  theta_b - theta_a)      (6,)
    f_k = K_k w_k + D_k C_k q_t        (force [N], torque [N m], reference axes)

(u, theta: translation [m] and Tait-Bryan angles [rad] of the nodes of bodies a and b, l the
frames' local points [m]), and on the coordinates as -C_k^T f_k. The system gets the constant
sparse K = sum_k C_k^T K_k C_k and D = sum_k C_k^T D_k C_k (Exudyn ObjectGenericODE2, one item).

Against Exudyn's ObjectConnectorRigidBodySpringDamper (force in frame-0 axes as they rotate,
Tait-Bryan angles of the relative rotation, arms A l): equal to first order in the rotations.
Left out is what is second order, and with it the geometric stiffness of a preloaded
connection: the turning of its force with frame 0, the moment of its force about a turned arm
(P-delta), the arms' shortening, which the connector turns into an axial force. For the span's
links this is below 1e-5 of their stiffness (shear 1.5 MN on a 0.8 m arm against EI/d ~ 1e11
N m/rad; the dead-load moment against GJ/d: 1e-3), and the exact connector's axial force of
2.9 kN under dead load at the default span's bearings (its arms' shortening) is not there, as
in beam theory. Not for the vehicles' suspension: a preloaded spring under a high body is a
P-delta problem (measured: a 40 t body on a spring 1.5 m below its COG rocks at +0.4 %, the
coupled pair of wagons' longitudinal mode +2.3 %, the EN deck acceleration of the regression
case traction-2 +14 %); those stay Exudyn connectors.

Why one item (issue 29): each connector item costs Exudyn 0.7 us per residual and 5.7 us per
Jacobian; one sparse matrix-vector product for all of them costs less (R1's solve 12 % less
for the span's 41; bench/bench_performance.py). Pure numpy/scipy: toolbox/system.py builds
the item.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse


@dataclass
class FrameOnNode:
    """A body frame as the linear law sees it: the body's node (None: the ground), the frame's
    local point [m] in body axes and its reference position [m] (global)."""

    node: int | None
    local: np.ndarray
    reference: np.ndarray


def _arm_block(local: np.ndarray) -> np.ndarray:
    """(6, 6) B with (displacement, rotation) of a frame = B (u, theta) of its node for small
    rotations: displacement u + theta x l = u - [l]x theta."""
    x, y, z = (float(c) for c in local)
    b = np.eye(6)
    b[0:3, 3:6] = -np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return b


class LinearSprings:
    """The table of linear spring-dampers of a system (module docstring): each has two frames
    (FrameOnNode) and its stiffness K and damping D (6, 6) [N/m, N/rad, N m/m, N m/rad and per
    second]; ``index`` is its position in the table."""

    def __init__(self):
        self.frames: list[tuple[FrameOnNode, FrameOnNode]] = []
        self.stiffness: list[np.ndarray] = []
        self.damping: list[np.ndarray] = []
        self.maps = None            # (C, K C, D C) over the ODE2 vector, made by ``operators``
        self._forces_of = None      # (q, v, forces of all) of the last ``forces`` call

    def __len__(self) -> int:
        return len(self.frames)

    def add(self, frame0: FrameOnNode, frame1: FrameOnNode, stiffness, damping) -> int:
        """A spring-damper between two frames at one reference point (within 1e-9 m); its index."""
        gap = float(np.linalg.norm(np.subtract(frame1.reference, frame0.reference)))
        if gap > 1e-9:
            raise ValueError(f"a linear spring-damper's frames are {gap:.3g} m apart at the reference "
                             "configuration (they must coincide; use a connector for a spring of finite length)")
        self.frames.append((frame0, frame1))
        self.stiffness.append(np.array(stiffness, dtype=float).reshape(6, 6))
        self.damping.append(np.array(damping, dtype=float).reshape(6, 6))
        self.maps = self._forces_of = None
        return len(self.frames) - 1

    def set_matrices(self, index: int, stiffness=None, damping=None) -> None:
        """New K and/or D (6, 6) of spring-damper ``index``."""
        if stiffness is not None:
            self.stiffness[index] = np.array(stiffness, dtype=float).reshape(6, 6)
        if damping is not None:
            self.damping[index] = np.array(damping, dtype=float).reshape(6, 6)
        self.maps = self._forces_of = None

    def nodes(self) -> list[int]:
        """The nodes the spring-dampers act on, in order of first use."""
        seen: dict[int, None] = {}
        for pair in self.frames:
            for f in pair:
                if f.node is not None:
                    seen.setdefault(int(f.node), None)
        return list(seen)

    def coupling(self, column_of: dict[int, int], size: int) -> sparse.csr_matrix:
        """C (6 n_springs, size): every spring-damper's w_k = C_k q over a coordinate vector in
        which node n's six coordinates start at ``column_of[n]``."""
        rows, cols, vals = [], [], []
        for k, pair in enumerate(self.frames):
            for frame, sign in zip(pair, (-1.0, 1.0)):
                if frame.node is None:
                    continue
                b = sign * _arm_block(frame.local)
                r, c = np.nonzero(b)
                rows.append(6 * k + r)
                cols.append(column_of[int(frame.node)] + c)
                vals.append(b[r, c])
        if not rows:
            return sparse.csr_matrix((6 * len(self.frames), size))
        return sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                                 shape=(6 * len(self.frames), size))

    def block_matrices(self) -> tuple[sparse.csr_matrix, sparse.csr_matrix]:
        """(blockdiag K_k, blockdiag D_k) (6 n_springs, 6 n_springs)."""
        return sparse.block_diag(self.stiffness, format="csr"), sparse.block_diag(self.damping, format="csr")

    def system_matrices(self) -> tuple[list[int], sparse.csr_matrix, sparse.csr_matrix]:
        """(nodes, K, D): the stiffness and damping (6 n_nodes, 6 n_nodes) over the nodes'
        coordinates in the order of ``nodes`` (six per node), K = C^T blockdiag(K_k) C."""
        nodes = self.nodes()
        c = self.coupling({n: 6 * i for i, n in enumerate(nodes)}, 6 * len(nodes))
        kb, db = self.block_matrices()
        k, d = (c.T @ kb @ c).tocsr(), (c.T @ db @ c).tocsr()
        k.eliminate_zeros()
        d.eliminate_zeros()
        return nodes, k, d

    def operators(self, index_of_node: dict[int, int], n_ode2: int):
        """(C, K C, D C) over the system's ODE2 vector (node n's coordinates from
        ``index_of_node[n]``), kept until the table changes."""
        if self.maps is None:
            c = self.coupling(index_of_node, n_ode2)
            kb, db = self.block_matrices()
            self.maps = (c, (kb @ c).tocsr(), (db @ c).tocsr())
        return self.maps

    def forces(self, indices, q, v, index_of_node: dict[int, int]) -> np.ndarray:
        """(n, len(indices), 6) force [N] and torque [N m] f_k = K_k C_k q + D_k C_k q_t of the
        spring-dampers ``indices`` at the states q, v (n, n_ode2); every spring-damper's is
        computed once per pair of state arrays (a history's outputs ask for each in turn)."""
        q, v = np.atleast_2d(q), np.atleast_2d(v)
        cached = self._forces_of
        if cached is None or cached[0] is not q or cached[1] is not v:
            _c, kc, dc = self.operators(index_of_node, q.shape[1])
            every = np.ascontiguousarray((kc @ np.ascontiguousarray(q.T) + dc @ np.ascontiguousarray(v.T)).T)
            cached = self._forces_of = (q, v, every.reshape(q.shape[0], len(self), 6))
        return cached[2][:, np.asarray(indices, dtype=int), :]
