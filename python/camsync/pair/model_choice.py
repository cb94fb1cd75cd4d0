"""model="auto": the two-view model chosen from the data, as COLMAP classifies a pair of views.

F is fitted first (the general model). A homography refitted at F's mapping that explains nearly
all of F's inliers (camsync.assess.homography_explains) means a plane, a distant scene or one
centre (a camera turned or zoomed about its centre): H is then the model, and the pair is
synchronized with H. Where F gives no reliable answer, H is tried too, and kept when it gives one.
"""

from __future__ import annotations

from dataclasses import replace

from ..assess import MIN_HOMOGRAPHY_SHARE, homography_explains
from ..fields import draw_seed
from ..geometry.models import DEFAULT_THRESHOLD
from ..geometry.scoring import refit_inliers
from .options import SyncOptions, checked_models
from .result import SyncResult


def choose_model(synchronize_with, options: SyncOptions) -> SyncResult:
    """synchronize_with(options) -> SyncResult, run with model F and, where the data calls for
    it, with H; the result chosen, with its model_reason."""
    checked_models(options)
    if options.seed is None:  # one seed for both models' runs
        options = replace(options, seed=draw_seed())
    f = synchronize_with(replace(options, model="F"))
    share = homography_share(f, options)
    if f.reliable and not homography_explains(share * f.n_inliers, f.n_inliers):
        return _chosen(f, f"a homography explains only {100 * share:.0f} % of F's inliers at the mapping "
                          f"(a general scene)")
    h = synchronize_with(replace(options, model="H"))
    if h.reliable and f.reliable:
        return _chosen(h, f"a homography explains {100 * share:.0f} % of F's inliers at the mapping (at least "
                          f"{100 * MIN_HOMOGRAPHY_SHARE:.0f} %: a plane, a distant scene or one centre)")
    if h.reliable:
        return _chosen(h, "F gives no reliable answer and H does (a plane, a distant scene or one centre)")
    if f.reliable:
        return _chosen(f, f"a homography explains {100 * share:.0f} % of F's inliers at the mapping, but H "
                          f"gives no reliable answer ({'; '.join(h.reasons)})")
    return _chosen(f, "neither F nor H gives a reliable answer")


def homography_share(f: SyncResult, options: SyncOptions) -> float:
    """The inliers of a homography refitted at F's mapping over F's inliers (0 without F)."""
    if f.matrix is None or f.n_inliers == 0:
        return 0.0
    threshold = DEFAULT_THRESHOLD["H"] if options.threshold is None else options.threshold
    pair = f.pair
    inliers = refit_inliers(pair.cam1, pair.curves, "H", f.beta, f.rho, threshold=threshold, error="transfer",
                            seed=f.seed)
    return inliers / f.n_inliers


def _chosen(result: SyncResult, reason: str) -> SyncResult:
    result.model_reason = reason
    return result
