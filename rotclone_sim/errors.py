"""The project's exceptions: one base class, one subclass per kind of bad input."""

from __future__ import annotations


class RotcloneError(Exception):
    """Base of every error caused by user input; the CLI prints it in one line, exits 2."""


class DemoError(RotcloneError):
    """A demonstration file is malformed (the message names file, row, field and fix)."""


class SceneError(RotcloneError):
    """A scene or model cannot be built from the given parameters."""


class ConfigError(RotcloneError):
    """A configuration value (CLI flag, sweep config, preset name) is invalid."""


class RenderError(RotcloneError):
    """No offscreen OpenGL backend (EGL or OSMesa) could be started."""


class OutputError(RotcloneError):
    """A result cannot be written: the disk is full, a symbolic link or a special file is in
    its place, or its folder cannot be written (the message names the file and the bytes)."""
