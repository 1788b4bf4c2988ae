"""DifferentialIK: turns the skill executor's desired tip pose into right-arm joint commands.

The maths of Drake's ``DifferentialInverseKinematicsIntegrator`` (its QP,
``DoDifferentialInverseKinematics``, with joint position and velocity limits), in the loop and
gated: Drake's integrator solves its QP every period even while a ``PortSwitch`` does not
select it (about 0.2 CPU-s per simulated second here, SPEC 6.1), so this one solves only while
``arm_mode`` selects the pose command. In joint mode it follows the measured arm (the
integrator's ``use_robot_state``), so the command does not jump when the pose mode begins.

Every ``period`` (about 20 ms, a whole number of plant steps) ``DifferentialIKSolver`` aims the
commanded joints at the desired pose one period ahead (the pose plus the desired tip velocity
times the period) and holds the solved joint velocities until the next solve. In between, the
commanded joints move at those velocities: ``desired_state`` is q_k + v_k (t - t_k) at every
plant step (the right arm; the left arm parked). The plant reads it every step, so it is
computed by Drake's own systems, not by a Python call per step: a discrete integrator of the
solved velocity at the plant's step, plus an offset that the solver sets at each solve so that
the sum is exactly that line (``DifferentialIK``, the Diagram of the four).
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
from pydrake.systems.framework import Diagram, DiagramBuilder, InputPortIndex, LeafSystem
from pydrake.systems.primitives import Adder, ConstantVectorSource, LinearSystem, Multiplexer

from apprentice.systems.baxter.arm_planner import ARM_DOF, IK_SEED, LEFT_ARM_PARK
from apprentice.systems.baxter.tip_command import TipCommand

PERIOD = 0.02
"""The QP's period (s) with the default 4 ms plant step: 50 Hz, as the offline integrator of
the old design stepped (``solve_period``)."""


def _pose_error(X_desired: RigidTransform, X_now: RigidTransform) -> np.ndarray:
    """[rotation vector; translation] taking ``X_now`` to ``X_desired``, in the world frame."""
    angle_axis = (X_desired.rotation() @ X_now.rotation().inverse()).ToAngleAxis()
    return np.concatenate(
        [angle_axis.axis() * angle_axis.angle(), X_desired.translation() - X_now.translation()]
    )


def solve_period(time_step: float) -> float:
    """The solver's period: the whole number of plant steps nearest ``PERIOD``."""
    return time_step * max(1, round(PERIOD / time_step))


