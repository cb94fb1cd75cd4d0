"""The assess stage: every reliability rule and its threshold, each with the reason it prints.

Measured on the synthetic scenes and the drone recordings (docs/EVALUATION.md)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .geometry.scoring import TimeContrast, median_speed, refit_inliers, sample_masks, time_contrast
from .tracks.curve import curve_points

MIN_CORRESPONDENCES = 30  # overlap at the estimate (and the least a search candidate may overlap)
MIN_INLIER_RATIO = 0.3  # inliers over the overlap at the estimate
MIN_TIME_CONTRAST = 1.3  # inliers at beta over those at beta +- delta (camsync.geometry.scoring)
# The refit contrast shifts by this many deltas: a refitted model absorbs part of a shift, so that
# at one delta a slowly moving drone (dataset1's pair 1-2) kept 83 % of its inliers; at two, 67 %.
# (Each right pair of the drone recordings keeps at most 67 % there, the confident-wrong answers
# the fuzz suite found 109-112 %, or too few inliers to tell.)
REFIT_DELTAS = 2.0
MIN_RUNNER_UP_CONTRAST = 1.5  # method="auto": support of the best over the best elsewhere
# The search stops at the prior's answer only when it beats its runner-up this many times: that runner-up is the
# best of a few peaks, not of every shift. (A short overlap in an area network had 145 against 85
# among the peaks, and 144 against 143 over every shift; the drone pairs the prior settles beat
# theirs at least 3.1 times.)
MIN_PRIOR_CONTRAST = 2.0
MIN_OVERLAP_SHARE = 0.25  # of the shorter recording's samples
MIN_SPEED = 0.5  # px per frame of camera 2: slower motion says nothing about time
# Counts compared by a ratio must also differ beyond their noise: by this many standard deviations
# of the smaller (Poisson), so that 17 inliers against 11 cannot pass for a clear optimum.
MIN_SIGNIFICANCE = 3.0
# The inliers must spread in both directions of both images, by at least this many thresholds
# (standard deviation across their main axis): points on a line, or all in one place, determine
# neither F nor H, and any shift along such a curve can be absorbed by the model.
MIN_SPREAD_THRESHOLDS = 5.0
# A camera against a 3D log: the inliers' 3D points must spread across their main axis, by this
# share of their spread along it (second principal spread over the first): less is a line, along
# which a shifted clock and another pose explain the image alike.
MIN_TRAJECTORY_SPREAD = 0.02
# The standard error of the mapping stays under half a frame of camera 2 at both ends of the
# inliers, so that an error of a frame is a two-sigma event: where the motion is slow against the
# noise, or the model absorbs part of a shift, the refinement's optimum is not a frame's worth of
# evidence. (On the drone recordings 3 of the 27 fitting pairs exceed it at an end of their
# overlaps, where rho's error counts most, with 0.51-0.86 frames; against the truth of the RTK
# logs they are 0.18, 0.32 and 1.18 frames off there.)
MAX_MAPPING_STD = 0.5
# Another shift (camsync.pair.aliases) explains the data nearly as well when a model refitted there
# explains this share of what the estimate does, each over its own overlap, with at least
# MIN_CORRESPONDENCES inliers: a closed loop one lap off explains its overlap as well as the
# estimate (the same share, up to the noise), a repeat that drifts a little per lap slightly less.
MIN_ALIAS_SHARE = 0.8
# model="auto": a homography refitted at F's mapping that explains this share of F's inliers makes
# the pair a plane, a distant scene or one centre, and H its model (as COLMAP classifies two views).
# (The drone recordings' reliable pairs: 1-36 %; synthetic general scenes 3-10 %, planar ones 99-100 %.)
MIN_HOMOGRAPHY_SHARE = 0.8
# Sound: the cross-correlation's peak over the best peak elsewhere (at least 50 ms away); a clap or
# an engine heard by both cameras stands many times above the rest.
MIN_AUDIO_CONTRAST = 1.5
# Sound beside the video: its offset may lag the video's by its travel time (3 ms per metre of path
# difference), never by more than a scene's size: 0.5 s is 170 m.
MAX_SOUND_DELAY = 0.5
# A moving camera's background after the best homography between a frame and an early keyframe
# (the median over the measured frames of the median distance of its followed corners), as a share
# of the picture's width: a camera that turns and zooms leaves LK's noise, 0.0004 of the width on
# the rendered pans and zooms (0.00026 at 1080p); one that sways by a metre before a scene 10-40 m
# away leaves 0.0013 (the median over benchmark/video.py's pairs; 0.0023 on one).
MAX_PARALLAX_SHARE = 0.0008
# A moving camera: the share of its frames whose motion could not be followed.
MAX_LOST_SHARE = 0.05
# A network: a pair's link agrees with the timeline (or a triangle of links with itself) within
# this many frames of the pair's camera b, at the middle of its overlap.
MAX_LINK_RESIDUAL = 2.0


@dataclass
class Assessment:
    """The evidence at the estimate and the reasons it is not reliable (none: reliable)."""

    inliers: np.ndarray  # over camera 1's samples, tracks concatenated
    n_overlap: int
    overlap_share: float
    median_speed: float
    contrast: TimeContrast | None
    reasons: list[str] = field(default_factory=list)
    aliases: list = field(default_factory=list)  # camsync.pair.aliases.Alias: shifts that explain it nearly as well

    @property
    def n_inliers(self) -> int:
        return int(self.inliers.sum())

    @property
    def inlier_ratio(self) -> float:
        return self.n_inliers / self.n_overlap if self.n_overlap else 0.0

    @property
    def reliable(self) -> bool:
        return not self.reasons


def runner_up_contrast(best: float, runner_up: float) -> float:
    """best / runner_up: 0 without a best, infinite without a runner-up."""
    return 0.0 if best <= 0 else float("inf") if runner_up <= 0 else best / runner_up


def significant(larger: float, smaller: float) -> bool:
    """larger exceeds smaller by MIN_SIGNIFICANCE standard deviations of a Poisson count."""
    return larger - smaller >= MIN_SIGNIFICANCE * np.sqrt(max(smaller, 0.0) + 1.0)


def clear_of(best: float, rival: float, contrast: float = MIN_RUNNER_UP_CONTRAST) -> bool:
    """The rule of every comparison of two supports (the search's runner-up, a matching's rival
    mapping, another pairing of the tracks): best is `contrast` times rival, beyond the noise."""
    return runner_up_contrast(best, rival) >= contrast and significant(best, rival)


def minor_spread(points: np.ndarray) -> float:
    """The standard deviation of points across their main axis, px (0 for fewer than 3)."""
    if len(points) < 3:
        return 0.0
    return float(np.sqrt(max(np.linalg.eigvalsh(np.cov(points.T))[0], 0.0)))


def degenerate_spreads(cam1, curves, inliers, beta, rho, threshold) -> list[tuple[int, float]]:
    """(camera, spread) for each camera whose inlier points spread less than MIN_SPREAD_THRESHOLDS
    thresholds across their main axis."""
    if not inliers.any():
        return []
    x2, _ = curve_points(curves, cam1.track_ids[inliers], rho * cam1.frames[inliers] + beta)
    spreads = [(1, minor_spread(cam1.points[inliers])), (2, minor_spread(x2))]
    return [(camera, spread) for camera, spread in spreads if spread < MIN_SPREAD_THRESHOLDS * threshold]


def rival_reasons(best: float, rival: float, subject: str, rival_name: str) -> list[str]:
    """The rule of every comparison with a rival (clear_of), as reasons: best must beat rival
    MIN_RUNNER_UP_CONTRAST times, beyond the noise; "no clear {subject}" otherwise."""
    contrast = runner_up_contrast(best, rival)
    if contrast < MIN_RUNNER_UP_CONTRAST:
        return [f"no clear {subject}: support {best:.0f}, only {contrast:.2f}x the {rival:.0f} of {rival_name}"]
    if not significant(best, rival):
        return [f"no clear {subject}: support {best:.0f} against the {rival:.0f} of {rival_name} is within the noise"]
    return []


def runner_up_reasons(best: float, runner_up: float) -> list[str]:
    """The best candidate's support against the best elsewhere (the runner-up's)."""
    return rival_reasons(best, runner_up, "optimum", "the runner-up")


def time_reasons(inliers: float, shifted: float, away: str) -> list[str]:
    """The inliers at the estimate must outnumber those at a shifted clock (away: how far)
    MIN_TIME_CONTRAST times, beyond the noise: else time does not matter."""
    if clear_of(inliers, shifted, MIN_TIME_CONTRAST):
        return []
    return [f"time does not matter: {inliers:.0f} inliers at beta, {shifted:.0f} {away}"]


def contrast_reasons(contrast: TimeContrast) -> list[str]:
    """time_reasons of the time contrast (camsync.geometry.scoring)."""
    return time_reasons(contrast.inliers, contrast.shifted_inliers, f"{contrast.delta:.1f} frames away")


def overlap_reasons(overlap: int, share: float) -> list[str]:
    """At least MIN_CORRESPONDENCES samples meet at the estimate, and at least MIN_OVERLAP_SHARE of
    the shorter recording."""
    if overlap < MIN_CORRESPONDENCES:
        return [f"only {overlap} correspondences at the estimate (need {MIN_CORRESPONDENCES})"]
    if share < MIN_OVERLAP_SHARE:
        return [f"the overlap holds only {100 * share:.0f} % of the shorter recording"]
    return []


def inlier_ratio_reasons(inlier_ratio: float) -> list[str]:
    """At least MIN_INLIER_RATIO of the overlap are inliers."""
    if inlier_ratio < MIN_INLIER_RATIO:
        return [f"inlier ratio {inlier_ratio:.2f} below {MIN_INLIER_RATIO}"]
    return []


def line_reasons_3d(spread: float) -> list[str]:
    """A camera against a 3D log: the inliers' 3D points spread MIN_TRAJECTORY_SPREAD across their
    main axis."""
    if spread < MIN_TRAJECTORY_SPREAD:
        return [f"the object moves along a line: its inliers spread {spread:.3f} across their main axis"]
    return []


def convergence_reasons(converged: bool, k_max: int) -> list[str]:
    """method="iterative": the walk converges within its k_max steps."""
    return [] if converged else [f"the walk did not converge within k_max={k_max} steps"]


def refinement_reasons(kept_inliers: bool) -> list[str]:
    """The refinement keeps the inliers of the estimate: a chance fit of a short overlap rarely
    survives its own refinement."""
    return [] if kept_inliers else ["the refinement lost the inliers of the estimate"]


def homography_explains(h_inliers: float, f_inliers: float) -> bool:
    """model="auto": H explains at least MIN_HOMOGRAPHY_SHARE of F's inliers."""
    return f_inliers > 0 and h_inliers >= MIN_HOMOGRAPHY_SHARE * f_inliers


