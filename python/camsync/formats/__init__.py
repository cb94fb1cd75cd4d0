"""File formats: track files in and out, the drone dataset's files, exports for OpenCV and
COLMAP."""
