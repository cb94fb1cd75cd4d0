"""Tracks of moving points, camera 2's interpolated track curves, correspondences, clocks."""

from .container import Tracks, one_object

__all__ = ["Tracks", "one_object"]
