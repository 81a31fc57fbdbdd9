"""The slice's material coordinates: the trilinear map of its node grid, both ways.

A MuJoCo trilinear flex places every point of its body by trilinear interpolation of the
node bodies of the grid cell it lies in. A material point is named by its normalised grid
coordinates ``u`` in [0, 1]^3 (x, y, z of the slice's node grid, the wrapper body's axes);
at rest it sits at ``lo + u * size``. ``SliceMaterial`` maps material points to where they
are now (``positions``, with the node weights kept for applying forces) and world points
back to the material they lie in (``locate``, Newton's method inside the cells), so a depth,
a channel or a cut can be kept in the flesh itself, resolved inside a cell, however the
slice bends or turns.

The rest shape is the cylinder inscribed in the grid: ``|xi_xy| <= R`` and ``|xi_z| <= t/2``
with ``xi = (u - 1/2) size``. Lengths in metres.
"""

from __future__ import annotations

import math

import mujoco
import numba
import numpy as np

from rotclone_sim.errors import SceneError

_CORNERS = np.array([(a, b, c) for a in (0, 1) for b in (0, 1) for c in (0, 1)])
"""The 8 corners of a cell, (8, 3), in the order of the weights."""
NEWTON_STEPS = 8
"""Newton iterations of ``locate`` (it stops earlier once a step moves less than 1e-12 of
the grid): from the rigid-fit guess the trilinear map converges in 2-4 for the strains of a
pickup (tested against ``positions``)."""


