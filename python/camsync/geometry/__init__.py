"""The two-view geometry of unsynchronized cameras: models and the solver table, robust
estimation, scoring, the time scale, cameras and their calibration files, the relative pose."""