def audio_peak_clear(peak: float, elsewhere: float) -> bool:
    """Sound: a correlation peak stands MIN_AUDIO_CONTRAST times above the best elsewhere (a window
    of the recording whose peak does not says nothing of the offset)."""
    return elsewhere <= 0 or peak >= MIN_AUDIO_CONTRAST * elsewhere


def audio_reasons(contrast: float) -> list[str]:
    """Sound: the cross-correlation's peak stands MIN_AUDIO_CONTRAST times above the best elsewhere."""
    if contrast < MIN_AUDIO_CONTRAST:
        return [f"no clear audio peak: it stands only {contrast:.2f}x above the best elsewhere "
                f"(at least {MIN_AUDIO_CONTRAST:g})"]
    return []


def sound_reasons(delay: float) -> list[str]:
    """The sound's offset differs from the video's by at most MAX_SOUND_DELAY (a travel time)."""
    if abs(delay) > MAX_SOUND_DELAY:
        return [f"the sound disagrees with the video by {delay:+.3f} s, more than any travel time "
                f"({MAX_SOUND_DELAY:g} s, {343 * MAX_SOUND_DELAY:.0f} m): one of them is wrong"]
    return []


def camera_motion_reasons(parallax: float, width: int, lost_share: float, lost_spans) -> list[str]:
    """A moving camera's tracks hold where a homography explains its background between a frame and
    an earlier view (the parallax, px, at most MAX_PARALLAX_SHARE of the width) and its motion was followed (at most
    MAX_LOST_SHARE of the frames lost; lost_spans: (first, last) seconds)."""
    reasons = []
    if parallax > MAX_PARALLAX_SHARE * width:
        reasons.append(f"the camera translates: parallax {parallax:.1f} px (the background's residual after the "
                       f"best homography to an earlier view; at most {MAX_PARALLAX_SHARE * width:.1f} px for a camera "
                       f"that turns and zooms about its centre, which one reference view holds)")
    if lost_share > MAX_LOST_SHARE:
        spans = ", ".join(f"{a:.1f}-{b:.1f} s" for a, b in lost_spans[:3]) + (", ..." if len(lost_spans) > 3 else "")
        reasons.append(f"camera motion lost at {spans} ({100 * lost_share:.0f} % of the frames)")
    return reasons