class SliceMaterial:
    """Material coordinates of one trilinear flex (``tomato.add_slice``).

    Args:
        model: the compiled model.
        data: its data after ``mj_forward`` with the slice at rest.
        flex_name: the flexcomp's name.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, flex_name: str = "slice"):
        flex = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_FLEX, flex_name)
        if flex < 0 or model.flex_interp[flex] != 1:
            raise SceneError(
                f"SliceMaterial: no trilinear flex {flex_name!r}; add the slice with "
                "tomato.add_slice"
            )
        first = model.flex_nodeadr[flex]
        self.nodes = model.flex_nodebodyid[first : first + model.flex_nodenum[flex]].copy()
        """(n_nodes,) body ids of the nodes, x-major (i, j, k) order."""
        self.cells = np.array(model.flex_cellnum[flex])
        self.shape = self.cells + 1
        dofs = model.body_dofnum[self.nodes]
        if np.any((dofs != 3) & (dofs != 0)):
            raise SceneError("SliceMaterial: slice nodes must have x, y, z slide joints")
        self._moving = np.flatnonzero(dofs == 3)
        """Nodes with slide joints: a refined grid pins the nodes of cells no vertex is in
        (MuJoCo gives them the wrapper body)."""
        wrapper = model.body_parentid[self.nodes[self._moving[0]]]
        self.R_rest = data.xmat[wrapper].reshape(3, 3).copy()
        """(3, 3) the grid's axes in the world (the wrapper's, which does not move)."""
        rest = model.flex_node0[first : first + model.flex_nodenum[flex]].copy()
        self._pinned_world = data.xpos[wrapper] + rest @ self.R_rest.T
        """(n_nodes, 3) where every node is at rest in the world (the pinned stay there)."""
        self.lo = rest.min(axis=0)
        self.size = rest.max(axis=0) - self.lo
        self.rest = rest
        """(n_nodes, 3) node positions at rest in the grid frame [m]."""
        self.radius = float(min(self.size[0], self.size[1]) / 2)
        """Rest radius of the slice [m]: the grid is the cylinder's bounding box."""
        self.half_thickness = float(self.size[2] / 2)
        self._strides = np.array([self.shape[1] * self.shape[2], self.shape[2], 1])
        self._rest_centred_t = np.ascontiguousarray((rest - rest.mean(axis=0)).T)
        self._rest_mean = rest.mean(axis=0)
        self._dofs = model.body_dofadr[self.nodes[self._moving]][:, None] + np.arange(3)
        every = len(self._moving) == len(self.nodes)
        self._node_rows = rows(self.nodes) if every else None
        """The nodes' rows of ``xpos`` when none is pinned (a slice where consecutive)."""
        self._dof_rows = rows(self._dofs.ravel()) if every else None
        """Their dofs, x, y, z of each, likewise."""

    def node_masses(self, model: mujoco.MjModel) -> np.ndarray:
        """(n_nodes,) the nodes' masses [kg]; a pinned node's is infinite."""
        mass = np.full(len(self.nodes), np.inf)
        mass[self._moving] = model.body_mass[self.nodes[self._moving]]
        return mass

    def node_positions(self, data: mujoco.MjData) -> np.ndarray:
        """(n_nodes, 3) world positions of the nodes now [m]."""
        if self._node_rows is not None:
            return data.xpos[self._node_rows].copy()
        positions = self._pinned_world.copy()
        positions[self._moving] = data.xpos[self.nodes[self._moving]]
        return positions

    def node_view(self, data: mujoco.MjData) -> np.ndarray | None:
        """(n_nodes, 3) the nodes' rows of ``data.xpos``, a view that follows the data, where
        none is pinned; else None (``node_positions`` places the pinned ones)."""
        return None if self._node_rows is None else data.xpos[self._node_rows]

    def node_velocities(self, data: mujoco.MjData) -> np.ndarray:
        """(n_nodes, 3) world velocities of the nodes now [m/s]."""
        return self.grid_velocities(data) @ self.R_rest.T

    def grid_velocities(self, data: mujoco.MjData) -> np.ndarray:
        """(n_nodes, 3) the nodes' velocities along the grid's axes now [m/s] (their slide
        joints' rates; 0 for a pinned node): a view of ``data.qvel`` where none is pinned."""
        if self._dof_rows is not None:
            return data.qvel[self._dof_rows].reshape(-1, 3)
        v = np.zeros((len(self.nodes), 3))
        v[self._moving] = data.qvel[self._dofs]
        return v

    def outside(self, points: np.ndarray, nodes: np.ndarray, margin: float) -> bool:
        """Whether every world point (n, 3) lies more than ``margin`` [m] outside the
        bounding box of the nodes (n_nodes, 3) along some world axis: then outside the
        flesh, which the trilinear map keeps within the nodes' hull."""
        return _outside_box(points, nodes, margin)

    def weights(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Cell corners and trilinear weights of material points.

        Args:
            u: (n, 3) material coordinates (outside [0, 1] extrapolates from the edge cell).

        Returns:
            idx (n, 8) node indices and w (n, 8) weights (rows sum to 1).
        """
        s = np.asarray(u, float) * self.cells
        cell = np.clip(np.floor(s).astype(int), 0, self.cells - 1)
        f = s - cell
        fw = np.where(_CORNERS[None], f[:, None, :], 1.0 - f[:, None, :])  # (n, 8, 3)
        idx = (cell[:, None, :] + _CORNERS[None]) @ self._strides
        return idx, fw.prod(axis=2)

    def positions(self, u: np.ndarray, nodes: np.ndarray) -> np.ndarray:
        """(n, 3) world positions of material points for node positions (n_nodes, 3)."""
        idx, w = self.weights(u)
        return np.einsum("nk,nkj->nj", w, nodes[idx])

    def rigid_fit(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The rigid motion carrying the rest grid closest to the nodes (Kabsch): R (3, 3)
        and t (3,) with ``world ~ R @ rest + t``."""
        return _kabsch(self._rest_centred_t, self._rest_mean, nodes)

    def locate(
        self,
        points: np.ndarray,
        nodes: np.ndarray,
        fit: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> np.ndarray:
        """Material coordinates (n, 3) of world points (n, 3) for node positions (n_nodes,
        3): Newton on the trilinear map from the rigid-fit guess (``fit``: that of
        ``rigid_fit(nodes)`` if the caller has it), extrapolated outside the grid. Rows
        that do not converge (a point far outside a strongly sheared edge cell) are NaN: no
        material lies there."""
        points = np.ascontiguousarray(np.atleast_2d(points), dtype=float)
        R, t = self.rigid_fit(nodes) if fit is None else fit
        return _locate(points, nodes, R, t, self.lo, self.size, self.cells, self._strides,
                       NEWTON_STEPS)  # fmt: skip

    def depth_bound(
        self, points: np.ndarray, nodes: np.ndarray, fit: tuple[np.ndarray, np.ndarray]
    ) -> np.ndarray:
        """(n,) an upper bound of ``depth(locate(points))`` [m] for world points (n, 3), with
        no Newton: the depth of their rigid-fit guess plus ``d``, the largest distance of a
        node from where the rigid fit ``fit`` puts it. Inside the grid the trilinear map
        is a convex combination of nodes and the rigid map reproduces it for the rest grid,
        so a point's material point lies within ``d`` (rest metric) of its guess; the depth
        is 1-Lipschitz there; and every point of positive depth lies inside the grid."""
        R, t = fit
        points = np.ascontiguousarray(np.atleast_2d(points), dtype=float)
        return _depth_bounds(points, nodes, self.rest, R, t, self.lo, self.size, self.radius,
                             self.half_thickness)  # fmt: skip

    def rest_point(self, u: np.ndarray) -> np.ndarray:
        """(n, 3) rest positions in the slice frame, origin at its centre [m]."""
        return (np.asarray(u) - 0.5) * self.size

    def depth(self, u: np.ndarray) -> np.ndarray:
        """(n,) how far inside the rest cylinder material points lie [m]: the smaller of
        the distances to the rim and to the nearer face; negative outside."""
        u = np.ascontiguousarray(np.atleast_2d(u), dtype=float)
        return _depths(u, self.size, self.radius, self.half_thickness)


def rows(ids: np.ndarray) -> slice | np.ndarray:
    """The rows ``ids`` (n,) of a MuJoCo array: a slice when they are consecutive (a view:
    read and written without a copy), else ``ids`` themselves."""
    ids = np.asarray(ids)
    if len(ids) and np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids))):
        return slice(int(ids[0]), int(ids[0]) + len(ids))
    return ids


