"""Package data: scenes, meshes, demos, baselines (read through importlib.resources)."""
