"""Our Baxter looks like one: the head on Rethink's pan-joint frame with the screen and its
218 mm x 160 mm display facing forward, the torso, pedestal, head and screen inertials
Rethink's; drawn (illustration geometry) but not colliding, so that planning is unchanged."""

import numpy as np
import pytest
from pydrake.geometry import Role, SceneGraph
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from apprentice.models.drake_models import BAXTER_URL, register_models


@pytest.fixture(scope="module")
def baxter():
    plant = MultibodyPlant(0.0)
    scene_graph = SceneGraph()
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    parser = Parser(plant)
    register_models(parser)
    parser.AddModelsFromUrl(BAXTER_URL)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base"))
    plant.Finalize()
    return plant, scene_graph, plant.CreateDefaultContext()


def _pose(baxter, frame: str):
    plant, _, context = baxter
    return plant.GetFrameByName(frame).CalcPoseInWorld(context)


def test_the_head_and_screen_sit_on_rethinks_frames(baxter):
    np.testing.assert_allclose(_pose(baxter, "head").translation(), [0.06, 0, 0.686], atol=1e-9)
    screen = _pose(baxter, "screen")
    np.testing.assert_allclose(screen.translation(), [0.1827, 0, 0.686], atol=1e-9)
    # The screen faces forward, tilted 10 deg down; its x axis runs to the robot's left.
    np.testing.assert_allclose(screen.rotation().col(2), [0.9839, 0, -0.1788], atol=1e-4)
    np.testing.assert_allclose(screen.rotation().col(0), [0, 1, 0], atol=1e-6)
    np.testing.assert_allclose(
        _pose(baxter, "display").translation(), [0.1798, 0, 0.6703], atol=1e-4
    )
    np.testing.assert_allclose(
        _pose(baxter, "sonar_ring").translation(), [0.0947, 0, 0.817], atol=1e-9
    )


def _geometries(baxter, body: str, role):
    plant, scene_graph, _ = baxter
    inspector = scene_graph.model_inspector()
    frame = plant.GetBodyFrameIdOrThrow(plant.GetBodyByName(body).index())
    return [inspector.GetShape(g) for g in inspector.GetGeometries(frame, role)]


def test_the_display_is_drawn_at_rethinks_size_and_the_head_never_collides(baxter):
    (display,) = _geometries(baxter, "display", Role.kIllustration)
    assert (display.width(), display.depth()) == pytest.approx((0.218, 0.16))
    for body in ("head", "screen", "display", "sonar_ring"):
        assert _geometries(baxter, body, Role.kProximity) == []
    assert len(_geometries(baxter, "head", Role.kIllustration)) >= 1
    assert len(_geometries(baxter, "screen", Role.kIllustration)) >= 1
    # Torso and pedestal: drawn in several parts, each colliding as one box.
    for body in ("torso", "pedestal"):
        assert len(_geometries(baxter, body, Role.kIllustration)) >= 5
        assert len(_geometries(baxter, body, Role.kProximity)) == 1


def test_both_arms_are_drawn_with_a_housing_on_every_joint(baxter):
    for side in ("right", "left"):
        for link in ("upper_shoulder", "lower_shoulder", "upper_elbow", "lower_elbow"):
            shapes = _geometries(baxter, f"{side}_{link}", Role.kIllustration)
            assert len(shapes) == 2 and all(type(s).__name__ == "Cylinder" for s in shapes)


@pytest.mark.parametrize(
    "body, mass, com",
    [
        ("torso", 35.336455, [0, 0, 0]),
        ("pedestal", 60.86397744, [0, 0, 0]),
        ("head", 0.547767, [0, 0, 0]),
        ("screen", 0.440171, [0, 0, 0]),
    ],
)
def test_body_inertials_are_rethinks(baxter, body, mass, com):
    plant, _, _ = baxter
    inertia = plant.GetBodyByName(body).default_spatial_inertia()
    assert inertia.get_mass() == pytest.approx(mass)
    np.testing.assert_allclose(inertia.get_com(), com, atol=1e-12)
