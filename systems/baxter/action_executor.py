"""ActionExecutor: turns each symbolic action into motions of the simulated Baxter.

The core, ``ActionSkills``, holds one skill per action class, built from the planner's motions
and the world's suction switch, and decides nothing from the task model: it looks at the scene
through the ``TaskStateEstimator`` (and at where the objects stand, as a camera would) and
reports whether the action took effect.

- ``go X``: OMPL joint-space path to the hover pose over X (the held object attached, the
  objects on the table as obstacles). Fails if the hand is already there or no path is found.
- ``get O``: straight down over the current spot until the tip reaches the top of whatever
  stands there (or O's grasp height), suction on if the tip is within ``suction_tolerance`` of
  O's grasp point, straight back up. Fails with a busy suction cup or nothing to grasp.
- ``drop O``: only O's own places (the sponge's is home, the cup's the two zones); down until
  O is just above the table, suction off, back up.
- ``clean``: with the sponge over a zone the cup does not stand on, wiping strokes that cover
  the zone with the sponge pressed onto the table, then back up.
An action succeeds when its motions ran and the estimated state changed. A motion that cannot
be planned is not started, so the arm stays where it was, out of collision.

``ActionExecutor`` is the LeafSystem with the robot interface of the learning Diagram: input
``command`` (ActionCommand, one run), output ``observation``. It polls the command every
``poll_period`` seconds and, for a new command, runs the whole action in the world's own
simulator before publishing the estimated state with ``step`` bumped by one.
"""

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import LeafSystem

from apprentice.models.drake_models import SPONGE_SIZE
from apprentice.systems.baxter.arm_planner import PlanningError
from apprentice.systems.task.messages import NO_ACTION, RESET, ActionCommand, Observation
from apprentice.systems.task.task_model import (
    CLEAN,
    DROP_CUP,
    DROP_SPONGE,
    FINAL,
    GET_CUP,
    GET_SPONGE,
    GO_HOME,
    GO_LEFT,
    GO_RIGHT,
    START,
    STATE_CODE,
)

SPOTS = {"home": "home", "left": "left_zone", "right": "right_zone"}
OBJECT_PLACES = {"sponge": ("home",), "cup": ("left", "right")}
APPROACH_GAP = 0.002
RELEASE_GAP = 0.003
PRESS_DEPTH = 0.003
STANDING_RADIUS = 0.05


def wiping_strokes(xy, zone_size: float) -> list:
    """The sponge's path over a square zone centred at ``xy``: the (x, y) ends of strokes along
    y, back and forth, at most a sponge's width apart in x so that together they cover the
    zone (three strokes for an 18 cm zone), each running past the zone's edges."""
    sponge_x = SPONGE_SIZE[0]
    span_x = max(0.0, zone_size - sponge_x)
    rows = int(np.ceil(span_x / sponge_x - 1e-9)) + 1
    half_y = max(0.0, zone_size / 2 - 0.02)
    strokes = []
    for k, dx in enumerate(np.linspace(-span_x / 2, span_x / 2, rows)):
        ys = (-half_y, half_y) if k % 2 == 0 else (half_y, -half_y)
        strokes += [np.asarray(xy) + (dx, ys[0]), np.asarray(xy) + (dx, ys[1])]
    return strokes


