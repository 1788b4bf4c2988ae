"""SkillExecutor: the Baxter's skill state machine, a LeafSystem of the one station Diagram.

On a new ``command`` (ActionCommand, one run) its periodic event plans the action
(``SkillPlanner``: OMPL for a ``go`` runs inside the event) and then, event by event, walks the
plan's steps, driving the arm (joint trajectory or tip path through ``DifferentialIK``) and the
suction cup. It publishes ``observation`` with ``step`` bumped when an action ends;
``succeeded`` only when the steps ran, the action's effect is there in the plant
(``skills.effect_failure``) and the estimated state changed, else ``last_failure`` says why.

``RESET`` teleports the scene, which no system may do to another's state: the executor ends its
event with a termination status and the driver calls the station's reset on the Context
(``BaxterStation.handle_termination``). OMPL is seeded for each plan from the run's key and the
observation's step, so a run replays identically after a Context snapshot and on any worker.

The ports, the post-conditions, the episodes and the keyed planning are in
docs/baxter_station.md (*How an action runs*, *Keyed planning*, *Episodes*).
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.systems.framework import EventStatus, InputPortIndex, LeafSystem
from pydrake.trajectories import PiecewisePolynomial

from apprentice.systems.baxter.arm_planner import ARM_DOF, LEFT_ARM_PARK, R_TIP_DOWN
from apprentice.systems.baxter.skills import PRESS_SPEED, effect_failure
from apprentice.systems.baxter.task_state_estimator import SceneReading
from apprentice.systems.baxter.tip_command import TipCommand
from apprentice.systems.task import counter_rng
from apprentice.systems.task.messages import NO_ACTION, RESET, ActionCommand, Observation
from apprentice.systems.task.task_model import FINAL, START, STATE_CODE, TaskState, reward

PERIOD = 0.012
"""How often (s) the executor looks at its command and its steps (a multiple of the plant's
default 4 ms step, so that its events fall on plant steps and add no Simulator steps)."""
ADMITTANCE = 0.01
"""m/s of tip height per N of pressing-force error while pressing and wiping."""
PRESS_REACHED = 0.95
"""The press has found its force at this share of the target: the admittance approaches the
target from below and, where the contact does not chatter, only ever nears it."""
PRESS_TIME = 3.0
"""The longest (s) a press may look for its force before the ``clean`` gives up (going down at
``PRESS_SPEED`` the tip passes ``press_depth`` well within it)."""
LINE_RAMP = 0.1
"""How long (s) a straight tip motion takes to reach its full speed, and to stop."""
PLAN_STREAM = 200
"""The counter_rng stream of the OMPL seeds (the learning systems use low streams)."""


def plan_seed(key: int, step: int) -> int:
    """OMPL's seed for the plan made at observation ``step`` of the run with ``key``."""
    u = counter_rng.uniform(np.array([key], dtype=np.uint64), np.array([step]), PLAN_STREAM)[0]
    return 1 + int(u * (2**31 - 2))


def line_progress(elapsed: float, duration: float) -> tuple[float, float]:
    """How far along a straight tip motion of ``duration`` s the tip is ``elapsed`` s after its
    start (0 to 1) and how fast that share grows (1/s): a trapezoidal profile that speeds up and
    slows down over ``LINE_RAMP`` s (half the motion, if shorter), so that the arm's joints see
    no step in velocity at a line's or a stroke's ends (a step makes torque jumps)."""
    if duration <= 0.0 or elapsed >= duration:
        return 1.0, 0.0
    if elapsed <= 0.0:
        return 0.0, 0.0
    ramp = min(LINE_RAMP, duration / 2)
    peak = 1.0 / (duration - ramp)  # the share per second at full speed
    if elapsed < ramp:
        return 0.5 * peak * elapsed**2 / ramp, peak * elapsed / ramp
    left = duration - elapsed
    if left < ramp:
        return 1.0 - 0.5 * peak * left**2 / ramp, peak * left / ramp
    return peak * (elapsed - ramp / 2), peak


