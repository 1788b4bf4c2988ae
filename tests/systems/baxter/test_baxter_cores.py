"""The plain cores of the Baxter station: dirt wiping, the task-state estimator, the arm
planner, and the fixed-policy driver."""

import dataclasses

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from apprentice.diagrams.config import ExperimentConfig
from apprentice.models.drake_models import GRASP_HEIGHTS
from apprentice.systems.baxter.action_executor import wiping_strokes
from apprentice.systems.baxter.arm_planner import ArmPlanner, PlanningError
from apprentice.systems.baxter.dirt_wiper import DirtField
from apprentice.systems.baxter.task_state_estimator import estimate_state
from apprentice.systems.learning.policy_driver import PolicyEpisodes, optimal_policy
from apprentice.systems.task.messages import RESET, Observation
from apprentice.systems.task.task_model import (
    AFFORDED,
    FINAL,
    FINAL_STATE,
    OPTIMAL_ACTIONS,
    START,
    STATES,
    TRANSITIONS,
    TaskState,
)

CONFIG = ExperimentConfig().baxter
HEIGHTS = GRASP_HEIGHTS
TOP = CONFIG.table_top_z


def _on_table(xy, lift=0.0):
    return RigidTransform([xy[0], xy[1], TOP + lift])


def test_dirt_is_wiped_only_under_a_sponge_in_contact():
    field = DirtField(CONFIG)
    wiped = field.fresh()
    assert field.fractions(wiped).tolist() == [0.0, 0.0]
    lifted = field.wipe(wiped, _on_table(CONFIG.right_zone, lift=0.01))
    assert not lifted["right"].any()
    assert not field.wipe(wiped, _on_table(CONFIG.right_zone), touching=False)["right"].any()
    touching = field.wipe(wiped, _on_table(CONFIG.right_zone))
    n = CONFIG.dirt_cells
    assert touching["right"].sum() == 4 and not touching["left"].any()  # the 4 centre cells
    tilted = RigidTransform(RotationMatrix.MakeXRotation(0.5), [*CONFIG.right_zone, TOP])
    assert not field.wipe(wiped, tilted)["right"].any()
    for dx in np.linspace(-0.055, 0.055, 3):
        for dy in np.linspace(-0.07, 0.07, 8):
            xy = np.asarray(CONFIG.left_zone) + (dx, dy)
            touching = field.wipe(touching, _on_table(xy))
    assert touching["left"].all() and len(touching["left"]) == n * n


@pytest.mark.parametrize("zone_size", [0.05, 0.12, 0.18, 0.22, 0.26, 0.3])
@pytest.mark.parametrize("dirt_cells", [2, 4, 7, 12])
def test_wiping_strokes_cover_the_zone(zone_size, dirt_cells):
    config = dataclasses.replace(CONFIG, zone_size=zone_size, dirt_cells=dirt_cells)
    field = DirtField(config)
    wiped = field.fresh()
    strokes = wiping_strokes(config.right_zone, zone_size)
    for a, b in zip(strokes[:-1], strokes[1:]):
        for s in np.linspace(0, 1, 60):
            wiped = field.wipe(wiped, _on_table((1 - s) * a + s * b))
    assert wiped["right"].all()


def test_estimator_reads_the_scene():
    tip = RigidTransform([*CONFIG.home, TOP + CONFIG.hover_height])
    sponge, cup = _on_table(CONFIG.home), _on_table(CONFIG.left_zone)
    assert estimate_state(CONFIG, tip, sponge, cup, [0, 0], HEIGHTS) == TaskState()
    held = RigidTransform([*CONFIG.right_zone, TOP + CONFIG.hover_height - 0.10])
    tip_right = RigidTransform([*CONFIG.right_zone, TOP + CONFIG.hover_height])
    state = estimate_state(CONFIG, tip_right, sponge, held, [0.95, 0.2], HEIGHTS)
    assert state == TaskState(hand="right", held="cup", cup="hand", table="left clean")
    # An object at the tip but still on the table is not held (nothing has lifted it).
    tip_low = RigidTransform([*CONFIG.home, TOP + 0.04])
    assert estimate_state(CONFIG, tip_low, sponge, cup, [0, 0], HEIGHTS).held == "free"
    assert estimate_state(CONFIG, tip, sponge, cup, [0.9, 1.0], HEIGHTS) == FINAL_STATE


