"""The tomato slice texture: a transverse cut drawn with numpy (``make assets``).

The picture is the slice seen from above, the disc filling the square: a thin red skin at
the rim, the red-orange outer wall (pericarp) with a ring of pale vascular dots, a paler
core (columella), and ``LOCULES`` seed chambers between radial walls (septa), each filled
with yellow-green gel and a double row of seeds along the core. Every figure is a fraction
of the slice radius; the pattern has ``LOCULES``-fold symmetry, with a seeded jitter of the
seeds and a faint mottle so it does not look stamped. Deterministic: the same numpy gives
the same pixels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rotclone_sim.writer import atomic_path

SIZE = 512
"""Texture side [px]; the slice disc spans it (radius 1 = SIZE / 2 px)."""
LOCULES = 4
"""Seed chambers (a salad tomato has 3-5)."""

SKIN = np.array([0.62, 0.05, 0.04])
PERICARP = np.array([0.88, 0.22, 0.12])
COLUMELLA = np.array([0.95, 0.52, 0.36])
GEL = np.array([0.78, 0.64, 0.26])
SEED = np.array([0.96, 0.90, 0.62])
SEED_RIM = np.array([0.70, 0.60, 0.28])

SKIN_WIDTH = 0.035
"""Skin thickness (fraction of the slice radius)."""
LOCULE_INNER, LOCULE_OUTER = 0.24, 0.74
"""Radii between which the seed chambers lie: the core inside, the outer wall outside."""
SEPTUM_WIDTH = 0.13
"""Full width of a radial wall between two chambers."""
CORNER = 0.08
"""Rounding of the chambers' corners (soft-min length)."""