@numba.njit(cache=True, error_model="numpy")
def _locate(points, nodes, R, t, lo, size, cells, strides, steps):
    """Newton on the trilinear map, one point at a time (see ``SliceMaterial.locate``),
    from the material point each would have if the slice were the rest grid moved by the
    rigid fit ``R``, ``t``: scalar arithmetic (no array per iteration), the 3 x 3 step by
    Cramer's rule."""
    guess = (np.dot(points - t, R) - lo) / size  # BLAS, as numpy's @
    n = points.shape[0]
    out = np.empty((n, 3))
    for p in range(n):
        u0, u1, u2 = guess[p, 0], guess[p, 1], guess[p, 2]
        step = np.inf
        for _ in range(steps):
            s0, s1, s2 = u0 * cells[0], u1 * cells[1], u2 * cells[2]
            c0 = min(max(int(np.floor(s0)), 0), cells[0] - 1)
            c1 = min(max(int(np.floor(s1)), 0), cells[1] - 1)
            c2 = min(max(int(np.floor(s2)), 0), cells[2] - 1)
            f0, f1, f2 = s0 - c0, s1 - c1, s2 - c2
            base = c0 * strides[0] + c1 * strides[1] + c2 * strides[2]
            r0 = r1 = r2 = 0.0  # the map at u, then its residual
            j00 = j01 = j02 = j10 = j11 = j12 = j20 = j21 = j22 = 0.0  # its Jacobian
            for k in range(8):
                i, j, h = k >> 2, (k >> 1) & 1, k & 1
                node = base + i * strides[0] + j * strides[1] + h * strides[2]
                wx = f0 if i else 1.0 - f0
                wy = f1 if j else 1.0 - f1
                wz = f2 if h else 1.0 - f2
                dx = (1.0 if i else -1.0) * wy * wz * cells[0]
                dy = (1.0 if j else -1.0) * wx * wz * cells[1]
                dz = (1.0 if h else -1.0) * wx * wy * cells[2]
                w = wx * wy * wz
                x0, x1, x2 = nodes[node, 0], nodes[node, 1], nodes[node, 2]
                r0 += w * x0
                r1 += w * x1
                r2 += w * x2
                j00 += dx * x0
                j01 += dy * x0
                j02 += dz * x0
                j10 += dx * x1
                j11 += dy * x1
                j12 += dz * x1
                j20 += dx * x2
                j21 += dy * x2
                j22 += dz * x2
            r0 -= points[p, 0]
            r1 -= points[p, 1]
            r2 -= points[p, 2]
            det = (
                j00 * (j11 * j22 - j12 * j21)
                - j01 * (j10 * j22 - j12 * j20)
                + j02 * (j10 * j21 - j11 * j20)
            )
            if det == 0.0:
                break
            d0 = (
                r0 * (j11 * j22 - j12 * j21)
                - j01 * (r1 * j22 - j12 * r2)
                + j02 * (r1 * j21 - j11 * r2)
            ) / det
            d1 = (
                j00 * (r1 * j22 - j12 * r2)
                - r0 * (j10 * j22 - j12 * j20)
                + j02 * (j10 * r2 - r1 * j20)
            ) / det
            d2 = (
                j00 * (j11 * r2 - r1 * j21)
                - j01 * (j10 * r2 - r1 * j20)
                + r0 * (j10 * j21 - j11 * j20)
            ) / det
            u0, u1, u2 = u0 - d0, u1 - d1, u2 - d2
            step = max(abs(d0), abs(d1), abs(d2))
            if step < 1e-12:
                break
        if step < 1e-9:
            out[p, 0], out[p, 1], out[p, 2] = u0, u1, u2
        else:
            out[p, 0] = out[p, 1] = out[p, 2] = np.nan
    return out


