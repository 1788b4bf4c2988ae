"""FreeBodyReader against Drake's own kinematics, for a tumbling, moving free body."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia

from apprentice.systems.baxter.free_body import FreeBodyReader


def _plant_with_two_free_bodies():
    plant = MultibodyPlant(0.0)
    inertia = SpatialInertia.SolidBoxWithMass(0.1, 0.1, 0.05, 0.02)
    first = plant.AddRigidBody("first", inertia)
    second = plant.AddRigidBody("second", inertia)
    plant.Finalize()
    return plant, first, second


def test_pose_and_velocity_read_from_the_state_match_drakes_kinematics():
    plant, first, second = _plant_with_two_free_bodies()
    context = plant.CreateDefaultContext()
    for body, rpy, p, w, v in (
        (first, [0.3, -1.1, 2.0], [0.1, -0.2, 0.9], [0.5, -2.0, 1.5], [0.2, 0.0, -0.3]),
        (second, [-2.5, 0.4, -0.7], [-0.4, 0.3, 0.1], [-1.0, 0.25, 3.0], [-0.1, 0.6, 0.05]),
    ):
        plant.SetFreeBodyPose(context, body, RigidTransform(RollPitchYaw(rpy), p))
        plant.SetFreeBodySpatialVelocity(context, body, SpatialVelocity(w, v))
    x = plant.GetPositionsAndVelocities(context)
    for body in (first, second):
        reader = FreeBodyReader(plant, body)
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        V_WB = plant.EvalBodySpatialVelocityInWorld(context, body)
        np.testing.assert_allclose(reader.rotation(x), X_WB.rotation().matrix(), atol=1e-12)
        np.testing.assert_allclose(reader.position(x), X_WB.translation(), atol=1e-12)
        np.testing.assert_allclose(reader.pose(x).GetAsMatrix4(), X_WB.GetAsMatrix4(), atol=1e-12)
        np.testing.assert_allclose(reader.angular_velocity(x), V_WB.rotational(), atol=1e-12)
        np.testing.assert_allclose(reader.velocity(x), V_WB.translational(), atol=1e-12)


def test_a_body_that_is_not_free_is_refused_by_name():
    plant, first, _ = _plant_with_two_free_bodies()
    with pytest.raises(ValueError, match="world is not a free body"):
        FreeBodyReader(plant, plant.world_body())
