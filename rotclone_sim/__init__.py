"""rotclone_sim: a MuJoCo benchmark of rotating a cloned fork-pickup trajectory."""

__version__ = "0.1.0"
