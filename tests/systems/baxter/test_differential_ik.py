"""DifferentialIK's command between two solves: the joint velocity ramps from the previous
solution to the new one over a period, so the PD controller's desired velocity never steps, and
the commanded joints are its integral."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import InputPortIndex

from apprentice.models.drake_models import add_baxter, register_models
from apprentice.systems.baxter.arm_planner import ARM_DOF, IK_SEED
from apprentice.systems.baxter.differential_ik import DifferentialIK

PERIOD = 0.02


@pytest.fixture(scope="module")
def diff_ik():
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    register_models(parser)
    add_baxter(plant, parser)
    plant.Finalize()
    limits = plant.GetVelocityUpperLimits()[:ARM_DOF]
    return plant, DifferentialIK(plant, InputPortIndex(1), limits, IK_SEED, PERIOD)


def test_the_commanded_velocity_ramps_between_solutions(diff_ik):
    plant, system = diff_ik
    context = system.CreateDefaultContext()
    q0 = IK_SEED
    v_before, v = np.full(ARM_DOF, 0.1), np.full(ARM_DOF, 0.5)
    t0 = 1.0
    context.SetDiscreteState(np.concatenate([q0, v, v_before, [t0]]))
    port = system.GetOutputPort("desired_state")

    def desired(t):
        context.SetTime(t)
        x = port.Eval(context)
        return x[:ARM_DOF], x[2 * ARM_DOF : 3 * ARM_DOF]

    joints, velocity = desired(t0)
    np.testing.assert_allclose(velocity, v_before)  # continuous with the previous solution
    np.testing.assert_allclose(joints, q0)
    joints, velocity = desired(t0 + PERIOD / 2)
    np.testing.assert_allclose(velocity, (v + v_before) / 2)
    np.testing.assert_allclose(joints, q0 + v_before * PERIOD / 2 + (v - v_before) * PERIOD / 8)
    joints, velocity = desired(t0 + PERIOD)
    np.testing.assert_allclose(velocity, v)
    np.testing.assert_allclose(joints, q0 + (v + v_before) * PERIOD / 2)
