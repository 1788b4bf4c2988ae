"""The plain cores of the Baxter station: dirt wiping, the suction cup's seal, the task-state
estimator, the arm planner (keyed plans), and the fixed-policy driver."""

import dataclasses

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from apprentice.diagrams.config import ExperimentConfig
from apprentice.models.drake_models import GRASP_HEIGHTS, SPONGE_SIZE, suction_pull
from apprentice.systems.baxter.arm_planner import ArmPlanner, PlanningError
from apprentice.systems.baxter.dirt_wiper import DirtField
from apprentice.systems.baxter.skill_executor import plan_seed
from apprentice.systems.baxter.skills import wiping_strokes
from apprentice.systems.baxter.suction_cup import hold_demand, seal_failure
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


PRESS, SLIDE, DT = CONFIG.press_force, 0.15, 0.02


def test_dirt_is_wiped_only_under_a_sponge_pressed_and_sliding():
    field = DirtField(CONFIG)
    rubbed = field.fresh()
    assert field.fractions(rubbed).tolist() == [0.0, 0.0]
    on_zone = _on_table(CONFIG.right_zone)
    long = 10 * CONFIG.wipe_time
    # A still sponge (at every allowed press force), a sponge resting on its own weight, one
    # hovering: nothing is wiped.
    for force in (CONFIG.wipe_force, PRESS, 15.0, 30.0):
        assert not field.wiped(field.rub(rubbed, on_zone, force, 0.0, long))["right"].any()
    assert not field.wiped(field.rub(rubbed, on_zone, 0.49, SLIDE, long))["right"].any()
    assert not field.wiped(field.rub(rubbed, on_zone, 0.0, SLIDE, long))["right"].any()
    # Pressed and sliding, but not for long enough: still dirty; long enough: wiped.
    brief = field.rub(rubbed, on_zone, PRESS, SLIDE, CONFIG.wipe_time / 2)
    assert not field.wiped(brief)["right"].any()
    pressed = field.rub(brief, on_zone, PRESS, SLIDE, CONFIG.wipe_time / 2)
    n = CONFIG.dirt_cells
    # The 8 cells the sponge's 7 x 10 cm bottom overlaps (two columns of 4.5 cm cells across
    # its width, the four rows its 10 cm length reaches into).
    assert field.wiped(pressed)["right"].sum() == 8
    assert not field.wiped(pressed)["left"].any()
    for dx in np.linspace(-0.055, 0.055, 3):
        for dy in np.linspace(-0.07, 0.07, 8):
            xy = np.asarray(CONFIG.left_zone) + (dx, dy)
            pressed = field.rub(pressed, _on_table(xy), PRESS, SLIDE, CONFIG.wipe_time)
    assert field.wiped(pressed)["left"].all() and len(pressed["left"]) == n * n


def _on_edge(x_edge: float, y: float, tilt: float) -> RigidTransform:
    """A sponge resting on the long edge of its bottom at x = ``x_edge`` (running along y),
    the face rising at ``tilt`` (rad) towards +x."""
    half_x = SPONGE_SIZE[0] / 2
    X_edge = RigidTransform(RotationMatrix.MakeYRotation(-tilt), [x_edge, y, TOP])
    return X_edge @ RigidTransform([half_x, 0, 0])


def test_an_edge_contact_wipes_only_under_the_edge():
    """A sponge tilted 11.4 degrees onto one long edge, pressed and slid along it over the
    zone: only the column of cells under that edge is wiped; flat on the same path, the three
    columns its 7 cm width reaches over from that edge."""
    field = DirtField(CONFIG)
    centers = field.centers["right"]
    cell = CONFIG.zone_size / CONFIG.dirt_cells
    x_edge = float(np.unique(centers[:, 0])[1])  # over a column of cell centres
    edge, flat = field.fresh(), field.fresh()
    for y in np.linspace(-0.1, 0.1, 21) + CONFIG.right_zone[1]:
        edge = field.rub(edge, _on_edge(x_edge, y, np.radians(11.4)), PRESS, SLIDE, 0.05)
        flat = field.rub(flat, _on_edge(x_edge, y, 0.0), PRESS, SLIDE, 0.05)
    wiped = field.wiped(edge)["right"]
    assert wiped.sum() == CONFIG.dirt_cells
    assert np.all(np.abs(centers[wiped, 0] - x_edge) < cell / 2)
    assert field.wiped(flat)["right"].sum() == 3 * CONFIG.dirt_cells


