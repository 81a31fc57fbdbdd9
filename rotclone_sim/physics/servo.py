"""Joint-space tracking through MuJoCo ``<position>`` actuators with velocity feedforward.

A position actuator applies ``kp (ctrl - q) - kv qdot``. Commanding
``ctrl = q_ref + (kv / kp) qdot_ref`` turns that into the PD law
``kp (q_ref - q) + kv (qdot_ref - qdot)``: it tracks a moving reference without the lag
``(kv / kp) qdot`` of a plain position command.
"""

from __future__ import annotations

import mujoco
import numpy as np


def feedforward_ctrl(
    model: mujoco.MjModel,
    q_ref: np.ndarray,
    qdot_ref: np.ndarray,
    actuators: slice | np.ndarray = slice(None),
) -> np.ndarray:
    """ctrl (n,) for position actuators ``actuators`` tracking q_ref, qdot_ref (n,) [rad, rad/s]."""
    kp = model.actuator_gainprm[actuators, 0]
    kv = -model.actuator_biasprm[actuators, 2]
    return np.asarray(q_ref) + kv / kp * np.asarray(qdot_ref)
