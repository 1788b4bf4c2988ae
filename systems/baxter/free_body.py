"""FreeBodyReader: a free object's pose and velocity read straight from the plant's state vector.

The sponge and the cup are free bodies: Drake gives each a quaternion floating joint, whose
positions in the plant's state are the body's orientation (w, x, y, z) and its origin's
position in the world, and whose velocities are its angular velocity and its origin's
velocity, both in the world frame. Reading them there costs a few plain-numpy operations; the
same through a scratch context (set the state, evaluate the kinematics, convert the
transforms) costs tens of microseconds, and the suction cup and the dirt read them every few
milliseconds of simulated time.
"""

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix


class FreeBodyReader:
    """Where ``body`` (a floating body of ``plant``, finalized) sits in the plant's state."""

    def __init__(self, plant, body):
        if not body.is_floating_base_body():
            raise ValueError(f"{body.name()} is not a free body: it has no floating joint")
        self._q = body.floating_positions_start()
        self._v = plant.num_positions() + body.floating_velocities_start_in_v()

    def position(self, x: np.ndarray) -> np.ndarray:
        """The body origin's position in the world, from the plant's state ``x`` ([q; v])."""
        return x[self._q + 4 : self._q + 7]

    def rotation(self, x: np.ndarray) -> np.ndarray:
        """The body's orientation in the world as a 3x3 rotation matrix."""
        quaternion = x[self._q : self._q + 4]
        w, a, b, c = quaternion / np.sqrt(quaternion @ quaternion)
        return np.array(
            [
                [1 - 2 * (b * b + c * c), 2 * (a * b - c * w), 2 * (a * c + b * w)],
                [2 * (a * b + c * w), 1 - 2 * (a * a + c * c), 2 * (b * c - a * w)],
                [2 * (a * c - b * w), 2 * (b * c + a * w), 1 - 2 * (a * a + b * b)],
            ]
        )

    def pose(self, x: np.ndarray) -> RigidTransform:
        """The body's pose in the world."""
        return RigidTransform(RotationMatrix(self.rotation(x)), self.position(x))

    def angular_velocity(self, x: np.ndarray) -> np.ndarray:
        """The body's angular velocity in the world frame."""
        return x[self._v : self._v + 3]

    def velocity(self, x: np.ndarray) -> np.ndarray:
        """The body origin's translational velocity in the world frame."""
        return x[self._v + 3 : self._v + 6]
