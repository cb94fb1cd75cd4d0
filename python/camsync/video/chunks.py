"""A long video tracked in time chunks: each chunk a job of its own (on the workers beside the
other videos' chunks), the chunks overlapping by OVERLAP seconds, their tracks stitched at the
middle of each overlap.

A chunk's detector starts with no background: by the middle of the overlap it has learnt one
from OVERLAP / 2 seconds of frames, and the chunk before it still has its whole history. Each
chunk keeps its samples (and frame times) from the cut before it to the cut after it; a track
ending at a cut is continued by the next chunk's track that saw the same samples in the overlap
after the cut (the same frames, within LINK_PX). Only a still camera's chunks are stitched: a
moving camera's tracks are in each chunk's own reference view, so a video whose chunk sees the
camera move is tracked again whole.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..tracks.container import Tracks
from .run import TrackingRun

CHUNK_SECONDS = 60.0  # a chunk's length; a video up to 1.5 times this is tracked whole
OVERLAP = 6.0  # seconds two chunks share
LINK_PX = 1.0  # a sample of the chunk after a cut continues a track when it lies this close to the track's
MIN_LINKED = 5  # samples after a cut two tracks must share to be one


@dataclass(frozen=True)
class ChunkPlan:
    """A video's chunks: (start, end) seconds of each and the cut times between them."""

    spans: list[tuple[float, float]]
    cuts: list[float]


def plan_chunks(first: float, last: float, seconds: float | None = CHUNK_SECONDS) -> ChunkPlan:
    """Chunks of `seconds` (plus OVERLAP) over [first, last] seconds; one chunk when the video is
    at most 1.5 chunks long or seconds is None."""
    if seconds is None or last - first <= 1.5 * seconds:
        return ChunkPlan([(first, last)], [])
    count = int(np.ceil((last - first) / seconds))
    bounds = first + (last - first) * np.arange(count + 1) / count
    spans = [(float(max(bounds[k] - OVERLAP, first)), float(bounds[k + 1])) for k in range(count)]
    spans[-1] = (spans[-1][0], last)
    return ChunkPlan(spans, [float(bounds[k] - OVERLAP / 2) for k in range(1, count)])


def stitched(runs: list[TrackingRun], cuts: list[float]) -> TrackingRun:
    """One TrackingRun of the chunks' runs (in time order), cut and linked at `cuts`."""
    if len(runs) == 1:
        return runs[0]
    edges = [-np.inf, *cuts, np.inf]
    keep = [(run.frame_times >= edges[k]) & (run.frame_times < edges[k + 1]) for k, run in enumerate(runs)]
    chains: list[tuple[list[np.ndarray], list[np.ndarray]]] = []  # per output track: its rows and times
    open_ends: dict[int, int] = {}  # chain of each track of the chunk before, by its index there
    for k, run in enumerate(runs):
        pieces = _pieces(run, edges[k], edges[k + 1])
        links = {} if k == 0 else _links(runs[k - 1], run, edges[k], open_ends)
        ends = {}
        for index, (rows, times) in pieces.items():
            chain = links.get(index)
            if chain is None:
                chains.append(([], []))
                chain = len(chains) - 1
            chains[chain][0].append(rows)
            chains[chain][1].append(times)
            ends[index] = chain
        open_ends = ends
    tracks = None
    if chains:
        named = next(r.tracks for r in runs if r.tracks is not None)
        tracks = Tracks([np.vstack(rows) for rows, _ in chains], named.name,
                        [np.concatenate(times) for _, times in chains], named.fps)
    return replace(runs[0], tracks=tracks,
                   frame_times=np.concatenate([r.frame_times[m] for r, m in zip(runs, keep)]),
                   detections=np.concatenate([r.detections[m] for r, m in zip(runs, keep)]))


def _pieces(run: TrackingRun, low: float, high: float) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Each of the run's tracks between the two cut times, by its index (those with samples there)."""
    if run.tracks is None:
        return {}
    out = {}
    for index, (rows, times) in enumerate(zip(run.tracks.tracks, run.tracks.times)):
        inside = (times >= low) & (times < high)
        if inside.any():
            out[index] = (rows[inside], times[inside])
    return out


def _links(before: TrackingRun, after: TrackingRun, cut: float, open_ends: dict[int, int]) -> dict[int, int]:
    """{index of a track of `after`: chain} for the tracks of `after` that continue a chain whose
    piece in `before` reached the cut: the pair sharing the most samples after the cut (at least
    MIN_LINKED, the same frame within LINK_PX), each track linked once."""
    if before.tracks is None or after.tracks is None:
        return {}
    later = [rows[times >= cut] for rows, times in zip(after.tracks.tracks, after.tracks.times)]
    scores = []
    for a, chain in open_ends.items():
        rows_a = before.tracks.tracks[a][before.tracks.times[a] >= cut]
        for b, rows_b in enumerate(later):
            shared = _shared(rows_a, rows_b)
            if shared >= MIN_LINKED:
                scores.append((shared, a, b, chain))
    links, used = {}, set()
    for _, a, b, chain in sorted(scores, reverse=True):
        if a not in used and b not in links:
            used.add(a)
            links[b] = chain
    return links


def _shared(rows_a: np.ndarray, rows_b: np.ndarray) -> int:
    """Samples of two tracks at the same frame within LINK_PX of each other."""
    common, ia, ib = np.intersect1d(rows_a[:, 0], rows_b[:, 0], return_indices=True)
    if not len(common):
        return 0
    return int((np.linalg.norm(rows_a[ia, 1:] - rows_b[ib, 1:], axis=1) <= LINK_PX).sum())