@pytest.fixture(scope="module")
def planner():
    return ArmPlanner(CONFIG)


def test_hover_poses_reach_their_spots(planner):
    for name in ("home", "left_zone", "right_zone"):
        q = planner.hover_q(name, getattr(CONFIG, name))
        X = planner.tip_pose(q)
        np.testing.assert_allclose(X.translation(),
                                   [*getattr(CONFIG, name), TOP + CONFIG.hover_height],
                                   atol=2e-3)
        assert X.rotation().matrix()[2, 2] < -0.999
        assert planner.is_free(q)


def test_planned_motion_is_collision_free_and_within_velocity_limits(planner):
    start = planner.hover_q("left_zone", CONFIG.left_zone)
    goal = planner.hover_q("right_zone", CONFIG.right_zone)
    planner.set_held_object("cup")
    try:
        path = planner.plan(start, goal)
    finally:
        planner.set_held_object(None)
    np.testing.assert_allclose(path[0], start)
    np.testing.assert_allclose(path[-1], goal)
    trajectory = planner.time_parameterize(path)
    times = np.linspace(0, trajectory.end_time(), 400)
    velocity = trajectory.MakeDerivative()
    speeds = np.abs(np.array([velocity.value(t).ravel() for t in times]))
    assert np.all(speeds <= planner.velocity_limits * CONFIG.speed_fraction + 1e-9)
    for q in (trajectory.value(t).ravel() for t in times):
        assert planner.is_free(q)


def test_the_arm_folded_into_itself_is_in_collision(planner):
    """Links of the right arm three or more joints apart are checked against each other: here
    the wrist, hand and gripper are folded back into the upper shoulder, clear of everything
    else."""
    assert not planner.is_free(np.array([-0.25, 0.23, 0.25, 2.23, -0.33, 2.03, 2.98]))


def test_planning_fails_for_a_goal_in_collision(planner):
    goal = planner.hover_q("right_zone", CONFIG.right_zone).copy()
    goal[1] += 0.3
    with pytest.raises(PlanningError, match="goal configuration is in collision"):
        planner.plan(planner.hover_q("home", CONFIG.home), goal)


def test_cartesian_path_follows_a_straight_line(planner):
    start = planner.hover_q("home", CONFIG.home)
    target = planner.spot_pose(CONFIG.home, 0.05)
    trajectory = planner.cartesian_path(start, [target])
    for t in np.linspace(0, trajectory.end_time(), 20):
        p = planner.tip_pose(trajectory.value(t).ravel()).translation()
        np.testing.assert_allclose(p[:2], CONFIG.home, atol=2e-3)
    np.testing.assert_allclose(planner.tip_pose(trajectory.value(trajectory.end_time())
                                                .ravel()).translation(),
                               target.translation(), atol=2e-3)
    with pytest.raises(PlanningError):
        planner.cartesian_path(start, [planner.spot_pose([1.5, -0.4], 0.05)])


def _observation(state, step, terminated=False):
    return Observation(state=np.array([state]), reward=np.array([float(terminated)]),
                       terminated=np.array([terminated]), succeeded=np.array([True]),
                       step=np.array([step]))


def test_optimal_policy_driver_walks_a_shortest_path():
    values = optimal_policy(np.random.default_rng(3))
    episodes = PolicyEpisodes(values=values, episodes=1, max_actions=50)
    state, step = START, 0
    while not episodes.done:
        episodes.decide(_observation(state, step, state == FINAL), AFFORDED[state])
        if episodes.command == RESET:
            break
        assert OPTIMAL_ACTIONS[state, episodes.command]
        state, step = int(TRANSITIONS[state, episodes.command]), step + 1
        episodes.decide(_observation(state, step - 1), AFFORDED[state])  # stale: ignored
    assert episodes.episode_actions == [13] and episodes.episode_rewards == [1.0]
    assert STATES[state] == FINAL_STATE
