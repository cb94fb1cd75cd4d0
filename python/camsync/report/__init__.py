"""Reports a person can look at: DIR/report.html with PNG figures beside it (opens offline)."""

import matplotlib

matplotlib.use("Agg")  # before any part imports pyplot: reports are files, never windows

from .log3d import write_sync3d_report  # noqa: E402
from .network import write_network_report  # noqa: E402
from .pair import write_sync_report  # noqa: E402
from .tracking import write_tracking_report  # noqa: E402

__all__ = ["write_network_report", "write_sync3d_report", "write_sync_report", "write_tracking_report"]
