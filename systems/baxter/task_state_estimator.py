"""TaskStateEstimator: reads the physical scene back into the symbolic state the learner sees.

With the Baxter in the loop the learner never reads the task model's state; it sees what this
estimator makes of the plant:
- hand: the spot (home, left, right) nearest the suction tip, in the table plane;
- held: an object is held when its grasp point is at the tip (within ``HELD_DISTANCE``) and it
  is lifted off the table (its bottom more than ``LIFTED`` above the table top);
- cup: ``hand`` when held, else the zone nearest the cup;
- table: a zone is clean when at least ``clean_fraction`` of its dirt is wiped; both clean is
  the absorbing FINAL state.

Besides the task state it outputs a ``SceneReading``: what the skills check their effect
against (``skills.effect_failure``): which object is held (also in FINAL, where the task state
says nothing of the hand), whether each object rests on the table (its bottom on the table top,
upright, still), where each stands, and the zones' wiped shares. The plain functions
``estimate_state`` and ``read_scene`` are the core; the LeafSystem wraps them.
"""

import dataclasses

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from apprentice.systems.task.task_model import FINAL_STATE, TaskState

HELD_DISTANCE = 0.015
LIFTED = 0.005
RESTING_HEIGHT = 0.006
"""How far (m) an object's bottom may lie from the table top and still rest on it (the contact
sinks in by a millimetre or two)."""
RESTING_TILT = 0.15
"""How far (rad) an object's up axis may lean from the vertical and still stand."""
RESTING_SPEED = 0.05
"""The largest speed (m/s) of an object at rest (contact vibration stays well below it)."""


@dataclasses.dataclass(frozen=True)
class SceneReading:
    """The scene as the estimator reads it: ``state`` (the TaskState), ``held`` (the object at
    the tip and lifted, or "free"), ``resting`` and ``xy`` (each object's rest on the table and
    its (x, y)), ``wiped`` (the left and right zones' wiped shares)."""

    state: TaskState = dataclasses.field(default_factory=TaskState)
    held: str = "free"
    resting: dict = dataclasses.field(default_factory=dict)
    xy: dict = dataclasses.field(default_factory=dict)
    wiped: tuple = (0.0, 0.0)


def _is_held(
    X_WT: RigidTransform, X_WO: RigidTransform, grasp_height: float, table_top_z: float
) -> bool:
    grasp = X_WO.multiply([0.0, 0.0, grasp_height])
    near_tip = np.linalg.norm(grasp - X_WT.translation()) <= HELD_DISTANCE
    return bool(near_tip and X_WO.translation()[2] > table_top_z + LIFTED)


def rests_on_table(X_WO: RigidTransform, speed: float, table_top_z: float) -> bool:
    """Whether an object whose model frame (the centre of its bottom face) is at ``X_WO`` and
    which moves at ``speed`` (m/s) stands still and upright on the table top."""
    on_top = abs(X_WO.translation()[2] - table_top_z) <= RESTING_HEIGHT
    upright = X_WO.rotation().matrix()[2, 2] >= np.cos(RESTING_TILT)
    return bool(on_top and upright and speed <= RESTING_SPEED)


def estimate_state(
    config,
    X_WT: RigidTransform,
    X_WSponge: RigidTransform,
    X_WCup: RigidTransform,
    wiped_fraction,
    grasp_heights: dict,
) -> TaskState:
    """The task state of the scene: tip, sponge and cup poses and the zones' wiped shares."""
    left_clean, right_clean = np.asarray(wiped_fraction) >= config.clean_fraction
    if left_clean and right_clean:
        return FINAL_STATE
    spots = {"home": config.home, "left": config.left_zone, "right": config.right_zone}
    tip_xy = X_WT.translation()[:2]
    hand = min(spots, key=lambda name: np.linalg.norm(tip_xy - np.asarray(spots[name])))
    held = held_object(config, X_WT, X_WSponge, X_WCup, grasp_heights)
    if held == "cup":
        cup = "hand"
    else:
        cup_xy = X_WCup.translation()[:2]
        cup = min(
            ("left", "right"), key=lambda name: np.linalg.norm(cup_xy - np.asarray(spots[name]))
        )
    table = "left clean" if left_clean else "right clean" if right_clean else "both dirty"
    return TaskState(hand=hand, held=held, cup=cup, table=table)