class ActionSkills:
    """The eight skills and RESET on a ``BaxterWorld`` with an ``ArmPlanner``."""

    def __init__(self, world, planner, grasp_heights: dict):
        self.world = world
        self.planner = planner
        self.config = world.config
        self.grasp_heights = dict(grasp_heights)
        self.last_failure = ""
        """Why the last action failed ("" when it succeeded)."""

    # --- helpers -----------------------------------------------------------------------
    def _xy(self, spot: str) -> np.ndarray:
        return np.asarray(getattr(self.config, SPOTS[spot]), dtype=float)

    def _standing(self) -> dict:
        """Poses of the objects not held, by name (what a camera over the table would see)."""
        held = [n for n in self.grasp_heights if self.world.suction_on(n)]
        return {n: self.world.object_pose(n) for n in self.grasp_heights if n not in held}

    def _vertical(self, spot: str, height: float, settle: float = 0.15) -> None:
        """Move the tip straight down (or up) to ``height`` above the table over ``spot``."""
        target = self.planner.spot_pose(self._xy(spot), height)
        self.world.run(self.planner.cartesian_path(self.world.arm_q(), [target]), settle)

    def _back_up(self, spot: str) -> None:
        self._vertical(spot, self.config.hover_height)

    def _fail(self, reason: str) -> bool:
        self.last_failure = reason
        return False

    # --- skills ----------------------------------------------------------------------------
    def go(self, target: str, state) -> bool:
        if state.hand == target:
            return self._fail(f"the hand is already at {target}")
        held = state.held if state.held != "free" else None
        self.planner.set_held_object(held)
        self.planner.set_obstacles(self._standing())
        goal = self.planner.hover_q(SPOTS[target], self._xy(target))
        path = self.planner.plan(self.world.arm_q(), goal)
        self.world.run(self.planner.time_parameterize(path))
        return True

    def get(self, name: str, state) -> bool:
        if state.held != "free":
            return self._fail(f"the suction cup already holds the {state.held}")
        xy = self._xy(state.hand)
        tops = [self.grasp_heights[n] for n, X in self._standing().items()
                if np.linalg.norm(X.translation()[:2] - xy) < STANDING_RADIUS]
        height = max(tops) if tops else self.grasp_heights[name]
        self._vertical(state.hand, height + APPROACH_GAP)
        gap = np.linalg.norm(self.world.grasp_point(name) - self.world.tip_pose().translation())
        engaged = gap <= self.config.suction_tolerance
        if engaged:
            self.world.set_suction(name, True)
        self._back_up(state.hand)
        return True if engaged else self._fail(
            f"no {name} under the tip ({gap * 1000:.0f} mm from its grasp point)")

    def drop(self, name: str, state) -> bool:
        if state.held != name:
            return self._fail(f"not holding the {name}")
        if state.hand not in OBJECT_PLACES[name]:
            return self._fail(f"the {name} is not put down at {state.hand}")
        self._vertical(state.hand, self.grasp_heights[name] + RELEASE_GAP)
        self.world.set_suction(name, False)
        self.world.wait(0.2)
        self._back_up(state.hand)
        return True

    def clean(self, state) -> bool:
        if state.held != "sponge" or state.hand not in ("left", "right"):
            return self._fail("cleaning needs the sponge over a zone")
        if state.cup == state.hand:
            return self._fail(f"the cup stands on the {state.hand} zone")
        xy = self._xy(state.hand)
        low = self.grasp_heights["sponge"] - PRESS_DEPTH
        strokes = wiping_strokes(xy, self.config.zone_size)
        pose = self.planner.spot_pose
        targets = ([pose(strokes[0], 0.06)] + [pose(p, low) for p in strokes]
                   + [pose(strokes[-1], 0.06), pose(xy, self.config.hover_height)])
        self.world.run(self.planner.cartesian_path(self.world.arm_q(), targets))
        return True

    def reset(self) -> None:
        self.world.reset()

    def execute(self, action: int) -> bool:
        """Carry out one action; True when it ran and changed the estimated state."""
        self.last_failure = ""
        before = self.world.task_state()
        skills = {
            GO_HOME: lambda s: self.go("home", s), GO_LEFT: lambda s: self.go("left", s),
            GO_RIGHT: lambda s: self.go("right", s),
            GET_SPONGE: lambda s: self.get("sponge", s), GET_CUP: lambda s: self.get("cup", s),
            DROP_SPONGE: lambda s: self.drop("sponge", s),
            DROP_CUP: lambda s: self.drop("cup", s), CLEAN: self.clean,
        }
        if before.is_final:
            return self._fail("the task is already done")
        try:
            ran = skills[action](before)
        except PlanningError as error:
            return self._fail(str(error))
        if ran and self.world.task_state() == before:
            return self._fail("the action left the state unchanged")
        return ran


class ActionExecutor(LeafSystem):
    """The Baxter as the learning Diagram's robot: ``command`` in, ``observation`` out."""

    def __init__(self, skills: ActionSkills, poll_period: float):
        super().__init__()
        self.skills = skills
        self._command = self.DeclareAbstractInputPort("command",
                                                      Value(ActionCommand.initial(1)))
        initial = Observation.initial(1, START)
        self._state = self.DeclareAbstractState(Value((initial, 0)))
        self.DeclarePeriodicUnrestrictedUpdateEvent(poll_period, 0.0, self._update)
        self.DeclareAbstractOutputPort("observation", lambda: Value(initial), self._output,
                                       prerequisites_of_calc={self.xa_ticket()})

    def _update(self, context, state) -> None:
        observation, last_sequence = context.get_abstract_state(self._state).get_value()
        command = self._command.Eval(context)
        sequence = int(command.sequence[0])
        if sequence <= last_sequence:
            return
        action = int(command.action[0])
        if action == RESET:
            self.skills.reset()
            succeeded = True
        elif action == NO_ACTION:
            succeeded = True
        else:
            succeeded = self.skills.execute(action)
        code = STATE_CODE[self.skills.world.task_state()]
        final = code == FINAL
        fresh = Observation(state=np.array([code]), reward=np.array([1.0 if final else 0.0]),
                            terminated=np.array([final]), succeeded=np.array([succeeded]),
                            step=observation.step + 1)
        state.get_mutable_abstract_state(self._state).set_value((fresh, sequence))

    def _output(self, context, output) -> None:
        output.set_value(context.get_abstract_state(self._state).get_value()[0])
