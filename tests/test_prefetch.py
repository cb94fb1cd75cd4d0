"""Frames decoded on a thread of their own (camsync.video.prefetch)."""

import threading

import pytest

from camsync.video.prefetch import prefetched


def test_items_arrive_in_order_and_whole():
    assert list(prefetched(iter(range(1000)), ahead=3)) == list(range(1000))
    assert list(prefetched(iter([]))) == []


def test_the_producers_error_is_raised_after_the_items_before_it():
    def failing():
        yield 1
        yield 2
        raise ValueError("clip.mp4: broken packet")

    got = []
    with pytest.raises(ValueError, match="broken packet"):
        for item in prefetched(failing()):
            got.append(item)
    assert got == [1, 2]


def test_stopping_early_stops_the_producer_and_closes_its_source():
    produced, closed = [], threading.Event()

    def source():
        try:
            for k in range(10_000):
                produced.append(k)
                yield k
        finally:
            closed.set()

    items = prefetched(source(), ahead=2)
    assert [next(items) for _ in range(3)] == [0, 1, 2]
    items.close()
    assert closed.is_set()  # closed on the producer's thread before close() returned
    assert len(produced) <= 3 + 2 + 1  # the consumed, the queue, the one in hand: bounded ahead
    assert not any(t.name == "camsync-decode" and t.is_alive() for t in threading.enumerate())
