"""A pair's report table: the answer, where it is quoted and why it holds, each score with its
unit and the rule it must meet."""

from __future__ import annotations

import numpy as np

from ..assess import MIN_INLIER_RATIO, MIN_OVERLAP_SHARE, MIN_RUNNER_UP_CONTRAST, MIN_SPEED, MIN_TIME_CONTRAST


def summary_rows(result) -> list[tuple[str, str]]:
    """The answer's rows, then the scores'."""
    std = "" if not np.isfinite(result.beta_std) else f" +- {result.beta_std:.3f}"
    extrapolated = " (an extrapolation)" if result.beta_is_extrapolation else ""
    summary = [("at", result.reference_line()),
               ("offset", "unknown (no frame rates)" if result.offset_seconds is None
                else f"{result.offset_seconds:+.4f} s there (t2 - t1)"),
               ("beta", f"{result.beta:+.3f}{std} frames of camera 2 at camera 1's frame 0{extrapolated}"),
               ("rho", f"{result.rho:.6f}" + ("" if not np.isfinite(result.rho_std) else f" +- {result.rho_std:.2g}")),
               ("model", f"{result.model}, {result.n_inliers} inliers of {result.n_overlap} ({100 * result.inlier_ratio:.1f} %)"
                + ("" if result.model_reason is None else f"; chosen: {result.model_reason}")),
               ("method", f"{result.method}, {result.n_ransac} RANSACs, seed {result.seed}, camsync {result.version}"),
               ("reliable", "yes" if result.reliable else "no: " + "; ".join(result.reasons))]
    if result.rate is not None:
        summary.insert(2, ("rate", f"{result.rate:.6f}: t2 = time2 + rate * (t1 - time1), from "
                                   + ("the timestamps" if result.timed else "the frame rates")))
    if result.aliases:
        summary.append(("aliases", ", ".join(f"{a.shift:+.1f} ({a.inliers} of {a.overlap})" for a in result.aliases)))
    if result.matching is not None:
        summary.append(("matching", result.matching_line()))
    if result.matching_reasons:
        summary.append(("matching not unique", "; ".join(result.matching_reasons)))
    if result.audio is not None:
        summary.append(("sound", result.sound_line().removeprefix("sound").strip()))
    if result.camera_motion is not None:
        summary.append(("cameras", result.motion_line().removeprefix("motion").strip()))
    return summary + score_rows(result)


def score_rows(result) -> list[tuple[str, str]]:
    """The evidence behind `reliable`, each score with its unit and the rule it must meet."""
    score = result.score()
    contrast = score["runner_up_contrast"]
    time_contrast = score["time_contrast"]
    return [
        ("inliers", f"{score['n_inliers']} of {score['n_overlap']} samples of camera 1 that meet camera 2's "
                    f"trajectory at the estimate ({100 * score['inlier_ratio']:.1f} %; at least "
                    f"{100 * MIN_INLIER_RATIO:.0f} %)"),
        ("overlap", f"{100 * score['overlap_share']:.0f} % of the shorter recording (at least "
                    f"{100 * MIN_OVERLAP_SHARE:.0f} %)"),
        ("motion", f"median {score['median_speed']:.2f} px per frame of camera 2 (at least {MIN_SPEED:g})"),
        ("time contrast", "not computed (no model)" if time_contrast is None else
         f"{time_contrast:.2f}: inliers at beta over those a few frames away (at least {MIN_TIME_CONTRAST:g})"),
        ("runner-up contrast", "not computed (the iterative walk has no runner-up)" if result.method == "iterative"
         else "no runner-up: no other shift found support" if contrast is None else
         f"{contrast:.2f}: the best shift's support over the best elsewhere (at least {MIN_RUNNER_UP_CONTRAST:g})"),
    ]