@pytest.mark.parametrize("zone_size", [0.05, 0.12, 0.18, 0.22, 0.26, 0.3])
@pytest.mark.parametrize("dirt_cells", [2, 4, 7, 12])
def test_wiping_strokes_cover_the_zone(zone_size, dirt_cells):
    """Strokes at the stroke speed, sampled every wiper period, rub every cell long enough."""
    config = dataclasses.replace(CONFIG, zone_size=zone_size, dirt_cells=dirt_cells)
    field = DirtField(config)
    rubbed = field.fresh()
    strokes = wiping_strokes(config.right_zone, zone_size)
    for a, b in zip(strokes[:-1], strokes[1:]):
        steps = max(2, int(np.linalg.norm(b - a) / (config.cartesian_speed * DT)))
        for s in np.linspace(0, 1, steps):
            rubbed = field.rub(
                rubbed, _on_table((1 - s) * a + s * b), PRESS, config.cartesian_speed, DT
            )
    assert field.wiped(rubbed)["right"].all()


def test_the_suction_cup_seals_only_close_square_and_centred():
    X_WG = RigidTransform(RotationMatrix.MakeXRotation(np.pi), [0.5, -0.4, 0.0])  # z down

    def tip(dz=0.0, dx=0.0, tilt=0.0):
        R = RotationMatrix.MakeXRotation(np.pi) @ RotationMatrix.MakeYRotation(tilt)
        return RigidTransform(R, [0.5 + dx, -0.4, dz])

    rng, side = CONFIG.suction_range, CONFIG.suction_tolerance
    assert seal_failure(tip(0.002), X_WG, rng, side) == ""
    assert seal_failure(tip(0.004, 0.004, 0.15), X_WG, rng, side) == ""
    assert "mm from the face" in seal_failure(tip(0.05), X_WG, rng, side)
    assert "mm from the face" in seal_failure(tip(rng + 0.001), X_WG, rng, side)
    assert "off the face's centre" in seal_failure(tip(0.002, 0.02), X_WG, rng, side)
    assert "degrees" in seal_failure(tip(0.002, 0.0, 0.5), X_WG, rng, side)
    assert suction_pull(CONFIG) == pytest.approx(np.pi * 0.02**2 * 30e3)


def test_the_hold_demand_is_newton_and_euler_about_the_grasp_point():
    """Held still, the cup carries the weight and, with the centre of mass off to the side of
    the grasp point, its moment; accelerated up, more; spun up, the inertia's moment."""
    I_C = np.diag([1e-3, 2e-3, 3e-3])
    zero = np.zeros(3)
    force, moment = hold_demand(2.0, I_C, zero, zero, zero, zero)
    np.testing.assert_allclose(force, [0, 0, 2.0 * 9.81])
    np.testing.assert_allclose(moment, zero)
    _, moment = hold_demand(2.0, I_C, np.array([0.1, 0, 0]), zero, zero, zero)
    np.testing.assert_allclose(moment, [0, -0.1 * 2.0 * 9.81, 0])  # p_GC x F
    force, _ = hold_demand(2.0, I_C, zero, np.array([0, 0, 1.0]), zero, zero)
    np.testing.assert_allclose(force, [0, 0, 2.0 * 10.81])
    _, moment = hold_demand(2.0, I_C, zero, zero, zero, np.array([0, 0, 5.0]))
    np.testing.assert_allclose(moment, [0, 0, 3e-3 * 5.0], atol=1e-12)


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
        np.testing.assert_allclose(
            X.translation(), [*getattr(CONFIG, name), TOP + CONFIG.hover_height], atol=2e-3
        )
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


def test_a_plan_replays_from_its_seed(planner):
    """OMPL is seeded per plan (from the run's key and the step): the same seed, the same
    path, whatever was planned in between."""
    start = planner.hover_q("home", CONFIG.home)
    goal = planner.hover_q("right_zone", CONFIG.right_zone)
    first = planner.plan(start, goal, seed=plan_seed(7, 3))
    planner.plan(start, goal, seed=plan_seed(8, 1))
    np.testing.assert_array_equal(planner.plan(start, goal, seed=plan_seed(7, 3)), first)
    assert plan_seed(7, 3) != plan_seed(7, 4) and plan_seed(7, 3) != plan_seed(8, 3)
    with pytest.raises(ValueError, match="OMPL seed 0"):
        planner.plan(start, goal, seed=0)


def _observation(state, step, terminated=False):
    return Observation(
        state=np.array([state]),
        reward=np.array([float(terminated)]),
        terminated=np.array([terminated]),
        succeeded=np.array([True]),
        step=np.array([step]),
    )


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


def test_straight_tip_paths_are_checked_for_collisions():
    """Down from the hover pose to just above the sponge is clear; a path that drives the
    wrist into the table is refused, naming the link and the table (the hand and gripper,
    which touch by design, are not what it names)."""
    planner = ArmPlanner(CONFIG)
    q = planner.hover_q("home", CONFIG.home)
    assert planner.tip_path_failure(q, [planner.spot_pose(CONFIG.home, 0.045)]) == ""
    reason = planner.tip_path_failure(q, [planner.spot_pose(CONFIG.home, -0.25)])
    assert "into the table" in reason
    assert "right_hand" not in reason and "gripper" not in reason
