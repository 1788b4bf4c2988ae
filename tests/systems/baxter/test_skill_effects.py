"""Each skill's post-condition, checked on hand-set scenes read by the estimator: an action
succeeds only when its effect is there in the plant (``skills.effect_failure``); and the
straight tip motions' velocity profile."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity

from apprentice.diagrams.config import ExperimentConfig
from apprentice.models.drake_models import GRASP_HEIGHTS
from apprentice.systems.baxter.skill_executor import LINE_RAMP, line_progress
from apprentice.systems.baxter.skills import effect_failure
from apprentice.systems.baxter.task_state_estimator import read_scene, rests_on_table
from apprentice.systems.task.task_model import (
    CLEAN,
    DROP_CUP,
    DROP_SPONGE,
    GET_CUP,
    GET_SPONGE,
    GO_LEFT,
    GO_RIGHT,
    TaskState,
)

CONFIG = ExperimentConfig().baxter
TOP = CONFIG.table_top_z
HOVER = TOP + CONFIG.hover_height
STILL = {"sponge": 0.0, "cup": 0.0}


def _at(xy, z, R=None):
    return RigidTransform(R or RotationMatrix(), [xy[0], xy[1], z])


def _held_under(tip: RigidTransform, name: str) -> RigidTransform:
    """An object hanging from the tip by its grasp point, upright."""
    p = tip.translation()
    return _at(p[:2], p[2] - GRASP_HEIGHTS[name])


def _scene(tip, sponge, cup, wiped=(0.0, 0.0), speeds=STILL):
    return read_scene(CONFIG, tip, sponge, cup, speeds, wiped, GRASP_HEIGHTS)


def test_an_object_rests_only_on_the_table_upright_and_still():
    assert rests_on_table(_at(CONFIG.home, TOP - 0.001), 0.0, TOP)
    assert not rests_on_table(_at(CONFIG.home, TOP + 0.03), 0.0, TOP)  # in the air
    assert not rests_on_table(_at(CONFIG.home, TOP, RotationMatrix.MakeXRotation(1.5)), 0.0, TOP)
    assert not rests_on_table(_at(CONFIG.home, TOP), 0.2, TOP)  # still sliding


def test_get_succeeds_only_with_the_object_lifted_in_the_cup():
    tip = _at(CONFIG.home, HOVER)
    cup = _at(CONFIG.left_zone, TOP)
    before = TaskState(hand="home")
    lifted = _scene(tip, _held_under(tip, "sponge"), cup)
    assert effect_failure(GET_SPONGE, before, lifted, CONFIG) == ""
    left_behind = _scene(tip, _at(CONFIG.home, TOP), cup)
    assert "did not lift the sponge" in effect_failure(GET_SPONGE, before, left_behind, CONFIG)
    tip_left = _at(CONFIG.left_zone, HOVER)
    wrong = _scene(tip_left, _held_under(tip_left, "sponge"), _at(CONFIG.right_zone, TOP))
    assert "did not lift the cup" in effect_failure(GET_CUP, before, wrong, CONFIG)


def test_drop_succeeds_only_with_the_object_standing_still_on_its_spot():
    tip = _at(CONFIG.right_zone, HOVER)
    sponge = _at(CONFIG.home, TOP)
    before = TaskState(hand="right", held="cup", cup="hand")
    standing = _scene(tip, sponge, _at(CONFIG.right_zone, TOP - 0.001))
    assert effect_failure(DROP_CUP, before, standing, CONFIG) == ""
    fallen = _scene(
        tip, sponge, _at(CONFIG.right_zone, TOP + 0.04, RotationMatrix.MakeXRotation(1.57))
    )
    assert "does not stand" in effect_failure(DROP_CUP, before, fallen, CONFIG)
    rolling = _scene(tip, sponge, _at(CONFIG.right_zone, TOP), speeds={"sponge": 0.0, "cup": 0.3})
    assert "does not stand" in effect_failure(DROP_CUP, before, rolling, CONFIG)
    off = np.asarray(CONFIG.right_zone) + [0.0, 0.09]
    astray = _scene(tip, sponge, _at(off, TOP))
    assert "9 cm from the right spot" in effect_failure(DROP_CUP, before, astray, CONFIG)
    still_held = _scene(tip, sponge, _held_under(tip, "cup"))
    assert "still holds the cup" in effect_failure(DROP_CUP, before, still_held, CONFIG)
    home = _at(CONFIG.home, HOVER)
    before = TaskState(hand="home", held="sponge")
    dropped = _scene(home, _at(CONFIG.home, TOP), _at(CONFIG.left_zone, TOP))
    assert effect_failure(DROP_SPONGE, before, dropped, CONFIG) == ""


def test_clean_succeeds_only_with_the_sponge_kept_and_the_zone_clean():
    tip = _at(CONFIG.right_zone, HOVER)
    cup = _at(CONFIG.left_zone, TOP)
    before = TaskState(hand="right", held="sponge")
    done = _scene(tip, _held_under(tip, "sponge"), cup, wiped=(0.0, 0.95))
    assert effect_failure(CLEAN, before, done, CONFIG) == ""
    half = _scene(tip, _held_under(tip, "sponge"), cup, wiped=(0.0, 0.5))
    assert "right zone is 50 % wiped" in effect_failure(CLEAN, before, half, CONFIG)
    # The sponge lost on the zone: the state changed (held free), the effect did not happen,
    # even where the dirt it left wiped makes the estimate FINAL.
    lost = _scene(tip, _at(CONFIG.right_zone, TOP), cup, wiped=(1.0, 1.0))
    assert lost.state.is_final
    assert "sponge left the suction cup" in effect_failure(CLEAN, before, lost, CONFIG)


@pytest.mark.parametrize("action, spot", [(GO_RIGHT, "right_zone"), (GO_LEFT, "left_zone")])
def test_go_succeeds_only_at_the_spot_with_the_held_object_kept(action, spot):
    before = TaskState(hand="home", held="cup", cup="hand")
    tip = _at(getattr(CONFIG, spot), HOVER)
    sponge = _at(CONFIG.home, TOP)
    assert (
        effect_failure(action, before, _scene(tip, sponge, _held_under(tip, "cup")), CONFIG) == ""
    )
    dropped = _scene(tip, sponge, _at(CONFIG.home, TOP))
    assert "cup left the suction cup on the way" in effect_failure(action, before, dropped, CONFIG)
    short = _at(CONFIG.home, HOVER)
    stopped = _scene(short, sponge, _held_under(short, "cup"))
    assert "did not reach" in effect_failure(action, before, stopped, CONFIG)


@pytest.mark.parametrize("duration", [1.0, 0.3, 0.05])
def test_a_straight_tip_motion_starts_and_stops_without_a_velocity_step(duration):
    """The line's progress goes 0 -> 1 in ``duration`` with a rate that starts and ends at 0 and
    changes continuously (no velocity step at a line's or stroke's ends)."""
    times = np.linspace(-0.01, duration + 0.01, 4001)
    share, rate = np.array([line_progress(t, duration) for t in times]).T
    assert share[0] == 0.0 and share[-1] == 1.0
    assert np.all(np.diff(share) >= 0)
    assert rate[0] == 0.0 and rate[-1] == 0.0
    largest_step = np.abs(np.diff(rate)).max()
    assert largest_step < 2 * rate.max() * (times[1] - times[0]) / min(LINE_RAMP, duration / 2)
    np.testing.assert_allclose(np.gradient(share, times)[1:-1], rate[1:-1], atol=0.02 * rate.max())


def test_the_estimators_scene_reads_the_plants_state():
    """The estimator's ``scene`` output on a plant state set by hand: the cup knocked over on
    the right zone and the sponge sliding at home rest nowhere; set upright and still, both
    rest. (Poses and speeds come from the plant's state through the estimator's kinematics.)"""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    from apprentice.models.drake_models import (
        CUP_URL,
        SPONGE_URL,
        add_baxter,
        add_table,
        register_models,
    )
    from apprentice.systems.baxter.task_state_estimator import TaskStateEstimator

    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    register_models(parser)
    add_baxter(plant, parser)
    add_table(plant, parser, CONFIG)
    sponge, cup = (
        plant.GetBodyByName(name, parser.AddModelsFromUrl(url)[0])
        for name, url in (("sponge", SPONGE_URL), ("cup", CUP_URL))
    )
    plant.Finalize()
    tip = plant.GetBodyByName("right_suction_tip")
    estimator = TaskStateEstimator(CONFIG, plant, tip, sponge, cup, GRASP_HEIGHTS)
    context = estimator.CreateDefaultContext()
    plant_context = plant.CreateDefaultContext()
    estimator.GetInputPort("wiped_fraction").FixValue(context, [0.0, 0.95])

    def scene(cup_pose, sponge_speed):
        plant.SetFreeBodyPose(plant_context, cup, cup_pose)
        plant.SetFreeBodyPose(plant_context, sponge, _at(CONFIG.home, TOP))
        plant.SetFreeBodySpatialVelocity(
            plant_context, sponge, SpatialVelocity(np.zeros(3), [sponge_speed, 0.0, 0.0])
        )
        estimator.GetInputPort("plant_state").FixValue(
            context, plant.GetPositionsAndVelocities(plant_context)
        )
        return estimator.GetOutputPort("scene").Eval(context)

    knocked = scene(_at(CONFIG.right_zone, TOP + 0.04, RotationMatrix.MakeXRotation(1.57)), 0.3)
    assert knocked.resting == {"sponge": False, "cup": False}
    assert knocked.held == "free" and knocked.wiped == (0.0, 0.95)
    assert knocked.state.table == "right clean"
    upright = scene(_at(CONFIG.right_zone, TOP), 0.0)
    assert upright.resting == {"sponge": True, "cup": True}
    np.testing.assert_allclose(upright.xy["cup"], CONFIG.right_zone)
    assert upright.state.cup == "right"
