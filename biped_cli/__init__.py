"""biped: reproduce the thesis's Q-learning biped on PyBullet physics and OpenCV vision."""

__version__ = "0.1.0"