def caveat_reasons(cam1, cam2) -> list[str]:
    """Why either camera's tracks may not hold (camsync.Tracks.caveats), each naming its camera."""
    return [f"camera {k}: {c}" for k, cam in ((1, cam1), (2, cam2)) for c in cam.caveats]


def link_agrees(residual: float) -> bool:
    """A network's rule: a link's residual against the timeline (or a cycle's error) is at most
    MAX_LINK_RESIDUAL frames."""
    return abs(residual) <= MAX_LINK_RESIDUAL


def matching_reasons(matching) -> list[str]:
    """match="auto": no matched track pair, or a matching that does not clearly beat the best
    hypothesis of another mapping (the rival rule)."""
    if matching is None:
        return []
    if not matching.matches:
        return ["no track of camera 1 matches a track of camera 2"]
    return rival_reasons(matching.support, matching.runner_up, "matching", "another mapping's best")


def ambiguous_aliases(inlier_ratio: float, aliases) -> list:
    """The aliases that explain their overlaps nearly as well as the estimate explains its own."""
    return [a for a in aliases
            if a.inliers >= MIN_CORRESPONDENCES and a.inlier_ratio >= MIN_ALIAS_SHARE * inlier_ratio]


def alias_reasons(beta: float, inlier_ratio: float, aliases) -> list[str]:
    """The answer must be unique: no alias explains the data nearly as well (ambiguous_aliases)."""
    if not aliases:
        return []
    best = max(aliases, key=lambda a: a.inlier_ratio)
    others = ", ".join(f"{a.shift:+.1f}" for a in aliases)
    return [f"ambiguous: shifts {beta:+.1f} and {others} explain the data equally ({100 * inlier_ratio:.0f} % "
            f"and {100 * best.inlier_ratio:.0f} % of their overlaps; periodic motion, period {best.period:.0f} "
            f"frames of camera 2)"]


