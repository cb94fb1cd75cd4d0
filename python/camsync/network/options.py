"""The options of a network's synchronization in one frozen dataclass, its pairs' and its logs'
options nested: each option's name, default, check and one-line doc, read by
camsync.synchronize_network, `camsync network`'s flags and the configuration file's keys."""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..fields import checked, option, optional, with_keywords
from ..log3d.options import Sync3DOptions
from ..pair.matching import MATCHES
from ..pair.options import SyncOptions, checked_models
from ..validate import check_count, check_seed
from .selection import MAX_ALL_PAIRS, SELECTIONS


def check_pairs(value, name: str):
    """A check: one of SELECTIONS, or camera pairs (a, b) as a tuple of tuples (checked against the
    number of cameras by camsync.network.selection.resolve_selection)."""
    if isinstance(value, str):
        if value not in SELECTIONS:
            raise ValueError(f"{name} must be one of {SELECTIONS} or a list of camera pairs, got {value!r}")
        return value
    try:
        return tuple((int(a), int(b)) for a, b in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be one of {SELECTIONS} or a list of camera pairs (a, b), got {value!r}") from None


@dataclass(frozen=True)
class NetworkOptions:
    """Every option of camsync.synchronize_network (options=)."""

    reference: int | None = option(None, "The camera whose frames are the timeline (default: the camera with the "
                                         "most reliable pairs in its largest connected group).", optional(check_count))
    pairs: str | tuple = option("auto", f"The pairs synchronized: all, a spanning set with redundancy chosen from "
                                        f"co-visibility evidence, or auto (all up to {MAX_ALL_PAIRS} cameras).",
                                check_pairs)
    seed: int = option(0, "Random seed in [0, 2**64): pair k uses seed + k, the 3D logs the seeds after the pairs'.",
                       lambda value, name: check_seed(value))
    match: str | None = option(None, "How each pair's tracks are matched across its cameras (camsync.synchronize's "
                                     "match; default: auto for videos and unequal track counts).", choices=MATCHES)
    pair: SyncOptions = option(doc="Every pair's options (their seeds and frame rates the network's).",
                               factory=SyncOptions)
    log: Sync3DOptions = option(doc="Every camera's options against a 3D log (seeds and frame rates the network's).",
                                factory=Sync3DOptions)


def network_options(options, *, model: str | None = None, **given) -> NetworkOptions:
    """The options checked once, before any pair runs (ValueError naming the option otherwise):
    options a NetworkOptions, a SyncOptions (every pair's) or None, with every given keyword that is
    not None winning over the same option; model: every pair's."""
    if isinstance(options, SyncOptions):
        options = NetworkOptions(pair=options)
    options = with_keywords(NetworkOptions, options, **given)
    if model is not None:
        options = replace(options, pair=replace(options.pair, model=model))
    options = checked(options)
    checked_models(options.pair)
    return options
