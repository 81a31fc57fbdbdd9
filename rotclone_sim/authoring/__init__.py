"""What the make targets regenerate: the scripted demo takes and the procedural meshes."""

from __future__ import annotations
