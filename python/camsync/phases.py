"""Phases of a run, logged with their elapsed time (the logger "camsync"; the CLI shows INFO on
standard error, DEBUG with -v, nothing with -q)."""

from __future__ import annotations

import logging
import sys
import time
from contextlib import contextmanager

log = logging.getLogger("camsync")
stage_log = logging.getLogger("camsync.stage")  # the stages inside one synchronization


@contextmanager
def phase(name: str, detail=None):
    """Logs "name ..." (DEBUG) on entry and "name: done in X s[, detail()]" (INFO) on exit."""
    stage_log.debug("%s ...", name)
    start = time.perf_counter()
    yield
    extra = "" if detail is None else f", {detail()}"
    stage_log.info("%s: done in %.2f s%s", name, time.perf_counter() - start, extra)


class _StandardError(logging.StreamHandler):
    """A handler on whatever sys.stderr is when a record comes (a test runner swaps it)."""

    @property
    def stream(self):
        return sys.stderr

    @stream.setter
    def stream(self, value):
        pass


def configure(quiet: bool, verbose: bool, stages: bool = True) -> None:
    """The CLI's logging: one line per phase on standard error; stages=False keeps the stages of
    each synchronization for -v (a network prints one line per pair instead)."""
    level = logging.WARNING if quiet else logging.DEBUG if verbose else logging.INFO
    handler = _StandardError()
    handler.setFormatter(logging.Formatter("camsync: %(message)s"))
    log.handlers[:] = [handler]
    log.setLevel(level)
    log.propagate = False
    stage_log.setLevel(logging.NOTSET if stages or verbose else logging.WARNING)
