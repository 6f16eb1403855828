"""lvla: the reference open implementation of Logic-VLA (STL-conditioned VLA post-training)."""

__version__ = "0.1.0"
