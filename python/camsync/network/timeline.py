"""The common timeline from pairwise links (each a pair's clock mapping at the middle of its
overlap): a weighted least-squares fit of every camera's clock to the reference camera's, the
links that cycles confirm, and the cycle errors."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_array
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import spsolve

from ..assess import link_agrees
from ..log3d.result3d import Sync3DResult
from ..pair.sync import SyncResult, inlier_or_all
from .graph import beyond_bridges, neighbours

BETA_STD_FLOOR = 0.5  # frames: the pairwise standard errors are optimistic (unmodelled effects)


@dataclass
class Link:
    a: int
    b: int
    result: SyncResult | Sync3DResult  # b a trajectory: its time k = rho * frame + beta
    middle: float  # camera-a frame at the middle of the overlap
    used: bool = False  # in the final global solve
    residual: float = float("nan")  # frames of camera b, global timeline minus pair estimate, at middle
    seconds: float = float("nan")  # wall time of the pair's synchronize, in the process that ran it


def inlier_frames(result: SyncResult | Sync3DResult) -> np.ndarray:
    """Camera 1's (the camera's) frames of the result's inliers (all its frames when there are none)."""
    frames = result.rows[:, 0] if isinstance(result, Sync3DResult) else result.pair.cam1.frames
    return inlier_or_all(frames, result.inliers)


def _solve(n: int, links: list[Link], reference: int):
    """Weighted least squares for (log rho_k) then beta_k over the given links (one connected
    group holding the reference)."""
    weights = np.array([1.0 / (BETA_STD_FLOOR**2 + np.nan_to_num(p.result.beta_std, nan=1.0) ** 2) for p in links])
    a, b = np.array([p.a for p in links]), np.array([p.b for p in links])
    logs = _least_squares(n, a, b, np.array([np.log(p.result.rho) for p in links]), weights, reference)
    rho = np.exp(logs)
    # At camera-a frame m: j = (rho_b / rho_a) (m - beta_a) + beta_b. Divided by rho_b it is
    # u_b - u_a = (j - (rho_b / rho_a) m) / rho_b with u_k = beta_k / rho_k: every row in frames
    # of the reference, so no pair outweighs the others by its cameras' frame rates.
    z = np.array([(p.result.mapping(p.middle) - rho[p.b] / rho[p.a] * p.middle) / rho[p.b] for p in links])
    return rho, _least_squares(n, a, b, z, weights, reference) * rho


def _least_squares(n: int, a: np.ndarray, b: np.ndarray, y: np.ndarray, weights: np.ndarray,
                   reference) -> np.ndarray:
    """x (x = 0 at the reference, or at each of several references, one a group; 0 off the links)
    minimising sum w (x_b - x_a - y)^2: the normal equations of the links' graph, sparse (each
    link two entries), solved directly."""
    rows = np.arange(len(y))
    incidence = coo_array((np.r_[np.ones(len(y)), -np.ones(len(y))], (np.r_[rows, rows], np.r_[b, a])),
                          shape=(len(y), n)).tocsc()
    unknowns = np.setdiff1d(np.union1d(a, b), np.atleast_1d(reference))
    x = np.zeros(n)
    if len(unknowns):
        D = incidence[:, unknowns]
        weighted = D.T.multiply(weights).tocsc()
        x[unknowns] = np.atleast_1d(spsolve((weighted @ D).tocsc(), weighted @ y))
    return x


def _connected(n: int, links: list[Link], reference: int) -> np.ndarray:
    """The nodes joined to the reference by the links."""
    labels = _groups(n, links)
    return labels == labels[reference]


def _groups(n: int, links: list[Link]) -> np.ndarray:
    """Each node's connected group's label under the links."""
    a, b = np.array([p.a for p in links], dtype=int), np.array([p.b for p in links], dtype=int)
    graph = coo_array((np.ones(len(links)), (a, b)), shape=(n, n))
    return connected_components(graph, directed=False)[1]