@numba.njit(cache=True, error_model="numpy")
def _depths(u, size, radius, half_thickness):
    """``SliceMaterial.depth`` of material points u (n, 3), one at a time (its numpy
    form, the rest point's distances to rim and face, is the test's oracle)."""
    out = np.empty(u.shape[0])
    for i in range(u.shape[0]):
        out[i] = _rest_depth(u[i, 0], u[i, 1], u[i, 2], size, radius, half_thickness)
    return out


@numba.njit(cache=True, inline="always")
def _rest_depth(u0, u1, u2, size, radius, half_thickness):
    """The depth [m] of the material point (u0, u1, u2) in the rest cylinder: the smaller
    of its distances to the rim and to the nearer face."""
    x, y, z = (u0 - 0.5) * size[0], (u1 - 0.5) * size[1], (u2 - 0.5) * size[2]
    return min(radius - math.hypot(x, y), half_thickness - abs(z))


@numba.njit(cache=True, error_model="numpy")
def _depth_bounds(points, nodes, rest, R, t, lo, size, radius, half_thickness):
    """``SliceMaterial.depth_bound`` in one pass (its numpy form is the test's oracle):
    (n,) the rest depth of each point's rigid-fit guess ``((p - t) @ R - lo) / size`` plus
    the largest node distance from the fit ``R @ rest + t``."""
    reach2 = 0.0
    for j in range(nodes.shape[0]):
        d2 = 0.0
        for a in range(3):
            fitted = t[a] + R[a, 0] * rest[j, 0] + R[a, 1] * rest[j, 1] + R[a, 2] * rest[j, 2]
            d2 += (nodes[j, a] - fitted) ** 2
        reach2 = max(reach2, d2)
    reach = math.sqrt(reach2)
    out = np.empty(points.shape[0])
    u = np.empty(3)
    for i in range(points.shape[0]):
        for a in range(3):
            rest_a = 0.0
            for b in range(3):
                rest_a += (points[i, b] - t[b]) * R[b, a]
            u[a] = (rest_a - lo[a]) / size[a]
        out[i] = _rest_depth(u[0], u[1], u[2], size, radius, half_thickness) + reach
    return out


@numba.njit(cache=True, error_model="numpy")
def _outside_box(points, nodes, margin):
    """``SliceMaterial.outside``: points (n, 3) each beyond the nodes' (N, 3) box plus
    ``margin`` [m] along some axis."""
    lo, hi = nodes[0].copy(), nodes[0].copy()
    for j in range(1, nodes.shape[0]):
        for a in range(3):
            lo[a], hi[a] = min(lo[a], nodes[j, a]), max(hi[a], nodes[j, a])
    for i in range(points.shape[0]):
        beyond = False
        for a in range(3):
            beyond = beyond or points[i, a] < lo[a] - margin or points[i, a] > hi[a] + margin
        if not beyond:
            return False
    return True


@numba.njit(cache=True, error_model="numpy")
def point_mean(points):
    """(3,) the mean of points (n, 3), summed in order."""
    mean = np.zeros(3)
    for i in range(points.shape[0]):
        for a in range(3):
            mean[a] += points[i, a]
    return mean / points.shape[0]


@numba.njit(cache=True, error_model="numpy")
def _kabsch(rest_centred_t, rest_mean, nodes):
    """The rigid motion R (3, 3), t (3,) best carrying the rest grid (centred:
    ``rest_centred_t`` (3, N), its mean ``rest_mean`` (3,)) onto the nodes (N, 3): R by
    the SVD of their covariance, a reflection turned into a rotation."""
    mean = point_mean(nodes)
    H = np.zeros((3, 3))
    for i in range(nodes.shape[0]):
        for a in range(3):
            for b in range(3):
                H[a, b] += rest_centred_t[a, i] * (nodes[i, b] - mean[b])
    U, _, Vt = np.linalg.svd(H)
    D = np.eye(3)
    if np.linalg.det(Vt.T @ U.T) < 0.0:
        D[2, 2] = -1.0
    R = Vt.T @ D @ U.T
    return R, mean - np.dot(R, rest_mean)  # BLAS, as numpy's @
