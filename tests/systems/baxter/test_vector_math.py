"""The plain-numpy rotation and cross-product helpers against Drake's and numpy's own."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RotationMatrix

from apprentice.systems.baxter.vector_math import cross, log_rotation


@pytest.mark.parametrize("angle", [0.0, 1e-9, 0.01, 0.5, 2.0, 3.1])
def test_log_rotation_is_drakes_axis_times_angle(angle):
    rng = np.random.default_rng(int(angle * 1000))
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    R = RotationMatrix(AngleAxis(angle, axis)).matrix()
    np.testing.assert_allclose(log_rotation(R), angle * axis, atol=1e-9)


def test_cross_is_numpys():
    a, b = np.array([0.3, -1.2, 2.0]), np.array([-0.7, 0.1, 0.4])
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-15)
