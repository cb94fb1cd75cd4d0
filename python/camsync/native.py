"""The C++ core (camsync._core) as the package sees it, and the one module that imports it: typed
options and reports (RansacOptions, RansacStats, TimedModelFit, CameraFit, RefinementOptions,
RefinementReport, RefinedModel, SolverInfo, MixtureBackground) and functions with numpy arrays in
and out."""

from __future__ import annotations

from . import _core

RansacOptions = _core.RansacOptions
RefinementOptions = _core.RefinementOptions
TimedModelFit = _core.TimedModelFit
CameraFit = _core.CameraFit
RefinedModel = _core.RefinedModel
SolverInfo = _core.SolverInfo
MixtureBackground = _core.MixtureBackground

ransac = _core.ransac
ransac_camera = _core.ransac_camera
refine = _core.refine
errors = _core.errors
solver_registry = _core.solver_registry
interpolate_linear = _core.interpolate_linear
linear_correspondences = _core.linear_correspondences
smallest_eigenvalues = _core.smallest_eigenvalues
downscale, find_blobs = _core.downscale, _core.find_blobs
# The minimal and classical solvers, one to one with the C++ names (camsync.solvers documents them).
f_beta_8pt, f_beta_9pt, h_beta_5pt = _core.f_beta_8pt, _core.f_beta_9pt, _core.h_beta_5pt
f_7pt, f_8pt, h_4pt = _core.f_7pt, _core.f_8pt, _core.h_4pt
p_beta_6pt, pose_beta_3p5pt = _core.p_beta_6pt, _core.pose_beta_3p5pt


def ransac_options(**values) -> RansacOptions:
    """A RansacOptions with the given fields set, the core's defaults elsewhere."""
    return _filled(RansacOptions(), values)


def refinement_options(**values) -> RefinementOptions:
    """A RefinementOptions with the given fields set, the core's defaults elsewhere."""
    return _filled(RefinementOptions(), values)


def _filled(options, values: dict):
    for name, value in values.items():
        if not hasattr(options, name):
            raise ValueError(f"{type(options).__name__} has no option {name!r}")
        setattr(options, name, value)
    return options
