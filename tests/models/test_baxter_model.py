"""Our Baxter model: forward-kinematics oracles, masses, limits, and Rethink's
published description, through its facts carried in ``baxter_reference/reference_values.json``
(joint angles and the hand poses they give, joint limits, link inertials; written once from the
description by ``baxter_reference/extract_reference.py``), so the check runs in every clone."""

import importlib.util
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from apprentice.models.drake_models import BAXTER_URL, register_models

EXTRACTOR = Path(__file__).resolve().parent / "baxter_reference" / "extract_reference.py"
REFERENCE = json.loads((EXTRACTOR.parent / "reference_values.json").read_text())
ARM_JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")


@pytest.fixture(scope="module")
def baxter():
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    register_models(parser)
    model = parser.AddModelsFromUrl(BAXTER_URL)[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base"))
    plant.Finalize()
    return plant, model, plant.CreateDefaultContext()


def _tip(baxter, q_right, frame="right_suction_tip"):
    plant, _, context = baxter
    q = np.zeros(plant.num_positions())
    q[:7] = q_right
    plant.SetPositions(context, q)
    return plant.GetFrameByName(frame).CalcPoseInWorld(context)


def test_joint_names_and_order(baxter):
    plant, _, _ = baxter
    names = [
        plant.get_joint(plant.GetJointByName(f"{side}_{j}").index()).position_start()
        for side in ("right", "left")
        for j in ARM_JOINTS
    ]
    assert names == list(range(14))
    assert np.array_equal(plant.MakeActuationMatrix(), np.eye(14))
    for frame in ("right_hand", "left_hand", "right_suction_tip", "base"):
        assert plant.HasFrameNamed(frame)


def test_spec_oracles(baxter):
    X = _tip(baxter, np.zeros(7))
    np.testing.assert_allclose(X.translation(), [0.854, -1.049, 0.321], atol=1e-3)
    np.testing.assert_allclose(X.rotation().matrix()[:, 2], [0.707, -0.707, 0], atol=1e-3)
    X = _tip(baxter, [0, -0.55, 0, 0.75, 0, 1.26, 0])
    np.testing.assert_allclose(X.translation(), [0.640, -0.835, 0.140], atol=1e-3)
    assert X.rotation().matrix()[2, 2] < -0.99


def test_masses_and_limits(baxter):
    plant, _, _ = baxter
    masses = {
        "upper_shoulder": 5.70,
        "lower_shoulder": 3.23,
        "upper_elbow": 4.31,
        "lower_elbow": 2.07,
        "upper_forearm": 2.25,
        "lower_forearm": 1.61,
        "wrist": 0.35,
        "hand": 0.19,
    }
    for link, mass in masses.items():
        assert plant.GetBodyByName(f"right_{link}").default_mass() == pytest.approx(mass)
    assert plant.GetBodyByName("right_suction_gripper").default_mass() == pytest.approx(0.3)
    s1 = plant.GetJointByName("right_s1")
    assert s1.position_lower_limits()[0] == pytest.approx(-2.147)
    assert s1.position_upper_limits()[0] == pytest.approx(1.047)
    assert s1.velocity_upper_limits()[0] == pytest.approx(1.5)
    assert plant.GetJointActuatorByName("right_w1_motor").effort_limit() == pytest.approx(15)
    assert s1.default_damping() == pytest.approx(0.7)


@pytest.mark.parametrize("side", ["right", "left"])
def test_matches_reference_for_random_joints(baxter, side):
    plant, _, context = baxter
    samples = REFERENCE["poses"][side]
    assert len(samples) == 20
    for sample in samples:
        q = np.zeros(plant.num_positions())
        for name, angle in sample["q"].items():
            q[plant.GetJointByName(name).position_start()] = angle
        plant.SetPositions(context, q)
        ours = plant.GetFrameByName(f"{side}_hand").CalcPoseInWorld(context).GetAsMatrix4()
        theirs = np.array(sample["X_base_hand"])
        np.testing.assert_allclose(ours[:3, 3], theirs[:3, 3], atol=1e-6)
        np.testing.assert_allclose(ours[:3, :3], theirs[:3, :3], atol=1e-6)


def test_the_carried_values_are_the_descriptions_where_it_is_present():
    spec = importlib.util.spec_from_file_location("extract_reference", EXTRACTOR)
    extractor = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(extractor)
    if not extractor.DEFAULT_URDF.is_file():
        pytest.skip("the reference description is not beside this clone (the JSON is used)")
    assert json.loads(json.dumps(extractor.extract(extractor.DEFAULT_URDF))) == REFERENCE


def test_joint_limits_match_reference(baxter):
    plant, _, _ = baxter
    assert len(REFERENCE["limits"]) == 14
    for name, limit in REFERENCE["limits"].items():
        joint = plant.GetJointByName(name)
        assert joint.position_lower_limits()[0] == pytest.approx(limit["lower"]), name
        assert joint.position_upper_limits()[0] == pytest.approx(limit["upper"]), name
        assert joint.velocity_upper_limits()[0] == pytest.approx(limit["velocity"]), name
        effort = plant.GetJointActuatorByName(f"{name}_motor").effort_limit()
        assert effort == pytest.approx(limit["effort"]), name


def test_object_dimensions_match_the_scene_files():
    """The planner's object shapes, the dirt rule, the grasp heights and the table size the
    config checks spots against are the SDFs'."""
    from apprentice.diagrams.baxter_config import TABLE_SIZE
    from apprentice.models.drake_models import (
        CUP_HEIGHT,
        CUP_RADIUS,
        CUP_URL,
        GRASP_HEIGHTS,
        SPONGE_SIZE,
        SPONGE_URL,
    )

    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    register_models(parser)
    for url in (SPONGE_URL, CUP_URL):
        parser.AddModelsFromUrl(url)
    plant.Finalize()
    for name in ("sponge", "cup"):
        grasp = plant.GetFrameByName("grasp", plant.GetModelInstanceByName(name))
        assert grasp.GetFixedPoseInBodyFrame().translation()[2] == pytest.approx(
            GRASP_HEIGHTS[name]
        )
    scene = Path(__file__).resolve().parents[2] / "models" / "scene"
    box = ET.parse(scene / "sponge.sdf").getroot().find(".//visual/geometry/box/size")
    assert [float(v) for v in box.text.split()] == pytest.approx(list(SPONGE_SIZE))
    cylinder = ET.parse(scene / "cup.sdf").getroot().find(".//visual/geometry/cylinder")
    assert float(cylinder.find("radius").text) == pytest.approx(CUP_RADIUS)
    assert float(cylinder.find("length").text) == pytest.approx(CUP_HEIGHT)
    top = ET.parse(scene / "table.sdf").getroot().find(".//collision/geometry/box/size")
    assert [float(v) for v in top.text.split()[:2]] == pytest.approx(list(TABLE_SIZE))


def test_arm_link_inertias_are_rethinks_not_solid_cylinders(baxter):
    """Stated facts of Rethink's description: the upper shoulder's centre of mass lies 0.191 m
    up its link (a solid cylinder puts it at 0.135 m) and its Izz is 36 g m^2 (a cylinder's
    12); the wrist's centre of mass is 19 mm along its z."""
    plant, _, _ = baxter
    shoulder = plant.GetBodyByName("right_upper_shoulder").default_spatial_inertia()
    assert shoulder.get_com()[2] == pytest.approx(0.19127)
    about_com = shoulder.Shift(shoulder.get_com()).CopyToFullMatrix6()[:3, :3]
    assert about_com[2, 2] == pytest.approx(0.0360, abs=2e-4)
    wrist = plant.GetBodyByName("left_wrist").default_spatial_inertia()
    assert wrist.get_com()[2] == pytest.approx(0.01855)


@pytest.mark.parametrize("side", ["right", "left"])
def test_arm_link_inertias_match_reference(baxter, side):
    """Every arm link's centre of mass and rotational inertia about it equal the reference
    description's (our masses are theirs rounded to 10 g)."""
    plant, _, _ = baxter
    for link in (
        "upper_shoulder",
        "lower_shoulder",
        "upper_elbow",
        "lower_elbow",
        "upper_forearm",
        "lower_forearm",
        "wrist",
        "hand",
    ):
        name = f"{side}_{link}"
        inertial = REFERENCE["inertials"][name]
        com, mass, i = inertial["com"], inertial["mass"], inertial["inertia"]
        theirs = np.array(
            [
                [i["ixx"], i["ixy"], i["ixz"]],
                [i["ixy"], i["iyy"], i["iyz"]],
                [i["ixz"], i["iyz"], i["izz"]],
            ]
        )
        ours = plant.GetBodyByName(name).default_spatial_inertia()
        np.testing.assert_allclose(ours.get_com(), com, atol=1e-9, err_msg=name)
        about_com = ours.Shift(ours.get_com()).CopyToFullMatrix6()[:3, :3]
        np.testing.assert_allclose(about_com, theirs, rtol=1e-6, atol=1e-10, err_msg=name)
        assert ours.get_mass() == pytest.approx(mass, abs=0.005)
