"""Where a result comes from: the hash of a config, a demo file's identity, and the
environment a session ran in (versions, git sha, CPU, host); imports nothing of the
package's subpackages."""

from __future__ import annotations

import hashlib
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

from rotclone_sim.constants import ASSETS_DIR, DATA_ROOT, VERSION


def config_hash(identity: dict) -> str:
    """Short hash of a config identity (e.g. ``SweepConfig.identity``), stored in every row."""
    return hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()[:16]


def demo_identity(path: Path) -> tuple[str, str]:
    """A demo file's name in a manifest (relative to ``assets/`` when shipped, e.g.
    'demos/niryo_tomato_pickup.csv', the same in a checkout and a wheel; else absolute) and
    the sha256 of the file and its JSON sidecar."""
    demo, data = Path(path).resolve(), ASSETS_DIR.resolve()
    h = hashlib.sha256(demo.read_bytes())
    sidecar = demo.with_suffix(".json")
    if sidecar.exists():
        h.update(sidecar.read_bytes())
    name = str(demo.relative_to(data) if demo.is_relative_to(data) else demo)
    return name, h.hexdigest()


def environment(**extra: object) -> dict:
    """Versions, git sha (None outside a git checkout, e.g. a wheel install), CPU, host,
    and the ``extra`` items the caller adds."""
    from importlib.metadata import PackageNotFoundError, version

    import mujoco
    import numpy

    try:
        mink = version("mink")  # mink has no __version__
    except PackageNotFoundError:
        mink = None
    try:
        git = ["git", "rev-parse", "HEAD"]
        sha = subprocess.run(git, cwd=DATA_ROOT, text=True, capture_output=True, check=False)
        git_sha = sha.stdout.strip() or None
    except OSError:
        git_sha = None
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "python": sys.version.split()[0],
        "mujoco": mujoco.__version__,
        "numpy": numpy.__version__,
        "mink": mink,
        "rotclone_sim": VERSION,
        "git_sha": git_sha,
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "host": platform.node(),
        **extra,
    }
