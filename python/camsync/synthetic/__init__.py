"""Synthetic data with known truth: trajectories of the paper's setting (camsync.synthetic.scenes),
a camera against a logged 3D trajectory (camsync.synthetic.logged) and rendered videos of moving
objects (camsync.synthetic.video)."""

from .logged import LoggedScene, make_logged_cameras, make_logged_scene
from .scenes import Flight, MultiScene, NetworkScene, Scene, Sightings, make_multi_scene, make_network, make_scene
from .video import MovingObject, RenderedVideo, VideoCamera, VideoScene, render_pair, render_scene

__all__ = ["Flight", "LoggedScene", "MovingObject", "MultiScene", "NetworkScene", "RenderedVideo", "Scene", "Sightings", "VideoCamera", "VideoScene",
           "make_logged_cameras", "make_logged_scene", "make_multi_scene", "make_network", "make_scene", "render_pair", "render_scene"]
