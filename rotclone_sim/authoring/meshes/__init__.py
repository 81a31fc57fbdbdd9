"""Procedural meshes (trimesh) of the arms and the fork; ``write_meshes`` makes assets/."""

from __future__ import annotations

from pathlib import Path

import trimesh

from rotclone_sim.writer import atomic_path


def all_meshes() -> dict[str, trimesh.Trimesh]:
    """Relative file path under ``assets/meshes`` -> mesh."""
    from rotclone_sim.authoring.meshes.fork import fork_mesh
    from rotclone_sim.authoring.meshes.niryo_one import niryo_one_meshes
    from rotclone_sim.authoring.meshes.ur5 import ur5_meshes

    meshes = {f"ur5/{stem}.stl": mesh for stem, mesh in ur5_meshes().items()}
    meshes["fork.stl"] = fork_mesh()
    meshes.update({f"niryo_one/{stem}.stl": m for stem, m in niryo_one_meshes().items()})
    return meshes


def write_meshes(mesh_dir: Path) -> list[Path]:
    """Write every mesh as binary STL under ``mesh_dir``; returns the paths written."""
    written = []
    for rel, mesh in all_meshes().items():
        path = Path(mesh_dir) / rel
        with atomic_path(path) as tmp:
            mesh.export(tmp)
        written.append(path)
    return written