def matching_choice_reasons(matching) -> list[str]:
    """match="auto": the matching must beat every other pairing of the tracks at the same mapping
    (matching.alternative) by the contrast and significance of the runner-up rule. These judge the
    matching and the relative pose only: the mapping is the same either way."""
    if matching is None or not matching.matches or clear_of(matching.support, matching.alternative):
        return []
    return [f"the matching is not unique: another pairing of the tracks explains {matching.alternative:.0f} "
            f"inliers against {matching.support:.0f} at the same mapping (objects alike, such as a formation): "
            f"the mapping holds, which track sees which object and the relative pose do not"]


def assess(pair, solution, options, matching=None, aliases=(), caveats=()) -> Assessment:
    """The rules at the estimate (beta, rho, matrix) of a PreparedPair, after the tracks' caveats
    (caveat_reasons), the strategy's own reasons (solution.reasons) and the matching's
    (match="auto"); aliases: other shifts and what a model refitted there explains
    (camsync.pair.aliases)."""
    cam1, curves = pair.cam1, pair.curves
    beta, rho, matrix = solution.beta, solution.rho, solution.matrix
    speed = median_speed(cam1, curves, beta, rho)
    reasons = list(caveats) + matching_reasons(matching) + list(solution.reasons)
    if solution.supports is not None:
        reasons += runner_up_reasons(*solution.supports)
    if matrix is None:
        reasons.insert(0, "no model found")
        mask, contrast, overlap = np.zeros(cam1.n_samples, bool), None, 0
    else:
        mask, valid = sample_masks(cam1, curves, matrix, beta, rho, options.threshold, options.error)
        contrast = time_contrast(cam1, curves, matrix, beta, rho, threshold=options.threshold,
                                 error=options.error, speed=speed)
        overlap = int(valid.sum())
    shorter = min(cam1.n_samples, pair.cam2.n_samples / rho)
    share = overlap / shorter if shorter > 0 else 0.0
    result = Assessment(mask, overlap, share, speed, contrast, reasons)
    reasons += overlap_reasons(overlap, share)
    if speed < MIN_SPEED:
        reasons.append(f"too little motion: median {speed:.2f} px/frame")
    reasons += inlier_ratio_reasons(result.inlier_ratio)
    result.aliases = ambiguous_aliases(result.inlier_ratio, aliases)
    reasons += alias_reasons(beta, result.inlier_ratio, result.aliases)
    for camera, points in degenerate_spreads(cam1, curves, mask, beta, rho, options.threshold):
        reasons.append(f"the inliers lie on a line or a point in camera {camera} (spread {points:.1f} px across "
                       f"it): they determine no {options.model}, and a model that fits any shift along them fits")
    if contrast is not None:
        reasons += contrast_reasons(contrast) or refit_reasons(pair, contrast, beta, rho, options)
    reasons += mapping_std_reasons(solution, cam1.frames[mask])
    return result