@dataclasses.dataclass
class Tracking:
    """The tip's tracking error (m) along the table (x, y) during wiping strokes: the largest,
    and the sum of squares over ``samples`` executor periods (for an RMS). (The height is
    force-controlled: its command lies below the tip by the arm's compliance.)"""

    largest: float = 0.0
    sum_squares: float = 0.0
    samples: int = 0

    def add(self, error: float) -> Tracking:
        return Tracking(max(self.largest, error), self.sum_squares + error**2, self.samples + 1)

    @property
    def rms(self) -> float:
        return float(np.sqrt(self.sum_squares / self.samples)) if self.samples else 0.0


@dataclasses.dataclass
class ExecutorState:
    """Everything the executor remembers (one abstract state; fields are replaced, never
    mutated in place, so a shallow copy is a full one)."""

    observation: Observation
    sequence: int = 0
    action: int = NO_ACTION
    steps: tuple = ()
    index: int = 0
    step_start: float = 0.0
    failure: str = ""
    before: TaskState | None = None
    pose_mode: bool = False
    trajectory: PiecewisePolynomial | None = None
    trajectory_start: float = 0.0
    hold_q: np.ndarray | None = None
    line_from: RigidTransform | None = None
    line_to: RigidTransform | None = None
    line_duration: float = 0.0
    pressed_height: float = 0.0
    force_control: bool = False
    suction_on: bool = False
    reset_pending: bool = False
    tracking: Tracking = dataclasses.field(default_factory=Tracking)

    def __deepcopy__(self, memo):
        return copy.copy(self)

    @property
    def busy(self) -> bool:
        return bool(self.steps) and self.index < len(self.steps)


