"""TipCommand: the skill executor's desired suction-tip pose, for differential IK."""

import dataclasses

import numpy as np
from pydrake.math import RigidTransform


@dataclasses.dataclass(frozen=True)
class TipCommand:
    """The desired pose of the suction tip in the world now, ``X_WT``, and its desired spatial
    velocity ``V_WT`` ([angular; linear], world frame), the feed-forward of differential IK."""

    X_WT: RigidTransform = dataclasses.field(default_factory=RigidTransform)
    V_WT: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(6))
