"""JointTrajectorySource: the arm's desired joint state, read off the current trajectory.

The Baxter's joint actuators run Drake's implicit PD (SAP) towards the desired state on the
plant's ``desired_state`` input; gravity is handled by a feed-forward torque on the actuation
input. This system supplies the desired state: the right arm follows the trajectory the
``ActionExecutor`` last handed over (held at its end value once it is over), the left arm stays
parked. The trajectory lives in the system's abstract state, so the executor swaps it between
motions through the context.
"""

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import LeafSystem
from pydrake.trajectories import PiecewisePolynomial


class TimedTrajectory:
    """A right-arm joint trajectory and the simulation time at which it starts."""

    def __init__(self, trajectory: PiecewisePolynomial, start_time: float):
        self.trajectory = trajectory
        self.start_time = start_time
        self.derivative = trajectory.MakeDerivative()

    def value(self, time: float) -> tuple:
        t = min(max(time - self.start_time, self.trajectory.start_time()),
                self.trajectory.end_time())
        moving = self.start_time <= time <= self.start_time + self.trajectory.end_time()
        velocity = self.derivative.value(t).ravel() if moving else np.zeros(
            self.trajectory.rows())
        return self.trajectory.value(t).ravel(), velocity

    def end_time(self) -> float:
        return self.start_time + self.trajectory.end_time()


def hold(q_arm: np.ndarray, time: float = 0.0) -> TimedTrajectory:
    """A trajectory that keeps the arm at ``q_arm``."""
    return TimedTrajectory(PiecewisePolynomial(np.asarray(q_arm).reshape(-1, 1)), time)


class JointTrajectorySource(LeafSystem):
    """Output ``desired_state``: [q; v] of both arms (right arm tracking, left arm parked)."""

    def __init__(self, initial_arm: np.ndarray, parked_arm: np.ndarray):
        super().__init__()
        self._parked = np.asarray(parked_arm, dtype=float)
        self._state_index = self.DeclareAbstractState(Value(hold(initial_arm)))
        size = 2 * (len(initial_arm) + len(parked_arm))
        self.DeclareVectorOutputPort("desired_state", size, self._calc_desired,
                                     prerequisites_of_calc={self.time_ticket(),
                                                            self.xa_ticket()})

    def set_trajectory(self, context, trajectory: TimedTrajectory) -> None:
        """Make the right arm follow ``trajectory`` (called on this system's context)."""
        context.get_mutable_abstract_state(self._state_index).set_value(trajectory)

    def trajectory(self, context) -> TimedTrajectory:
        return context.get_abstract_state(self._state_index).get_value()

    def _calc_desired(self, context, output) -> None:
        q, v = self.trajectory(context).value(context.get_time())
        zeros = np.zeros_like(self._parked)
        output.SetFromVector(np.concatenate([q, self._parked, v, zeros]))
