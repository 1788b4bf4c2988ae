"""DifferentialIK: turns the skill executor's desired tip pose into right-arm joint commands.

The maths of Drake's ``DifferentialInverseKinematicsIntegrator`` (its QP,
``DoDifferentialInverseKinematics``, with joint position and velocity limits), in the loop and
gated: Drake's integrator solves its QP every period even while a ``PortSwitch`` does not
select it (about 0.2 CPU-s per simulated second, measured on the development machine), so
this one solves only while ``arm_mode`` selects the pose command. In joint mode it follows
the measured arm (the integrator's ``use_robot_state``), so the command does not jump when
the pose mode begins.

Every period it aims the commanded joints at the desired pose (the desired tip velocity fed
forward, the pose error closed over ``CORRECTION_TIME``) and outputs ``desired_state``: the
commanded joints moving in between at a joint velocity that ramps over the period from the
previous solution to the new one (the right arm; the left arm parked), so that the PD
controller's desired velocity never steps.
"""

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsParameters,
    DifferentialInverseKinematicsStatus,
    DoDifferentialInverseKinematics,
)
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import BasicVector, InputPortIndex, LeafSystem

from apprentice.systems.baxter.arm_planner import ARM_DOF, IK_SEED, LEFT_ARM_PARK
from apprentice.systems.baxter.tip_command import TipCommand
from apprentice.systems.baxter.vector_math import log_rotation

CORRECTION_TIME = 0.1
"""Over how long (s) the commanded joints close an error between the commanded and the desired
tip pose (the desired velocity is fed forward): closing it within one period turned a line's
first small orientation error into a joint-velocity step and a 30-40 N m shoulder torque jump."""


def _pose_error(X_desired: RigidTransform, X_now: RigidTransform) -> np.ndarray:
    """[rotation vector; translation] taking ``X_now`` to ``X_desired``, in the world frame."""
    R_error = X_desired.rotation().matrix() @ X_now.rotation().matrix().T
    return np.concatenate([log_rotation(R_error), X_desired.translation() - X_now.translation()])


class DifferentialIK(LeafSystem):
    """Inputs ``robot_state`` (the Baxter's [q; v]), ``tip_command`` (TipCommand) and
    ``arm_mode`` (the switch's selected InputPortIndex); output ``desired_state``."""

    def __init__(
        self,
        control_plant,
        pose_port: InputPortIndex,
        velocity_limits: np.ndarray,
        start_arm: np.ndarray,
        period: float,
    ):
        """``control_plant``: the Baxter alone (the gravity compensation's plant);
        ``pose_port``: the switch input this system feeds (pose mode when selected);
        ``start_arm``: the arm's joints at an episode's start (the default command);
        ``period``: how often (s) it solves its QP (the station's ``diff_ik_period``)."""
        super().__init__()
        self._plant = control_plant
        self._scratch = control_plant.CreateDefaultContext()
        self._tip = control_plant.GetFrameByName("right_suction_tip")
        self._pose_port = int(pose_port)
        params = DifferentialInverseKinematicsParameters(ARM_DOF, ARM_DOF)
        self._period = period
        params.set_time_step(period)
        lower = control_plant.GetPositionLowerLimits()[:ARM_DOF]
        upper = control_plant.GetPositionUpperLimits()[:ARM_DOF]
        params.set_joint_position_limits((lower, upper))
        params.set_joint_velocity_limits((-velocity_limits, velocity_limits))
        params.set_nominal_joint_position(IK_SEED)
        params.set_joint_centering_gain(0.05 * np.eye(ARM_DOF))
        self._params = params
        self._robot_state = self.DeclareVectorInputPort(
            "robot_state", control_plant.num_multibody_states()
        )
        self._command = self.DeclareAbstractInputPort("tip_command", Value(TipCommand()))
        self._mode = self.DeclareAbstractInputPort("arm_mode", Value(InputPortIndex(0)))
        # [q at the last update (7), the velocity solved then (7), the one solved before (7),
        # time of the last update]
        self._state = self.DeclareDiscreteState(
            np.concatenate([start_arm, np.zeros(2 * ARM_DOF), [0.0]])
        )
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort(
            "desired_state",
            4 * ARM_DOF,
            self._calc_desired,
            prerequisites_of_calc={self.time_ticket(), self.xd_ticket()},
        )

    def set_arm(self, context, q_arm: np.ndarray) -> None:
        """Command the arm to hold ``q_arm`` from now on (a new episode)."""
        context.get_mutable_discrete_state(self._state).SetFromVector(
            np.concatenate([q_arm, np.zeros(2 * ARM_DOF), [context.get_time()]])
        )

    def _commanded(self, context) -> tuple:
        """The commanded right-arm joints and joint velocities now: the velocity goes from the
        one solved before to the one solved last over a period (a ramp, so the PD's desired
        velocity never steps), the joints its integral from the last update."""
        x = context.get_discrete_state(self._state).value()
        q, v, v_before = x[:ARM_DOF], x[ARM_DOF : 2 * ARM_DOF], x[2 * ARM_DOF : 3 * ARM_DOF]
        elapsed = context.get_time() - x[-1]
        ramp = min(elapsed, self._period)
        change = v - v_before
        velocity = v_before + change * (ramp / self._period)
        joints = (
            q + v_before * elapsed + change * (ramp * ramp / (2 * self._period) + elapsed - ramp)
        )
        return joints, velocity

    def commanded(self, context) -> np.ndarray:
        """The commanded right-arm joints now."""
        return self._commanded(context)[0]

    def _update(self, context, discrete_state) -> None:
        time = context.get_time()
        if int(self._mode.Eval(context)) != self._pose_port:
            q = self._robot_state.Eval(context)[:ARM_DOF]
            discrete_state.set_value(
                self._state, np.concatenate([q, np.zeros(2 * ARM_DOF), [time]])
            )
            return
        q, v_now = self._commanded(context)
        command = self._command.Eval(context)
        full_q = np.concatenate([q, LEFT_ARM_PARK])
        self._plant.SetPositions(self._scratch, full_q)
        X_now = self._plant.CalcRelativeTransform(
            self._scratch, self._plant.world_frame(), self._tip
        )
        V = command.V_WT + _pose_error(command.X_WT, X_now) / max(self._period, CORRECTION_TIME)
        J = self._plant.CalcJacobianSpatialVelocity(
            self._scratch,
            JacobianWrtVariable.kV,
            self._tip,
            [0, 0, 0],
            self._plant.world_frame(),
            self._plant.world_frame(),
        )[:, :ARM_DOF]
        result = DoDifferentialInverseKinematics(q, np.zeros(ARM_DOF), V, J, self._params)
        v = np.zeros(ARM_DOF)  # no solution (e.g. at a joint limit): hold where it is
        if result.status != DifferentialInverseKinematicsStatus.kNoSolutionFound:
            v = np.asarray(result.joint_velocities).reshape(-1)
        discrete_state.set_value(self._state, np.concatenate([q, v, v_now, [time]]))

    def _calc_desired(self, context, output: BasicVector) -> None:
        joints, velocity = self._commanded(context)
        output.SetFromVector(np.concatenate([joints, LEFT_ARM_PARK, velocity, np.zeros(ARM_DOF)]))
