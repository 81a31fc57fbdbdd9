"""The links' damping (physics model 6): each slice node that links hold is damped against
the tines as MuJoCo's dof damping of the node, which the discrete integrator applies
implicitly (stable at any rate), plus the explicit force ``c v_tine`` that makes it act on
the node's velocity relative to the tines (the tines' velocity does not depend on the
node's). It obeys the grip as the springs do: along the tine the damping saturates at the
grip of the links on the node (viscous while the flesh creeps along a tine, the grip while
it slides: ``skewer_links.saturated_rate``), and each link's spring keeps spring and damping
together within its grip (``skewer_links.link_bounds``, from ``force``: the damping at the
last step). The per-step arithmetic is compiled (``skewer_links.damping_forces``, which the
skewer's ``skewer_links.link_step`` calls beside the springs; ``set`` writes its rates).
The skewer owns the slice nodes' dof damping: the flexcomp gives them none, and a model
reused for another run starts from none again.
"""

from __future__ import annotations

import mujoco
import numpy as np

from rotclone_sim.physics.slice_material import SliceMaterial, rows

LINK_DAMPING_RATIO = 1.0
"""Damping of the links on a node as a fraction of its critical rate, ``2 sqrt(K m)`` for the
stiffness ``K`` its links put on it (``skewer_links.node_damping``), against the tines.
Critical: the least at which a held node does not overshoot; not a measured figure
(facts.md gives no viscosity of the flesh around a tine). It is MuJoCo's dof damping of the
node, which the discrete integrator applies implicitly, so any rate is stable; along the
tine it saturates at the grip, and the springs keep spring and damping within the grip, so
sliding flesh feels the grip, not the grip and a viscosity (unsaturated, the damping alone
carried 0.32 N on a sliding 12 mm slice whose channels' grip was 0.19 N, and held the ripe
slice on the rig's 1.25 mm tilt that its grip lets go). Damped explicitly, a node at
the stiffness limit rings past 0.75 of critical, and at that bound the slice's own motion
along the tines stayed underdamped (+-0.2-0.3 W in the summed link force) and slid the firm
slice off a 45 deg turn the static grip holds (measured, model 6's explicit damping)."""


class LinkDamping:
    """The slice nodes' dof damping against the tines.

    Args:
        model: the scene (its ``dof_damping`` of the slice nodes is written each step).
        material: the slice's ``SliceMaterial``.
        node_mass: (n_nodes,) node masses [kg], inf for a pinned node.
    """

    def __init__(self, model: mujoco.MjModel, material: SliceMaterial, node_mass: np.ndarray):
        self._model, self._material = model, material
        self._moving = np.isfinite(node_mass)
        self._dofs = model.body_dofadr[material.nodes[self._moving]][:, None] + np.arange(3)
        at = rows(self._dofs.ravel())
        every = isinstance(at, slice) and len(self._dofs) == len(material.nodes)
        self._every = model.dof_damping[at].reshape(-1, 3) if every else None
        """(n_nodes, 3) a view of the nodes' dof damping where none is pinned and their
        dofs are consecutive (written in place), else None."""
        self.force = np.zeros((len(material.nodes), 3))
        """(n_nodes, 3) the damping on each node at the last step's velocities [N] (MuJoCo
        applies it implicitly; this is its explicit estimate, for the accounts)."""
        self.off()

    @property
    def dofs(self) -> np.ndarray:
        """(moving nodes, 3) the dofs whose damping this owns."""
        return self._dofs

    def off(self) -> None:
        """No damping (no links)."""
        self._model.dof_damping[self._dofs] = 0.0
        self.force = np.zeros((len(self._material.nodes), 3))

    def set(self, rate: np.ndarray, force: np.ndarray) -> None:
        """Damp each node at ``rate`` (n_nodes,) [N s/m] from the next step on (its dof
        damping), ``force`` (n_nodes, 3) [N] the damping at this step's velocities
        (``skewer_links.damping_forces``, through ``link_step``)."""
        if self._every is not None:
            self._every[:] = rate[:, None]
        else:
            self._model.dof_damping[self._dofs] = rate[self._moving, None]
        self.force = force