class SkillExecutor(LeafSystem):
    """Inputs ``command``, ``plant_state``, ``task_state``, ``scene``, ``held``,
    ``press_force``; outputs ``desired_state``, ``tip_command``, ``arm_mode``, ``suction_on``,
    ``activity``, ``busy``, ``observation``."""

    def __init__(
        self,
        skills,
        plant,
        tip_body,
        bodies: dict,
        baxter,
        start_arm: np.ndarray,
        key: int,
        joint_port: InputPortIndex,
        pose_port: InputPortIndex,
        period: float = PERIOD,
    ):
        """``period``: how often (s) it walks its steps (the station's ``executor_period``);
        ``skills``: a SkillPlanner; ``plant``: the station's plant (for kinematics on a
        scratch context); ``bodies``: the objects' bodies by name, in the suction cup's order;
        ``start_arm``: the right arm's joints at an episode's start; ``key``: the run's
        counter_rng key; ``joint_port``/``pose_port``: the switch inputs of the two modes."""
        super().__init__()
        self.skills = skills
        self._period = period
        self._plant = plant
        self._scratch = plant.CreateDefaultContext()
        self._tip = tip_body
        self._bodies = dict(bodies)
        self._names = tuple(bodies)
        self._baxter = baxter
        self._start_arm = np.asarray(start_arm, dtype=float)
        self._key = int(key)
        self._ports = (joint_port, pose_port)
        self.latest_time = 0.0
        """Simulated time of the executor's latest event (for the CLI's summary line)."""
        initial = ExecutorState(observation=Observation.initial(1, START), hold_q=self._start_arm)
        self._state = self.DeclareAbstractState(Value(initial))
        self._command = self.DeclareAbstractInputPort("command", Value(ActionCommand.initial(1)))
        self._plant_state = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._task_state = self.DeclareAbstractInputPort("task_state", Value(TaskState()))
        self._scene = self.DeclareAbstractInputPort("scene", Value(SceneReading()))
        self._held = self.DeclareVectorInputPort("held", 1)
        self._press_force = self.DeclareVectorInputPort("press_force", 1)
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._update)
        xa = {self.xa_ticket()}
        self.DeclareVectorOutputPort(
            "desired_state",
            4 * ARM_DOF,
            self._calc_desired_state,
            prerequisites_of_calc={self.time_ticket(), *xa},
        )
        self.DeclareAbstractOutputPort(
            "tip_command",
            lambda: Value(TipCommand()),
            self._calc_tip_command,
            prerequisites_of_calc={self.time_ticket(), *xa},
        )
        # The switch's selector and the cup's switch are read every plant step and change only
        # at a step's start: state of their own, output by Drake without a Python call.
        self._mode = self.DeclareAbstractState(Value(joint_port))
        self._suction = self.DeclareDiscreteState(1)
        self.DeclareStateOutputPort("arm_mode", self._mode)
        self.DeclareStateOutputPort("suction_on", self._suction)
        self.DeclareVectorOutputPort("busy", 1, self._calc_busy, prerequisites_of_calc=xa)
        self.DeclareVectorOutputPort("activity", 3, self._calc_activity, prerequisites_of_calc=xa)
        self.DeclareAbstractOutputPort(
            "observation",
            lambda: Value(initial.observation),
            self._calc_observation,
            prerequisites_of_calc=xa,
        )

    # --- reading ---------------------------------------------------------------------------
    def state(self, context) -> ExecutorState:
        return context.get_abstract_state(self._state).get_value()

    def set_state(self, context, s: ExecutorState) -> None:
        """Replace the executor's state by hand (tests that place the arm or switch the cup
        directly), with the arm's mode and the suction switch that ``s`` implies."""
        self._store(context.get_mutable_state(), s)

    def last_failure(self, context) -> str:
        """Why the last action failed ("" when it succeeded)."""
        return self.state(context).failure

    def _kinematics(self, context):
        self._plant.SetPositionsAndVelocities(self._scratch, self._plant_state.Eval(context))
        return self._scratch

    def _arm_q(self, scratch) -> np.ndarray:
        return self._plant.GetPositions(scratch, self._baxter)[:ARM_DOF]

    def _tip_pose(self, scratch) -> RigidTransform:
        return self._plant.EvalBodyPoseInWorld(scratch, self._tip)

    def _standing(self, context, scratch) -> dict:
        held = int(self._held.Eval(context)[0])
        return {
            name: self._plant.EvalBodyPoseInWorld(scratch, body)
            for i, (name, body) in enumerate(self._bodies.items())
            if i != held
        }

    @staticmethod
    def _line_pose(s: ExecutorState, time: float) -> tuple:
        """The tip's desired pose and velocity along the current line at ``time`` (at the
        force-controlled height while pressing or stroking)."""
        p0, p1 = s.line_from.translation(), s.line_to.translation()
        a, rate = line_progress(time - s.step_start, s.line_duration)
        p = (1 - a) * p0 + a * p1
        velocity = rate * (p1 - p0)
        if s.force_control:
            p[2], velocity[2] = s.pressed_height, 0.0
        return RigidTransform(s.line_to.rotation(), p), np.concatenate([np.zeros(3), velocity])

    # --- the episode's start ----------------------------------------------------------------
    def reset_pending(self, context) -> bool:
        return self.state(context).reset_pending

    def finish_reset(self, context) -> None:
        """After the driver put the scene back: hold the start pose, report START."""
        s = self.state(context)
        observation = Observation(
            state=np.array([START]),
            reward=np.array([0.0]),
            terminated=np.array([False]),
            succeeded=np.array([True]),
            step=s.observation.step + 1,
        )
        self.set_state(
            context,
            ExecutorState(
                observation=observation,
                sequence=s.sequence,
                hold_q=self._start_arm,
                trajectory_start=context.get_time(),
            ),
        )

    def _store(self, state, s: ExecutorState) -> None:
        """Write ``s`` into ``state`` (the executor's), with the arm's mode and the suction
        switch it implies."""
        state.get_mutable_abstract_state(self._state).set_value(s)
        state.get_mutable_abstract_state(self._mode).set_value(self._ports[int(s.pose_mode)])
        state.get_mutable_discrete_state(self._suction).SetAtIndex(0, float(s.suction_on))

    # --- the state machine ----------------------------------------------------------------
    def _update(self, context, state) -> EventStatus:
        """One period of the state machine. While a step runs on (the arm still following its
        trajectory or line, a settle not over) or nothing is commanded, it writes nothing and
        reports that it did nothing."""
        time = context.get_time()
        self.latest_time = time
        s = copy.copy(self.state(context))
        if s.reset_pending:
            return EventStatus.DidNothing()
        if s.busy:
            if not self._walk(context, s, time):
                return EventStatus.DidNothing()
        else:
            command = self._command.Eval(context)
            sequence = int(command.sequence[0])
            if sequence <= s.sequence:
                return EventStatus.DidNothing()
            s.sequence = sequence
            action = int(command.action[0])
            if action == RESET:
                s.reset_pending = True
                self._store(state, s)
                return EventStatus.ReachedTermination(self, "RESET: the driver puts the scene back")
            self._start_action(context, s, action, time)
        self._store(state, s)
        return EventStatus.Succeeded()

    def _start_action(self, context, s: ExecutorState, action: int, time: float) -> None:
        s.failure, s.tracking, s.action = "", Tracking(), action
        s.before = self._task_state.Eval(context)
        if action == NO_ACTION:  # nothing to do: it succeeds without changing the state
            self._finish(context, s, ran=True, time=time, expect_change=False)
            return
        scratch = self._kinematics(context)
        steps, reason = self.skills.plan_action(
            action,
            s.before,
            self._arm_q(scratch),
            self._standing(context, scratch),
            plan_seed(self._key, int(s.observation.step[0])),
        )
        if reason:
            s.failure = reason
            self._finish(context, s, ran=False, time=time)
            return
        s.steps, s.index = steps, 0
        self._begin_step(context, s, time)

    def _begin_step(self, context, s: ExecutorState, time: float) -> None:
        """Start the current step (or skip to the cleanup steps after a failure)."""
        while s.index < len(s.steps) and s.failure and not s.steps[s.index].cleanup:
            s.index += 1
        if s.index >= len(s.steps):
            self._finish(context, s, ran=not s.failure, time=time)
            return
        step = s.steps[s.index]
        pose_now = None
        if s.pose_mode:  # hold the tip where it is now, whatever the step
            pose_now = self._line_pose(s, time)[0]
            s.line_from = s.line_to = pose_now
            s.line_duration = 0.0
        s.step_start = time
        if step.kind == "joints":
            s.pose_mode, s.trajectory, s.trajectory_start = False, step.trajectory, time
        elif step.kind in ("line", "stroke", "press"):
            start = pose_now if s.pose_mode else self._tip_pose(self._kinematics(context))
            if step.kind == "press":
                s.pressed_height = float(start.translation()[2])
            if step.kind == "line":
                target = step.target
                distance = np.linalg.norm(target.translation() - start.translation())
            else:  # press in place, or stroke along the table: the height is force-controlled
                xy = step.xy if step.kind == "stroke" else start.translation()[:2]
                target = RigidTransform(R_TIP_DOWN, [*xy, s.pressed_height])
                distance = np.linalg.norm(target.translation()[:2] - start.translation()[:2])
            s.pose_mode, s.line_from, s.line_to = True, start, target
            s.force_control = step.kind != "line"
            s.line_duration = max(0.05, distance / step.speed) if step.kind != "press" else 0.0
        elif step.kind == "suction":
            s.suction_on = step.on
        elif step.kind == "check_held":
            if not self._holds(context, step.name):
                s.failure = f"the suction cup did not seal on the {step.name}"
                s.suction_on = False

    def _walk(self, context, s: ExecutorState, time: float) -> bool:
        """Advance the current step by one period; returns whether ``s`` changed (pressing
        and stroking change it every period, waiting for a step's end does not)."""
        step = s.steps[s.index]
        elapsed = time - s.step_start
        pressing = step.kind in ("press", "stroke")
        if pressing and step.name and not self._holds(context, step.name):
            s.failure = f"the {step.name} left the suction cup while cleaning"
            s.suction_on = False
            s.index += 1
            self._begin_step(context, s, time)
            return True
        if pressing:
            force = float(self._press_force.Eval(context)[0])
            self._regulate_force(s, force, step.force)
        if step.kind == "stroke":
            desired = self._line_pose(s, time)[0].translation()[:2]
            actual = self._tip_pose(self._kinematics(context)).translation()[:2]
            s.tracking = s.tracking.add(float(np.linalg.norm(actual - desired)))
        if step.kind == "press":
            if force >= PRESS_REACHED * step.force:
                s.line_from = s.line_to = self._line_pose(s, time)[0]
            elif s.pressed_height < step.target.translation()[2] or elapsed > PRESS_TIME:
                s.failure = (
                    f"the sponge pressed with less than {step.force:g} N within "
                    f"baxter.press_depth of its resting height and {PRESS_TIME:g} s"
                )
            else:
                return pressing
        elif step.kind == "joints":
            if elapsed < step.trajectory.end_time() + step.settle:
                return pressing
            s.hold_q = step.trajectory.value(step.trajectory.end_time()).ravel()
            s.trajectory = None
        elif step.kind in ("line", "stroke"):
            if elapsed < s.line_duration + step.settle:
                return pressing
        elif elapsed < step.settle:
            return pressing
        s.index += 1
        self._begin_step(context, s, time)
        return True

    def _holds(self, context, name: str) -> bool:
        held = int(self._held.Eval(context)[0])
        return held >= 0 and self._names[held] == name

    def _regulate_force(self, s: ExecutorState, force: float, target: float) -> None:
        """Admittance: lower the tip while the sponge presses less than ``target`` (N), raise
        it while it presses more, at most ``PRESS_SPEED``."""
        step = np.clip(ADMITTANCE * (force - target), -PRESS_SPEED, PRESS_SPEED) * self._period
        s.pressed_height += float(step)

    def _finish(
        self, context, s: ExecutorState, ran: bool, time: float, expect_change: bool = True
    ) -> None:
        after = self._task_state.Eval(context)
        if ran and expect_change and not s.failure:
            s.failure = effect_failure(
                s.action, s.before, self._scene.Eval(context), self.skills.config
            )
        if ran and expect_change and after == s.before and not s.failure:
            s.failure = "the action left the state unchanged"
        code = STATE_CODE[after]
        final = code == FINAL
        s.observation = Observation(
            state=np.array([code]),
            reward=reward(np.array([code])),
            terminated=np.array([final]),
            succeeded=np.array([ran and not s.failure]),
            step=s.observation.step + 1,
        )
        s.steps, s.index = (), 0
        if s.pose_mode:  # hold the tip where it is now
            s.line_from = s.line_to = self._line_pose(s, time)[0]
            s.line_duration, s.force_control = 0.0, False

    # --- outputs ------------------------------------------------------------------------------
    def _calc_desired_state(self, context, output) -> None:
        s = self.state(context)
        if s.trajectory is not None:
            t = min(max(context.get_time() - s.trajectory_start, 0.0), s.trajectory.end_time())
            q = s.trajectory.value(t).ravel()
            moving = t < s.trajectory.end_time()
            v = s.trajectory.EvalDerivative(t, 1).ravel() if moving else np.zeros(ARM_DOF)
        else:
            q, v = s.hold_q, np.zeros(ARM_DOF)
        output.SetFromVector(np.concatenate([q, LEFT_ARM_PARK, v, np.zeros(ARM_DOF)]))

    def _calc_tip_command(self, context, output) -> None:
        s = self.state(context)
        if not s.pose_mode:
            output.set_value(TipCommand())
            return
        X_WT, V_WT = self._line_pose(s, context.get_time())
        output.set_value(TipCommand(X_WT=X_WT, V_WT=V_WT))

    def _calc_busy(self, context, output) -> None:
        output.SetAtIndex(0, 1.0 if self.state(context).busy else 0.0)

    def _calc_activity(self, context, output) -> None:
        """The latest action (-1 before any), whether it is in progress, whether it failed."""
        s = self.state(context)
        failed = not s.busy and not bool(s.observation.succeeded[0])
        output.SetFromVector([float(s.action), float(s.busy), float(failed)])

    def _calc_observation(self, context, output) -> None:
        output.set_value(self.state(context).observation)
