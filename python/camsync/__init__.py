"""camsync: two-view geometry of unsynchronized cameras.

Given videos (camsync.video) or 2D trajectories of moving points seen by two cameras, camsync
estimates the time shift beta (and time scale rho) between the streams together with the
fundamental matrix F or the homography H. Camera 1 samples at integer frames i, camera 2 at frames
j; the clocks are related by j = rho * i + beta, beta in frames of camera 2, and in seconds by
t2 = time2 + rate * (t1 - time1) about a reference instant inside the data, where offset_seconds =
time2 - time1. See docs/CONVENTIONS.md.
"""

from importlib.metadata import PackageNotFoundError, version

from . import synthetic, video
from .audio import audio_offset
from .geometry import solvers
from .geometry.camera import Camera
from .geometry.robust import Estimate, EstimateOptions, estimate
from .log3d.options import Sync3DOptions
from .log3d.result3d import Sync3DResult
from .log3d.sync3d import synchronize_3d
from .log3d.trajectory3d import Trajectory3D, read_trajectory
from .network.options import NetworkOptions
from .network.result import NetworkResult
from .network.run import synchronize_network
from .pair.options import SearchOptions, SyncOptions, WalkOptions
from .pair.sync import SyncResult, synchronize
from .tracks.container import Tracks

try:
    __version__ = version("camsync")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0"

__all__ = ["Camera", "Estimate", "EstimateOptions", "NetworkOptions", "NetworkResult", "synchronize_network", "Sync3DResult", "Sync3DOptions", "SyncResult", "SyncOptions",
           "WalkOptions", "SearchOptions", "Tracks", "Trajectory3D", "estimate", "solvers", "read_trajectory",
           "synchronize", "synchronize_3d", "audio_offset", "synthetic", "video", "__version__"]
