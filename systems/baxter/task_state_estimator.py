"""TaskStateEstimator: reads the physical scene back into the symbolic state the learner sees.

With the Baxter in the loop the learner never reads the task model's state; it sees what this
estimator makes of the plant:
- hand: the spot (home, left, right) nearest the suction tip, in the table plane;
- held: an object is held when its grasp point is at the tip (within ``HELD_DISTANCE``) and it
  is lifted off the table (its bottom more than ``LIFTED`` above the table top);
- cup: ``hand`` when held, else the zone nearest the cup;
- table: a zone is clean when at least ``clean_fraction`` of its dirt is wiped; both clean is
  the absorbing FINAL state.
The plain function ``estimate_state`` is the core; the LeafSystem wraps it.
"""

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from apprentice.systems.task.task_model import FINAL_STATE, TaskState

HELD_DISTANCE = 0.015
LIFTED = 0.005


def _is_held(
    X_WT: RigidTransform, X_WO: RigidTransform, grasp_height: float, table_top_z: float
) -> bool:
    grasp = X_WO.multiply([0.0, 0.0, grasp_height])
    near_tip = np.linalg.norm(grasp - X_WT.translation()) <= HELD_DISTANCE
    return bool(near_tip and X_WO.translation()[2] > table_top_z + LIFTED)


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
    held = "free"
    if _is_held(X_WT, X_WSponge, grasp_heights["sponge"], config.table_top_z):
        held = "sponge"
    elif _is_held(X_WT, X_WCup, grasp_heights["cup"], config.table_top_z):
        held = "cup"
    if held == "cup":
        cup = "hand"
    else:
        cup_xy = X_WCup.translation()[:2]
        cup = min(
            ("left", "right"), key=lambda name: np.linalg.norm(cup_xy - np.asarray(spots[name]))
        )
    table = "left clean" if left_clean else "right clean" if right_clean else "both dirty"
    return TaskState(hand=hand, held=held, cup=cup, table=table)


class TaskStateEstimator(LeafSystem):
    """Inputs ``plant_state`` (the plant's full state) and ``wiped_fraction``; output
    ``task_state`` (a TaskState). Kinematics on a scratch context of its own (SPEC 6.1)."""

    def __init__(self, config, plant, tip_body, sponge_body, cup_body, grasp_heights: dict):
        super().__init__()
        self._config = config
        self._plant = plant
        self._scratch = plant.CreateDefaultContext()
        self._bodies = (tip_body, sponge_body, cup_body)
        self._grasp_heights = dict(grasp_heights)
        self._state_in = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._wiped = self.DeclareVectorInputPort("wiped_fraction", 2)
        self.DeclareAbstractOutputPort(
            "task_state",
            lambda: Value(TaskState()),
            self._calc,
            prerequisites_of_calc={self._state_in.ticket(), self._wiped.ticket()},
        )

    def _calc(self, context, output) -> None:
        self._plant.SetPositionsAndVelocities(self._scratch, self._state_in.Eval(context))
        X_WT, X_WSponge, X_WCup = (
            self._plant.EvalBodyPoseInWorld(self._scratch, body) for body in self._bodies
        )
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