class DifferentialIKSolver(LeafSystem):
    """Inputs ``robot_state`` (the Baxter's [q; v]), ``tip_command`` (TipCommand),
    ``arm_mode`` (the switch's selected InputPortIndex) and ``integrated`` (the velocity
    integrator's state); outputs ``joint_velocity`` (the solved right-arm velocities) and
    ``offset`` (what, added to ``integrated``, gives the commanded joints at every plant
    step)."""

    def __init__(
        self,
        control_plant,
        pose_port: InputPortIndex,
        velocity_limits: np.ndarray,
        start_arm: np.ndarray,
        time_step: float,
    ):
        """``control_plant``: the Baxter alone (the gravity compensation's plant);
        ``pose_port``: the switch input this system feeds (pose mode when selected);
        ``start_arm``: the arm's joints at an episode's start (the default command);
        ``time_step``: the plant's (and the integrator's) step."""
        super().__init__()
        self._plant = control_plant
        self._scratch = control_plant.CreateDefaultContext()
        self._tip = control_plant.GetFrameByName("right_suction_tip")
        self._pose_port = int(pose_port)
        self._time_step = time_step
        self.period = solve_period(time_step)
        params = DifferentialInverseKinematicsParameters(ARM_DOF, ARM_DOF)
        params.set_time_step(self.period)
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
        self._integrated = self.DeclareVectorInputPort("integrated", ARM_DOF)
        # [q at the last solve (7), time of the last solve]; the solved velocity; the offset.
        self._last = self.DeclareDiscreteState(np.concatenate([start_arm, [0.0]]))
        self._velocity = self.DeclareDiscreteState(ARM_DOF)
        self._offset = self.DeclareDiscreteState(np.asarray(start_arm, dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(self.period, 0.0, self._update)
        self.DeclareStateOutputPort("joint_velocity", self._velocity)
        self.DeclareStateOutputPort("offset", self._offset)

    def set_arm(self, context, q_arm: np.ndarray) -> None:
        """Command the arm to hold ``q_arm`` from now on (a new episode), the integrator
        having been zeroed."""
        context.get_mutable_discrete_state(self._last).SetFromVector(
            np.concatenate([q_arm, [context.get_time()]])
        )
        context.get_mutable_discrete_state(self._velocity).SetZero()
        context.get_mutable_discrete_state(self._offset).SetFromVector(q_arm)

    def commanded(self, context) -> np.ndarray:
        """The commanded right-arm joints now."""
        last = context.get_discrete_state(self._last).value()
        velocity = context.get_discrete_state(self._velocity).value()
        return last[:ARM_DOF] + velocity * (context.get_time() - last[-1])

    def _update(self, context, discrete_state) -> None:
        time = context.get_time()
        if int(self._mode.Eval(context)) != self._pose_port:
            q, v = self._robot_state.Eval(context)[:ARM_DOF], np.zeros(ARM_DOF)
        else:
            q = self.commanded(context)
            v = self._solve(q, self._command.Eval(context))
        # The integrator steps at this instant too, with the velocity held so far; from the
        # next plant step on it adds v per step: the offset makes integrated + offset equal
        # q + v (t - time) at every plant step until the next solve.
        held = context.get_discrete_state(self._velocity).value()
        offset = q + v * self._time_step - self._integrated.Eval(context) - held * self._time_step
        discrete_state.set_value(self._last, np.concatenate([q, [time]]))
        discrete_state.set_value(self._velocity, v)
        discrete_state.set_value(self._offset, offset)

    def _solve(self, q: np.ndarray, command: TipCommand) -> np.ndarray:
        """The joint velocities that take the tip from where ``q`` puts it to the commanded
        pose one period ahead (zero where the QP has no solution, e.g. at a joint limit)."""
        self._plant.SetPositions(self._scratch, np.concatenate([q, LEFT_ARM_PARK]))
        X_now = self._plant.CalcRelativeTransform(
            self._scratch, self._plant.world_frame(), self._tip
        )
        V = command.V_WT + _pose_error(command.X_WT, X_now) / self.period
        J = self._plant.CalcJacobianSpatialVelocity(
            self._scratch,
            JacobianWrtVariable.kV,
            self._tip,
            [0, 0, 0],
            self._plant.world_frame(),
            self._plant.world_frame(),
        )[:, :ARM_DOF]
        result = DoDifferentialInverseKinematics(q, np.zeros(ARM_DOF), V, J, self._params)
        if result.status == DifferentialInverseKinematicsStatus.kNoSolutionFound:
            return np.zeros(ARM_DOF)
        return np.asarray(result.joint_velocities).reshape(-1)


class DifferentialIK(Diagram):
    """The solver and the Drake systems that turn its velocities into the arm's desired state
    at every plant step. Inputs ``robot_state``, ``tip_command``, ``arm_mode`` (the solver's);
    output ``desired_state`` ([q; v] of both arms: the right arm commanded, the left parked)."""

    def __init__(
        self,
        control_plant,
        pose_port: InputPortIndex,
        velocity_limits: np.ndarray,
        start_arm: np.ndarray,
        time_step: float,
    ):
        """Arguments: see ``DifferentialIKSolver``."""
        super().__init__()
        builder = DiagramBuilder()
        solver = builder.AddNamedSystem(
            "solver",
            DifferentialIKSolver(control_plant, pose_port, velocity_limits, start_arm, time_step),
        )
        eye = np.eye(ARM_DOF)
        integrator = builder.AddNamedSystem(
            "velocity_integrator",
            LinearSystem(eye, time_step * eye, eye, 0 * eye, time_period=time_step),
        )
        commanded = builder.AddNamedSystem("commanded_joints", Adder(2, ARM_DOF))
        parked = builder.AddNamedSystem("left_arm_parked", ConstantVectorSource(LEFT_ARM_PARK))
        still = builder.AddNamedSystem("left_arm_still", ConstantVectorSource(np.zeros(ARM_DOF)))
        desired = builder.AddNamedSystem("desired_state", Multiplexer([ARM_DOF] * 4))
        velocity = solver.GetOutputPort("joint_velocity")
        builder.Connect(velocity, integrator.get_input_port())
        builder.Connect(integrator.get_output_port(), solver.GetInputPort("integrated"))
        builder.Connect(integrator.get_output_port(), commanded.get_input_port(0))
        builder.Connect(solver.GetOutputPort("offset"), commanded.get_input_port(1))
        for index, source in enumerate(
            (
                commanded.get_output_port(),
                parked.get_output_port(),
                velocity,
                still.get_output_port(),
            )
        ):
            builder.Connect(source, desired.get_input_port(index))
        for name in ("robot_state", "tip_command", "arm_mode"):
            builder.ExportInput(solver.GetInputPort(name), name)
        builder.ExportOutput(desired.get_output_port(), "desired_state")
        builder.BuildInto(self)
        self.solver, self._integrator = solver, integrator

    def set_arm(self, context, q_arm: np.ndarray) -> None:
        """Command the arm to hold ``q_arm`` from now on (a new episode); ``context``: this
        Diagram's."""
        integrator = self.GetMutableSubsystemContext(self._integrator, context)
        integrator.get_mutable_discrete_state(0).SetZero()
        self.solver.set_arm(self.GetMutableSubsystemContext(self.solver, context), q_arm)
