"""Tracks not matched across cameras: which track of camera 1 sees the same object as which track
of camera 2, found from geometry and time alone, jointly with the mapping.

Hypotheses (beta, rho, F or H) come from the global search on pairs of the longest tracks of
each camera, on the shift prior's best shifts. A hypothesis ends that search only once the search
of a track pair that sees another object finds it too (two tracks of one camera that overlap in
time are two objects): on fragments of one object that never meet in time the prior's clear
answer can be a wrong mapping that the object's other fragments fit (benchmark/matching.py, F
scene 2). Each hypothesis is scored over every track pair at once (inliers of the fixed model
with camera 2 at rho * i + beta); the matching is then an optimal assignment on those inlier
counts, with fragments of one object added where they do not overlap in time, and matches that a
rival fits about as well left out. The hypothesis whose matching has the most inliers wins; its
evidence over the best hypothesis of another mapping is the matching's contrast, which the
reliability rules require (camsync.assess).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..assess import MIN_INLIER_RATIO, clear_of, runner_up_contrast
from ..geometry.models import errors
from ..tracks.container import Tracks
from ..tracks.curve import TrackCurve
from .options import SearchOptions
from .prepare import prepare
from .search import GlobalSearch

# The longest tracks per camera whose pairs seed hypotheses: first the pairs of the 4 longest,
# then, while the matching is not clear, the further pairs of the 7 longest.
CANDIDATES = (4, 7)
# Each hypothesis's search is a lighter one than a synchronization's: round 1 on the whole overlap
# only, round 2 on its best 3 candidates (a synchronization: two windows, 12). A hypothesis only
# needs to be right often enough among the pairs, and the pipeline on the matched tracks refines it.
HYPOTHESIS_SHORTLIST = 3
HYPOTHESIS_WINDOWS = (1.0,)
MIN_MATCH_INLIERS = 15  # inliers a track pair needs to match
AMBIGUITY = 0.8  # a rival track with this share of a match's inliers, overlapping in time, voids the match
RIVAL_FRAMES = 2.0  # hypotheses whose mappings differ by more than this at the middle (camera-2 frames) are rivals
MATCHES = ("given", "auto")


@dataclass(frozen=True)
class TrackMatch:
    """Track track1 of camera 1 and track track2 of camera 2 see the same object: camera-1
    samples with camera 2's track curves at the mapping (overlap) and the inliers among them."""

    track1: int
    track2: int
    overlap: int
    inliers: int


@dataclass
class Matching:
    """The matches, the tracks left unmatched, and the evidence: the matching's inliers at its
    hypothesis (support) against those of the best hypothesis with another mapping (runner_up)."""

    matches: list[TrackMatch]
    unmatched1: list[int]
    unmatched2: list[int]
    support: float
    runner_up: float
    hypotheses: int
    beta: float = float("nan")  # the winning hypothesis
    rho: float = float("nan")
    tracks: tuple[Tracks, Tracks] | None = None  # every track of both cameras, as the model saw them
    # The inliers of the best other matching at the same mapping (a model of its own pairs the
    # tracks another way: a twin flying in formation, seen by one camera only, fits as well).
    alternative: float = 0.0

    def objects(self) -> dict[int, int]:
        """Per camera-2 track of a match, an object number: the matches that share a track of
        either camera see one object (fragments), numbered from 0."""
        parent = {}

        def root(node):
            while parent.setdefault(node, node) != node:
                node = parent[node]
            return node

        for m in self.matches:
            parent[root((1, m.track1))] = root((2, m.track2))
        roots = sorted({root((2, m.track2)) for m in self.matches})
        return {m.track2: roots.index(root((2, m.track2))) for m in self.matches}

    @property
    def contrast(self) -> float:
        """How many times the rival mapping's inliers the matching's are (camsync.assess.runner_up_contrast)."""
        return runner_up_contrast(self.support, self.runner_up)

    def to_dict(self) -> dict:
        return {"matches": [dict(track1=int(m.track1), track2=int(m.track2), n_overlap=int(m.overlap),
                                 n_inliers=int(m.inliers)) for m in self.matches],
                "unmatched1": [int(k) for k in self.unmatched1], "unmatched2": [int(k) for k in self.unmatched2],
                "support": float(self.support), "runner_up": float(self.runner_up),
                "alternative": float(self.alternative), "hypotheses": self.hypotheses}


@dataclass(frozen=True)
class Hypothesis:
    beta: float
    rho: float
    matrix: np.ndarray