def choose_reference(n: int, links: list[Link], nodes: int | None = None) -> int:
    """The camera (of the first n nodes) in the largest group joined by reliable pairs, with the
    most reliable pairs."""
    nodes = n if nodes is None else nodes
    reliable = [p for p in links if p.result.reliable]
    degree = np.bincount([k for p in reliable for k in (p.a, p.b)], minlength=nodes)
    labels = _groups(nodes, reliable)
    group = np.bincount(labels)[labels]
    return max(range(n), key=lambda k: (group[k], degree[k], -k))


def confirmed_links(links: list[Link]) -> list[Link]:
    """The links of at least one triangle whose cycle agrees (camsync.assess.link_agrees): two
    wrong pairs rarely agree with a third."""
    by_pair = {(p.a, p.b): p for p in links}
    partners = neighbours(by_pair)
    confirmed = set()
    for a, c in by_pair:
        for b in partners[a] & partners[c]:
            if link_agrees(_cycle_error(by_pair, a, b, c)):
                confirmed |= {(a, c), tuple(sorted((a, b))), tuple(sorted((b, c)))}
    return [p for p in links if (p.a, p.b) in confirmed]


def joining_links(n: int, reliable: list[Link], confirmed: list[Link]) -> list[Link]:
    """The unconfirmed reliable links between two groups that confirmed links hold together, where
    at least two of them agree on how the two groups' clocks relate: a cycle through both groups
    checks them, as a triangle checks its pairs (a lone link between two such groups is never
    used: in an area network of 1000 cameras most of them were wrong)."""
    labels = _groups(n, confirmed)
    touched = np.zeros(n, bool)
    touched[[k for p in confirmed for k in (p.a, p.b)]] = True
    kept = {id(p) for p in confirmed}
    between: dict[tuple[int, int], list[Link]] = {}
    for p in reliable:
        if id(p) not in kept and touched[p.a] and touched[p.b] and labels[p.a] != labels[p.b]:
            between.setdefault(tuple(sorted((labels[p.a], labels[p.b]))), []).append(p)
    if not between:
        return []
    roots = np.flatnonzero(touched)[np.unique(labels[touched], return_index=True)[1]]  # a camera a group
    rho, beta = _solve(n, confirmed, roots)  # each camera's clock in frames of its group's root
    joined = []
    for (first, _), group in between.items():
        maps = [_group_map(p, first, labels, rho, beta) for p in group]
        agreeing = max(([q for q in range(len(group)) if _maps_agree(maps[i], maps[q])] for i in range(len(group))),
                       key=len)
        if len(agreeing) >= 2:
            joined += [group[q] for q in agreeing]
    return joined


def _group_map(p: Link, first: int, labels: np.ndarray, rho: np.ndarray, beta: np.ndarray):
    """Link p as a map between its cameras' groups' clocks, t2 = slope t1 + intercept (group
    `first`'s root frames t1 to the other's t2), and t1 at the middle of the pair's overlap."""
    x, y = (p.a, p.b) if labels[p.a] == first else (p.b, p.a)
    r, c = p.result.rho, p.result.beta
    slope, offset = (r, c) if x == p.a else (1.0 / r, -c / r)  # j_y = slope j_x + offset
    middle = p.middle if x == p.a else float(p.result.mapping(p.middle))
    return (slope * rho[x] / rho[y], (slope * beta[x] + offset - beta[y]) / rho[y], (middle - beta[x]) / rho[x])


def _maps_agree(one, other) -> bool:
    """Two links' maps between the same two groups agree at the middles of both pairs' overlaps
    (camsync.assess.link_agrees, in frames of the second group's root)."""
    return all(link_agrees((one[0] - other[0]) * t + one[1] - other[1]) for t in (one[2], other[2]))


def _cycle_error(by_pair: dict, a: int, b: int, c: int) -> float:
    """|a -> b -> c minus a -> c| in frames of c, at the middle of the a-c overlap (a < c; b any
    other camera)."""
    ac = by_pair[(a, c)]
    ab, bc = by_pair[tuple(sorted((a, b)))], by_pair[tuple(sorted((b, c)))]
    return float(abs(_map(bc, b, _map(ab, a, ac.middle)) - ac.result.mapping(ac.middle)))