def mapping_std_reasons(solution, inlier_frames: np.ndarray) -> list[str]:
    """The mapping's standard error at the first and last inlier frame must stay within
    MAX_MAPPING_STD (none known: no reason)."""
    if not len(inlier_frames):
        return []
    std = float(np.max(solution.mapping_std([inlier_frames.min(), inlier_frames.max()])))
    if std > MAX_MAPPING_STD:
        return [f"the mapping is uncertain: its standard error reaches {std:.2f} frames over the inliers "
                f"(at most {MAX_MAPPING_STD:.2f})"]
    return []


def refit_reasons(pair, contrast: TimeContrast, beta: float, rho: float, options) -> list[str]:
    """A model refitted REFIT_DELTAS deltas away must explain fewer samples than the estimate does,
    by MIN_TIME_CONTRAST and beyond the noise: else the shift is not observable."""
    shift = REFIT_DELTAS * contrast.delta
    shifted = max(refit_inliers(pair.cam1, pair.curves, options.model, beta + s * shift, rho,
                                threshold=options.threshold, error=options.error, seed=options.seed)
                  for s in (-1.0, 1.0))
    if not clear_of(contrast.inliers, shifted, MIN_TIME_CONTRAST):
        return [f"time is not observable: a {options.model} refitted {shift:.1f} frames away explains "
                f"{shifted} samples against {contrast.inliers} at beta"]
    return []