def resolve_match(match: str | None, cam1: Tracks, cam2: Tracks) -> str:
    """match as given, or for None: "auto" for timed tracks (videos) and for different numbers of
    tracks, else "given"."""
    if match is None:
        return "auto" if len(cam1) != len(cam2) or (cam1.timed and cam2.timed) else "given"
    if match not in MATCHES:
        raise ValueError(f"match must be one of {MATCHES} or None, got {match!r}")
    return match


def _span(track: np.ndarray) -> tuple[float, float]:
    return float(track[0, 0]), float(track[-1, 0])


def _overlap_in_time(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return a[0] <= b[1] and b[0] <= a[1]


def support_matrix(cam1: Tracks, cam2: Tracks, hypothesis: Hypothesis, threshold: float, error: str,
                   max_gap: float) -> tuple[np.ndarray, np.ndarray]:
    """(inliers, overlap), each (n1, n2): per track pair, camera-1 samples with camera 2's
    track curve at rho * i + beta and the inliers of the fixed model among them."""
    inliers = np.zeros((len(cam1), len(cam2)), int)
    overlap = np.zeros((len(cam1), len(cam2)), int)
    mapped = hypothesis.rho * np.array([_span(t) for t in cam1]) + hypothesis.beta  # rho > 0: still (first, last)
    spans2 = np.array([_span(t) for t in cam2])
    meet = (mapped[:, :1] <= spans2[:, 1]) & (spans2[:, 0] <= mapped[:, 1:])  # (n1, n2)
    for b in np.flatnonzero(meet.any(axis=0)):
        curve = TrackCurve(cam2.tracks[b], "linear", max_gap)
        for a in np.flatnonzero(meet[:, b]):
            track1 = cam1.tracks[a]
            points, valid = curve(hypothesis.rho * track1[:, 0] + hypothesis.beta)
            if not valid.any():
                continue
            e = errors(hypothesis.matrix, track1[valid, 1:3], points[valid], error)
            inliers[a, b], overlap[a, b] = int((e < threshold).sum()), int(valid.sum())
    return inliers, overlap


def assign(inliers: np.ndarray, overlap: np.ndarray, cam1: Tracks, cam2: Tracks) -> list[tuple[int, int]]:
    """Track pairs (a, b) that match: an optimal one-to-one assignment on inlier counts, then the
    further fragments, best first, where no partner of a (of b) overlaps b (a) in time; without the
    matches a rival fits about as well."""
    good = (inliers >= MIN_MATCH_INLIERS) & (inliers >= MIN_INLIER_RATIO * overlap)  # the ratio a synchronization needs
    score = np.where(good, inliers, 0)
    rows, cols = linear_sum_assignment(-score)
    chosen = [(int(a), int(b)) for a, b in zip(rows, cols) if good[a, b]]
    spans1, spans2 = [_span(t) for t in cam1], [_span(t) for t in cam2]
    for a, b in sorted(zip(*np.nonzero(good)), key=lambda ab: -score[ab]):
        if (a, b) in chosen:
            continue
        if all(not _overlap_in_time(spans2[b], spans2[b2]) for a2, b2 in chosen if a2 == a) and \
                all(not _overlap_in_time(spans1[a], spans1[a2]) for a2, b2 in chosen if b2 == b):
            chosen.append((int(a), int(b)))
    return [(a, b) for a, b in chosen if not _rivalled(a, b, inliers, spans1, spans2)]


def _rivalled(a: int, b: int, inliers: np.ndarray, spans1, spans2) -> bool:
    """Another track of camera 2 (of camera 1) overlapping b (a) in time that a (b) fits nearly as well."""
    bar = AMBIGUITY * inliers[a, b]
    rival2 = any(inliers[a, c] >= bar and _overlap_in_time(spans2[b], spans2[c])
                 for c in range(inliers.shape[1]) if c != b)
    rival1 = any(inliers[c, b] >= bar and _overlap_in_time(spans1[a], spans1[c])
                 for c in range(inliers.shape[0]) if c != a)
    return rival1 or rival2


def candidate_pairs(cam1: Tracks, cam2: Tracks, count: int) -> list[tuple[int, int]]:
    """Pairs of the `count` longest tracks of each camera, longest first."""
    longest1 = np.argsort([-len(t) for t in cam1], kind="stable")[:count]
    longest2 = np.argsort([-len(t) for t in cam2], kind="stable")[:count]
    pairs = [(int(a), int(b)) for a in longest1 for b in longest2]
    return sorted(pairs, key=lambda ab: -min(len(cam1.tracks[ab[0]]), len(cam2.tracks[ab[1]])))


def matched_tracks(cam1: Tracks, cam2: Tracks, pairs: list[tuple[int, int]]) -> tuple[Tracks, Tracks]:
    """Track k of both: the k-th matched pair (a track of one camera may appear in several)."""
    def pick(tracks: Tracks, ks):
        times = None if tracks.times is None else [tracks.times[k] for k in ks]
        return Tracks([tracks.tracks[k] for k in ks], tracks.name, times, tracks.fps)

    return pick(cam1, [a for a, _ in pairs]), pick(cam2, [b for _, b in pairs])


def evaluate(cam1: Tracks, cam2: Tracks, hypothesis: Hypothesis, threshold: float, error: str,
             max_gap: float) -> tuple[list[tuple[int, int]], float, np.ndarray, np.ndarray]:
    """A hypothesis's matching, its support (inliers summed over the matches) and the counts."""
    inliers, overlap = support_matrix(cam1, cam2, hypothesis, threshold, error, max_gap)
    pairs = assign(inliers, overlap, cam1, cam2)
    return pairs, float(sum(inliers[a, b] for a, b in pairs)), inliers, overlap


def rival_support(hypotheses: list[Hypothesis], supports: list[float], best: int, frames: np.ndarray) -> float:
    """The largest support of a hypothesis whose mapping differs from the best's by more than
    RIVAL_FRAMES at the median of the given camera-1 frames (0 when there is none). Not at their
    ends: a hypothesis from a short track pair has a less certain rate, and is no rival for it."""
    winner, middle = hypotheses[best], float(np.median(frames))
    rivals = [s for h, s in zip(hypotheses, supports) if _mapping_gap(h, winner, middle) > RIVAL_FRAMES]
    return max(rivals, default=0.0)


def _mapping_gap(h: Hypothesis, winner: Hypothesis, middle: float) -> float:
    """How far two hypotheses map camera 1's frame `middle` apart, frames of camera 2."""
    return abs((h.rho - winner.rho) * middle + h.beta - winner.beta)


def conflicting(pairs, others) -> bool:
    """Whether two matchings pair a track of either camera with different partners."""
    partners1, partners2 = dict(pairs), {b: a for a, b in pairs}
    return any((a in partners1 and partners1[a] != b) or (b in partners2 and partners2[b] != a) for a, b in others)


def alternative_support(hypotheses: list[Hypothesis], evaluated, best: int, frames: np.ndarray) -> float:
    """The largest support of a hypothesis at the best's mapping (within RIVAL_FRAMES at the median
    of the given camera-1 frames) whose matching pairs the tracks another way (0 when none does)."""
    winner, middle, pairs = hypotheses[best], float(np.median(frames)), evaluated[best][0]
    return max((support for h, (others, support, _, _) in zip(hypotheses, evaluated)
                if _mapping_gap(h, winner, middle) <= RIVAL_FRAMES and conflicting(pairs, others)), default=0.0)


def build_matching(cam1: Tracks, cam2: Tracks, pairs, inliers, overlap, support: float, runner_up: float,
                   hypotheses: int, hypothesis: Hypothesis | None, alternative: float = 0.0) -> Matching:
    matches = [TrackMatch(a, b, int(overlap[a, b]), int(inliers[a, b])) for a, b in pairs]
    return Matching(matches, sorted(set(range(len(cam1))) - {a for a, _ in pairs}),
                    sorted(set(range(len(cam2))) - {b for _, b in pairs}), support, runner_up, hypotheses,
                    beta=np.nan if hypothesis is None else hypothesis.beta,
                    rho=np.nan if hypothesis is None else hypothesis.rho, tracks=(cam1, cam2),
                    alternative=alternative)


def _single(tracks: Tracks, k: int) -> Tracks:
    return Tracks(tracks.tracks[k], f"{tracks.name} track {k}")


class HypothesisSearch:
    """The light global search on one track pair of each camera, for a hypothesis."""

    def __init__(self, options):
        # The prior's best shifts, and no fallback where they are not clear: most candidate pairs see
        # two objects, and what a hypothesis's search misses the other pairs find.
        light = SearchOptions(options.search.rhos, HYPOTHESIS_SHORTLIST, HYPOTHESIS_WINDOWS, fallback=False)
        self.options = replace(options, method="auto", search=light)

    def __call__(self, cam1: Tracks, cam2: Tracks, a: int, b: int, k: int) -> Hypothesis | None:
        options = replace(self.options, seed=self.options.seed + k)
        solution, _ = GlobalSearch(prepare(_single(cam1, a), _single(cam2, b), options), options).estimate()
        return None if solution.matrix is None else Hypothesis(solution.beta, solution.rho, solution.matrix)


def candidate_batches(cam1: Tracks, cam2: Tracks) -> list[list[tuple[int, int]]]:
    """The pairs of the CANDIDATES[0] longest tracks of each camera, then the further pairs of the
    CANDIDATES[1] longest."""
    first = candidate_pairs(cam1, cam2, CANDIDATES[0])
    return [first, [p for p in candidate_pairs(cam1, cam2, CANDIDATES[1]) if p not in first]]


def _matched_frames(cam1: Tracks, pairs) -> np.ndarray:
    return np.concatenate([cam1.tracks[a][:, 0] for a, _ in pairs]) if pairs else cam1.frames


def _best(hypotheses, evaluated, cam1: Tracks) -> tuple[int, float, list[int]]:
    """The hypothesis with the most support, the support of its best rival, and the hypotheses
    that found its mapping (itself included: within RIVAL_FRAMES at the middle)."""
    supports = [support for _, support, _, _ in evaluated]
    best = int(np.argmax(supports))
    middle = float(np.median(frames := _matched_frames(cam1, evaluated[best][0])))
    agreeing = [k for k, h in enumerate(hypotheses) if _mapping_gap(h, hypotheses[best], middle) <= RIVAL_FRAMES]
    return best, rival_support(hypotheses, supports, best, frames), agreeing


def _other_object(cam1: Tracks, track: int, seed: int) -> bool:
    """Whether camera 1's track sees another object than its seed track: one camera sees an object
    once at a time, so two of its tracks that overlap in time are two objects."""
    return track != seed and _overlap_in_time(_span(cam1.tracks[track]), _span(cam1.tracks[seed]))


def match_tracks(cam1: Tracks, cam2: Tracks, options, progress=None) -> tuple[Matching, list[tuple[int, int]]]:
    """The matching of the best hypothesis and its track pairs (cam1, cam2: as the model sees
    them, undistorted). The second batch of candidate pairs is searched only when the first gives
    no clear matching; a pair that a clear best matching already matches is not searched again.
    progress(done, total) is called after each candidate pair of the batch."""
    search = HypothesisSearch(options)
    hypotheses, seeds, evaluated, explained, searched, clear = [], [], [], set(), [], False
    for batch in candidate_batches(cam1, cam2):
        queue = list(batch)
        while queue:
            a, b = queue.pop(0)
            if progress is not None:
                progress(len(batch) - len(queue) - 1, len(batch))
            if (a, b) in explained or (a, b) in searched:
                continue  # matched by the best hypothesis so far: its search would find that again
            hypothesis = search(cam1, cam2, a, b, len(searched))
            searched.append((a, b))
            if hypothesis is None:
                continue
            hypotheses.append(hypothesis)
            seeds.append(a)
            evaluated.append(evaluate(cam1, cam2, hypothesis, options.threshold, options.error, options.max_gap))
            best, runner_up, agreeing = _best(hypotheses, evaluated, cam1)
            ahead = clear_of(evaluated[best][1], runner_up)
            confirmed = any(_other_object(cam1, seeds[k], seeds[best]) for k in agreeing)
            clear = ahead and confirmed
            if ahead and not confirmed:
                # Next, the search of one of its matches that sees another object: it finds the
                # same mapping if that mapping is right.
                queue[:0] = [p for p in evaluated[best][0] if p not in searched
                             and _other_object(cam1, p[0], seeds[best])][:1]
            explained = set(evaluated[best][0]) if clear else set()
        if clear:
            break
    if not evaluated:
        empty = np.zeros((len(cam1), len(cam2)), int)
        return build_matching(cam1, cam2, [], empty, empty, 0.0, 0.0, 0, None), []
    pairs, support, inliers, overlap = evaluated[best]
    alternative = alternative_support(hypotheses, evaluated, best, _matched_frames(cam1, pairs))
    return build_matching(cam1, cam2, pairs, inliers, overlap, support, runner_up, len(hypotheses),
                          hypotheses[best], alternative), pairs


def rematch(cam1: Tracks, cam2: Tracks, previous: Matching, solution,
            options) -> tuple[Matching, list[tuple[int, int]]]:
    """The matching at a refined estimate (its matches and their counts), with the evidence of the
    hypotheses kept: support and runner-up both from the hypotheses' light models, the footing
    the reliability rule compares them on."""
    hypothesis = Hypothesis(solution.beta, solution.rho, solution.matrix)
    pairs, _, inliers, overlap = evaluate(cam1, cam2, hypothesis, options.threshold, options.error, options.max_gap)
    return build_matching(cam1, cam2, pairs, inliers, overlap, previous.support, previous.runner_up,
                          previous.hypotheses, hypothesis, previous.alternative), pairs
