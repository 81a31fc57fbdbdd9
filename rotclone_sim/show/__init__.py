"""What people look at: offscreen frames and videos, figures, stills."""

from __future__ import annotations

from rotclone_sim.show.render import FrameRenderer, PickupFilm, write_image, write_video

__all__ = ["FrameRenderer", "PickupFilm", "write_image", "write_video"]