def _smooth(edge0: float, edge1: float, x: np.ndarray) -> np.ndarray:
    """0 below edge0, 1 above edge1, a smoothstep between (edge0 > edge1 flips it)."""
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _blend(image: np.ndarray, color: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    return image * (1.0 - alpha[..., None]) + color * alpha[..., None]


def _mottle(rng: np.random.Generator, n: int, cells: int) -> np.ndarray:
    """(n, n) smooth noise in [-1, 1]: a ``cells`` x ``cells`` random grid, bilinearly
    interpolated (periodic, so it has no seam)."""
    grid = rng.uniform(-1.0, 1.0, (cells, cells))
    u = np.arange(n) * cells / n
    i0 = np.floor(u).astype(int)
    f = u - i0
    i1 = (i0 + 1) % cells
    rows = grid[i0] * (1 - f)[:, None] + grid[i1] * f[:, None]
    return rows[:, i0] * (1 - f)[None, :] + rows[:, i1] * f[None, :]


def _chamber_distance(r: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Signed distance (slice radii) into the nearest seed chamber: > 0 inside.

    A chamber is the ring sector between ``LOCULE_INNER`` and ``LOCULE_OUTER`` less half a
    septum on each side; the three distances are soft-minned, which rounds its corners.
    """
    sector = 2.0 * np.pi / LOCULES
    phi = np.mod(theta, sector) - sector / 2  # angle from the chamber's centre line
    to_septum = r * np.sin(sector / 2 - np.abs(phi)) - SEPTUM_WIDTH / 2
    d = np.stack([r - LOCULE_INNER, LOCULE_OUTER - r, to_septum])
    return -CORNER * np.log(np.exp(-d / CORNER).sum(axis=0))


def _seeds(rng: np.random.Generator) -> list[tuple[float, float, float, float]]:
    """Seeds as (x, y, angle, scale) in slice radii: two rows per chamber along its inner
    wall (the placenta), jittered."""
    seeds = []
    sector = 2.0 * np.pi / LOCULES
    for k in range(LOCULES):
        centre = (k + 0.5) * sector
        for radius, count in ((LOCULE_INNER + 0.10, 4), (LOCULE_INNER + 0.22, 5)):
            half = 0.5 * sector - (SEPTUM_WIDTH / 2 + 0.09) / radius
            for a in np.linspace(centre - half, centre + half, count):
                a = a + rng.normal(0.0, 0.04)
                rr = radius + rng.normal(0.0, 0.015)
                seeds.append(
                    (
                        rr * np.cos(a),
                        rr * np.sin(a),
                        a + rng.normal(0.0, 0.4),
                        rng.uniform(0.9, 1.1),
                    )
                )
    return seeds


def slice_texture(size: int = SIZE, seed: int = 3) -> np.ndarray:
    """The slice texture (size, size, 3) uint8; the disc of radius 1 fills the square."""
    rng = np.random.default_rng(seed)
    px = 2.0 / size
    c = (np.arange(size) + 0.5) * px - 1.0
    x, y = np.meshgrid(c, -c)
    r, theta = np.hypot(x, y), np.arctan2(y, x)

    image = np.broadcast_to(PERICARP, (size, size, 3)).copy()
    # The core, paler towards the middle, and the septa a shade paler than the wall.
    image = _blend(image, COLUMELLA, 0.85 * _smooth(LOCULE_INNER + 0.02, 0.05, r))
    chamber = _chamber_distance(r, theta)
    walls = _smooth(0.0, -0.04, chamber) * _smooth(LOCULE_OUTER + 0.02, LOCULE_OUTER - 0.04, r)
    image = _blend(image, COLUMELLA, 0.35 * walls * _smooth(LOCULE_INNER, LOCULE_INNER + 0.05, r))
    # Vascular dots: a ring of pale points in the outer wall.
    dots = np.zeros((size, size))
    for a in np.linspace(0.0, 2.0 * np.pi, 28, endpoint=False) + rng.normal(0.0, 0.03, 28):
        d = np.hypot(x - 0.86 * np.cos(a), y - 0.86 * np.sin(a))
        dots = np.maximum(dots, _smooth(0.018, 0.008, d))
    image = _blend(image, COLUMELLA, 0.6 * dots)

    # Gel in the chambers: a pale rim where it meets the wall, yellow-green inside.
    image = _blend(image, np.array([0.97, 0.62, 0.40]), _smooth(-0.012, 0.0, chamber))
    image = _blend(image, GEL, 0.85 * _smooth(0.0, 0.04, chamber))
    image = _blend(image, np.array([0.70, 0.70, 0.30]), 0.6 * _smooth(0.04, 0.14, chamber))

    # Seeds: ellipses 0.09 x 0.055 radii (about 3 x 2 mm on a 66 mm slice), a darker rim.
    for sx, sy, angle, scale in _seeds(rng):
        dx, dy = x - sx, y - sy
        along = dx * np.cos(angle) + dy * np.sin(angle)
        across = -dx * np.sin(angle) + dy * np.cos(angle)
        e = np.hypot(along / (0.045 * scale), across / (0.0275 * scale))
        image = _blend(image, SEED_RIM, _smooth(1.15, 0.95, e))
        image = _blend(image, SEED, _smooth(0.85, 0.65, e))

    # A faint mottle, the skin at the rim (and outside the disc: the slice's side).
    image *= 1.0 + 0.05 * _mottle(rng, size, 16)[..., None]
    image = _blend(image, SKIN * 1.25, _smooth(1.0 - SKIN_WIDTH - 0.03, 1.0 - SKIN_WIDTH, r))
    image = _blend(image, SKIN, _smooth(1.0 - SKIN_WIDTH, 1.0 - SKIN_WIDTH + px, r))
    return np.round(255 * np.clip(image, 0.0, 1.0)).astype(np.uint8)


def write_textures(texture_dir: Path) -> list[Path]:
    """Write ``tomato_slice.png`` under ``texture_dir``; returns the paths written."""
    import imageio.v3 as iio

    path = Path(texture_dir) / "tomato_slice.png"
    with atomic_path(path) as tmp:
        iio.imwrite(tmp, slice_texture())
    return [path]