def held_object(config, X_WT, X_WSponge, X_WCup, grasp_heights: dict) -> str:
    """ "sponge" or "cup" when that object's grasp point is at the tip and it is lifted, else
    "free"."""
    if _is_held(X_WT, X_WSponge, grasp_heights["sponge"], config.table_top_z):
        return "sponge"
    if _is_held(X_WT, X_WCup, grasp_heights["cup"], config.table_top_z):
        return "cup"
    return "free"


def read_scene(
    config,
    X_WT: RigidTransform,
    X_WSponge: RigidTransform,
    X_WCup: RigidTransform,
    speeds: dict,
    wiped_fraction,
    grasp_heights: dict,
) -> SceneReading:
    """The ``SceneReading`` of the scene; ``speeds``: each object's speed (m/s) by name."""
    poses = {"sponge": X_WSponge, "cup": X_WCup}
    wiped = tuple(float(w) for w in np.asarray(wiped_fraction))
    return SceneReading(
        state=estimate_state(config, X_WT, X_WSponge, X_WCup, wiped, grasp_heights),
        held=held_object(config, X_WT, X_WSponge, X_WCup, grasp_heights),
        resting={
            name: rests_on_table(X, speeds[name], config.table_top_z) for name, X in poses.items()
        },
        xy={name: tuple(X.translation()[:2]) for name, X in poses.items()},
        wiped=wiped,
    )


class TaskStateEstimator(LeafSystem):
    """Inputs ``plant_state`` (the plant's full state) and ``wiped_fraction``; outputs
    ``task_state`` (a TaskState) and ``scene`` (a SceneReading). Kinematics on a scratch
    context of its own: reading body poses from the plant's output port converts every body's
    transform in Python."""

    def __init__(self, config, plant, tip_body, sponge_body, cup_body, grasp_heights: dict):
        super().__init__()
        self._config = config
        self._plant = plant
        self._scratch = plant.CreateDefaultContext()
        self._bodies = (tip_body, sponge_body, cup_body)
        self._grasp_heights = dict(grasp_heights)
        self._state_in = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._wiped = self.DeclareVectorInputPort("wiped_fraction", 2)
        prerequisites = {self._state_in.ticket(), self._wiped.ticket()}
        self.DeclareAbstractOutputPort(
            "task_state",
            lambda: Value(TaskState()),
            self._calc,
            prerequisites_of_calc=prerequisites,
        )
        self.DeclareAbstractOutputPort(
            "scene",
            lambda: Value(SceneReading()),
            self._calc_scene,
            prerequisites_of_calc=prerequisites,
        )

    def _poses(self, context) -> tuple:
        self._plant.SetPositionsAndVelocities(self._scratch, self._state_in.Eval(context))
        return tuple(self._plant.EvalBodyPoseInWorld(self._scratch, body) for body in self._bodies)

    def _calc(self, context, output) -> None:
        X_WT, X_WSponge, X_WCup = self._poses(context)
        output.set_value(
            estimate_state(
                self._config,
                X_WT,
                X_WSponge,
                X_WCup,
                self._wiped.Eval(context),
                self._grasp_heights,
            )
        )

    def _calc_scene(self, context, output) -> None:
        X_WT, X_WSponge, X_WCup = self._poses(context)
        speeds = {
            name: float(
                np.linalg.norm(
                    self._plant.EvalBodySpatialVelocityInWorld(self._scratch, body).translational()
                )
            )
            for name, body in zip(("sponge", "cup"), self._bodies[1:], strict=True)
        }
        output.set_value(
            read_scene(
                self._config,
                X_WT,
                X_WSponge,
                X_WCup,
                speeds,
                self._wiped.Eval(context),
                self._grasp_heights,
            )
        )
