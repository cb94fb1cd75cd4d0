"""The two-view geometry of unsynchronized cameras: models and the solver table, robust
solution, scoring, the time scale, cameras and their calibration files, the relative pose."""
