"""Visual mesh of the dinner fork, in the fork mount frame F (see ``rotclone_sim.models.fork``)."""

from __future__ import annotations

import numpy as np
import trimesh

from rotclone_sim.authoring.meshes.shapes import capsule_between, rounded_box, union
from rotclone_sim.models import fork
from rotclone_sim.transforms import make_transform


def fork_mesh() -> trimesh.Trimesh:
    """Handle (flat, tapering to the neck), a palm and four round-ended tines [m]."""
    handle = rounded_box([0.013, 0.004, fork.HANDLE_LENGTH - 0.01], 0.0015)
    handle.apply_translation([0, 0, (fork.HANDLE_LENGTH + 0.01) / 2 - 0.005])
    R = fork.R_MOUNT_TIP
    palm = rounded_box([0.022, 0.003, 0.010], 0.001)
    palm.apply_transform(make_transform(R, fork.BEND_POINT_F + 0.003 * R[:, 2]))
    tines = []
    for x in fork.TINE_OFFSETS:
        root = fork.BEND_POINT_F + np.array([x, 0.0, 0.0])
        tip = root + (fork.TINE_LENGTH - fork.TINE_RADIUS) * R[:, 2]
        tines.append(capsule_between(root, tip, fork.TINE_RADIUS, sections=12))
    return union([handle, palm, *tines])
