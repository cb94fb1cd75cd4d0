"""Bridges of a graph of cameras and pairs: edges whose removal splits a group, found in one
depth-first search (Tarjan's low links), linear in the cameras and edges."""

from __future__ import annotations


def bridge_sides(n: int, edges: list[tuple[int, int]]) -> list[set[int]]:
    """For every bridge of the graph of distinct edges (an edge whose removal splits its group),
    in the order of the edges, the cameras on the smaller side (the first camera's on a tie).
    One depth-first search (Tarjan's low links): linear in the cameras and edges."""
    order, rank, parent, low, size = _depth_first(_adjacency(n, edges))
    root = list(range(n))
    for k in order:  # preorder: a parent's root is known before its children's
        root[k] = k if parent[k] < 0 else root[parent[k]]
    sides = []
    for a, b in edges:
        child = b if parent[b] == a else a if parent[a] == b else None
        if child is None or low[child] < rank[child]:
            continue  # not a tree edge, or a cycle passes over it
        below, above = size[child], size[root[child]] - size[child]
        smaller_below = (below <= above) if a == child else (below < above)
        top = root[child]
        below_side = set(order[rank[child]:rank[child] + size[child]])
        sides.append(below_side if smaller_below else set(order[rank[top]:rank[top] + size[top]]) - below_side)
    return sides


def beyond_bridges(n: int, edges: list[tuple[int, int]], root: int, checked: set = frozenset()) -> set[int]:
    """The cameras joined to root only across a bridge of the graph that is not in checked (edges
    (a, b), a < b, that something else confirms): no two edge-disjoint paths lead from them to
    root, so a single link places them and nothing checks it."""
    order, rank, parent, low, size = _depth_first(_adjacency(n, edges), first=root)
    beyond: set[int] = set()
    for k in order[1:]:
        if parent[k] < 0:
            break  # the search has left root's group
        bridge = low[k] >= rank[k] and tuple(sorted((parent[k], k))) not in checked  # the edge to k's parent
        if k not in beyond and bridge:
            beyond |= set(order[rank[k]:rank[k] + size[k]])
    return beyond


def neighbours(edges) -> dict[int, set[int]]:
    """Each node's partners in the edges (a, b)."""
    partners: dict[int, set[int]] = {}
    for a, b in edges:
        partners.setdefault(a, set()).add(b)
        partners.setdefault(b, set()).add(a)
    return partners


def _adjacency(n: int, edges: list[tuple[int, int]]) -> list[set[int]]:
    partners = neighbours(edges)
    return [partners.get(k, set()) for k in range(n)]


def _depth_first(adjacency: list[set[int]], first: int = 0):
    """Preorder of a depth-first search of every group (first's group first), each camera's rank
    in it, its parent (-1: a root), the lowest rank its subtree reaches by one back edge, and its
    subtree's size."""
    n = len(adjacency)
    rank, parent, low, size = [-1] * n, [-1] * n, [0] * n, [1] * n
    order: list[int] = []
    for root in [first] + list(range(n)):
        if rank[root] >= 0:
            continue
        rank[root] = low[root] = len(order)
        order.append(root)
        stack = [(root, iter(sorted(adjacency[root])))]
        while stack:
            k, neighbours = stack[-1]
            j = next(neighbours, None)
            if j is None:
                stack.pop()
                if parent[k] >= 0:
                    low[parent[k]] = min(low[parent[k]], low[k])
                    size[parent[k]] += size[k]
            elif rank[j] < 0:
                parent[j], rank[j], low[j] = k, len(order), len(order)
                order.append(j)
                stack.append((j, iter(sorted(adjacency[j]))))
            elif j != parent[k]:
                low[k] = min(low[k], rank[j])
    return order, rank, parent, low, size
