"""Tracks of moving points, camera 2's interpolated trajectory, correspondences, clocks."""

from .container import Tracks, one_object

__all__ = ["Tracks", "one_object"]
