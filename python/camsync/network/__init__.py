"""Networks of cameras: the pairs to synchronize, run in parallel, and one timeline from
their links."""

from .options import NetworkOptions
from .result import NetworkResult
from .run import synchronize_network

__all__ = ["NetworkOptions", "NetworkResult", "synchronize_network"]
