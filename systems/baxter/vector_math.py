"""Small 3-vector and rotation helpers in plain numpy, for code that runs every few plant steps.

A pydrake object built from Python (``RotationMatrix``, ``AngleAxis``) or a call of numpy's
``cross`` costs microseconds; the suction cup's force (every plant step) and the differential
IK's pose error (every solve) use these instead.
"""

import numpy as np


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for 3-vectors (numpy's ``cross`` costs tens of microseconds a call)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def log_rotation(R: np.ndarray) -> np.ndarray:
    """The rotation vector (axis times angle) of a 3x3 rotation matrix, for angles below pi."""
    w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    sine = float(np.sqrt(w @ w))
    if sine < 1e-12:
        return w
    return w * (np.arctan2(sine, 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)) / sine)
