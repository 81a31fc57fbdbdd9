"""Text pieces of the MJCF files the project writes from published arm figures
(``models.ur_mjcf``, ``models.panda_mjcf``): numbers written exactly, and the contact,
actuator and keyframe sections that close an arm-only model."""

from __future__ import annotations

from collections.abc import Iterable, Sequence


def numbers(values: Iterable[float]) -> str:
    """Space-separated shortest round-trip floats (exact in the file; -0.0 written 0.0)."""
    return " ".join(repr(float(v) + 0.0) for v in values)


def arm_tail(
    base: str, on_base: Sequence[str], why: str, actuators: Sequence[str], home: Sequence[float]
) -> str:
    """The end of an arm-only MJCF after ``</worldbody>``: contacts of the bodies
    ``on_base`` with the world-welded body ``base`` excluded (``why``: a comment line saying
    why), the actuator lines, the ``home`` keyframe (qpos and ctrl) [rad], ``</mujoco>``."""
    excludes = "\n".join(f'    <exclude body1="{base}" body2="{b}"/>' for b in on_base)
    return f"""  <contact>
    <!-- The base is welded to the world, so MuJoCo's parent-child filter does not apply to
         it; {why} -->
{excludes}
  </contact>

  <actuator>
{chr(10).join(actuators)}
  </actuator>

  <keyframe>
    <key name="home" qpos="{numbers(home)}" ctrl="{numbers(home)}"/>
  </keyframe>
</mujoco>
"""