def _map(link: Link, source: int, frame: float) -> float:
    """A frame of camera `source` mapped through the link to its other camera."""
    if source == link.a:
        return link.result.mapping(frame)
    return (frame - link.result.beta) / link.result.rho


def solve_timeline(n: int, links: list[Link], reference: int = 0, min_links: int = 1):
    """The global timeline from pairwise links: (rho, beta, reliable per camera), marking links used.
    The reliable links that some consistent triangle confirms come first, with the links that join
    two groups of them where two agree (joining_links); a camera none of whose links is confirmed
    is placed by its unconfirmed ones where they all agree with the timeline and there are at
    least min_links of them (a single pair checks nothing: min_links 2 leaves such a camera
    unplaced, and so every camera that the used links join to the reference only across a bridge,
    one link that no cycle checks)."""
    reliable = [p for p in links if p.result.reliable]
    confirmed = confirmed_links(reliable)
    confirmed += joining_links(n, reliable, confirmed)
    touched = {k for p in confirmed for k in (p.a, p.b)}
    kept = {id(p) for p in confirmed}
    active = confirmed + [p for p in reliable if id(p) not in kept and not {p.a, p.b} <= touched]
    rho, beta, reached, component = _solve_links(n, links, active, reference)
    placed = [p for p in reliable if reached[p.a] and reached[p.b]]
    disagreeing = {k for p in placed if not link_agrees(p.residual) for k in (p.a, p.b)}
    links_of = np.bincount([k for p in placed for k in (p.a, p.b)], minlength=n)
    doubtful = {k for k in range(n) if reached[k] and (k in disagreeing or links_of[k] < min_links)}
    doubtful -= touched | {reference}
    if doubtful:
        active = [p for p in active if not {p.a, p.b} & doubtful]
        rho, beta, reached, component = _solve_links(n, links, active, reference)
    if min_links >= 2:  # a group that one unconfirmed link alone joins is placed by nothing that checks it
        unchecked = beyond_bridges(n, [(p.a, p.b) for p in component], reference, {(p.a, p.b) for p in confirmed})
        reached[list(unchecked)] = False
        component = [p for p in component if not {p.a, p.b} & unchecked]
    used = {id(p) for p in component}
    for p in links:
        p.used = id(p) in used
        if not (reached[p.a] and reached[p.b]):
            p.residual = float("nan")  # against a camera the timeline does not place
    rho[~reached], beta[~reached] = np.nan, np.nan  # unplaced: no number to invent
    return rho, beta, reached


def _solve_links(n: int, links: list[Link], active: list[Link], reference: int):
    """The timeline from the active links, the worst dropped while it disagrees
    (camsync.assess.link_agrees): (rho, beta, reached, the links used); every link's residual set."""
    active = list(active)
    while True:
        reached = _connected(n, active, reference)
        component = [p for p in active if reached[p.a] and reached[p.b]]
        rho, beta = _solve(n, component, reference) if component else (np.ones(n), np.zeros(n))
        for p in links:
            ratio = rho[p.b] / rho[p.a]
            p.residual = float(ratio * (p.middle - beta[p.a]) + beta[p.b] - p.result.mapping(p.middle))
        worst = max(component, key=lambda p: abs(p.residual) / rho[p.b], default=None)
        # A link that alone joins two groups is fitted exactly (residual 0), so the worst link lies
        # on a cycle and dropping it never splits the timeline.
        if worst is None or link_agrees(worst.residual):
            return rho, beta, reached, component
        active.remove(worst)


def cycle_errors(links: list[Link]) -> list[tuple[tuple[int, int, int], float]]:
    """|a -> b -> c minus a -> c| in frames of c, at the middle of the a-c overlap, per triangle
    a < b < c of used links, in that order (found from each link's shared neighbours)."""
    by_pair = {(p.a, p.b): p for p in links if p.used}
    partners = neighbours(by_pair)
    triangles = sorted((a, b, c) for a, c in by_pair for b in partners[a] & partners[c] if a < b < c)
    return [((a, b, c), _cycle_error(by_pair, a, b, c)) for a, b, c in triangles]
