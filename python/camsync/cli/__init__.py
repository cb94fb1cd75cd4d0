"""The camsync command line: camsync sync, sync3d, track, convert, network, demo, experiments."""

from .common import EXIT_ERROR, EXIT_UNRELIABLE, EXIT_USAGE
from .main import main

__all__ = ["EXIT_ERROR", "EXIT_UNRELIABLE", "EXIT_USAGE", "main"]
