"""Synthetic data with known truth: trajectories of the paper's setting (camsync.synthetic.scenes)
and rendered videos of moving objects (camsync.synthetic.video)."""

from .scenes import MultiScene, NetworkScene, Scene, make_multi_scene, make_network, make_scene
from .video import MovingObject, RenderedVideo, VideoCamera, VideoScene, render_pair, render_scene

__all__ = ["MovingObject", "MultiScene", "NetworkScene", "RenderedVideo", "Scene", "VideoCamera", "VideoScene",
           "make_multi_scene", "make_network", "make_scene", "render_pair", "render_scene"]
