"""A camera against a 3D log of the filmed object: the pose and clock mapping from 2D-3D
correspondences, the shift prior, the result."""
