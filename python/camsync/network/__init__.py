"""Networks of cameras: the pairs to synchronize, run in parallel, and one timeline from
their links."""

from .result import NetworkResult
from .run import synchronize_network

__all__ = ["NetworkResult", "synchronize_network"]
