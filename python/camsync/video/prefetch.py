"""Frames decoded on a thread of their own while the caller detects in the ones before: FFmpeg and
OpenCV both release the GIL, so the two overlap on two cores, and a bounded queue keeps memory
bounded whatever the video's length."""

from __future__ import annotations

import queue
import threading
from collections.abc import Iterator

AHEAD = 4  # items decoded ahead of the consumer at most
_END = object()


class _Failed:
    def __init__(self, error: BaseException):
        self.error = error


def prefetched(items: Iterator, ahead: int = AHEAD) -> Iterator:
    """The items of `items`, in order, produced on a background thread at most `ahead` in advance;
    the producer's exception is raised here, and closing this generator stops the producer (and
    closes `items` on its own thread)."""
    ready: queue.Queue = queue.Queue(maxsize=ahead)
    stop = threading.Event()

    def put(item) -> bool:
        while not stop.is_set():
            try:
                ready.put(item, timeout=0.1)
                return True
            except queue.Full:
                continue
        return False

    def produce():
        try:
            for item in items:
                if not put(item):
                    break
            else:
                put(_END)
        except BaseException as error:  # handed to the consumer whole
            put(_Failed(error))
        finally:
            close = getattr(items, "close", None)
            if close is not None:
                close()

    thread = threading.Thread(target=produce, name="camsync-decode", daemon=True)
    thread.start()
    try:
        while (item := ready.get()) is not _END:
            if isinstance(item, _Failed):
                raise item.error
            yield item
    finally:
        stop.set()
        thread.join()
