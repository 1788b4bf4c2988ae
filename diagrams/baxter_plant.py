"""The Baxter station's physics: plant, SceneGraph, table, objects and the arm's joint control.

``AddBaxterPlant`` adds to a builder a discrete MultibodyPlant (SAP) with the Baxter, the
table, the sponge and the cup, contact properties that hold the objects on the table,
the arm's control: implicit PD joint control (SAP) towards the plant's ``desired_state``
input, with a gravity-compensation feed-forward (``InverseDynamics`` on a control plant of the
robot alone) on the actuation input, and the suction cup's holds: one weld constraint per
object between the cup's lip and the object's grasp face, declared before ``Finalize`` and
off until the cup seals (``BaxterPlant.set_weld``). Nothing else: the full station
(``diagrams/baxter_station.py``) adds the skill executor, differential IK, suction, dirt and
the estimator, and the speed benchmark runs this alone as the bare plant.
"""

import dataclasses

import numpy as np
from pydrake.geometry import (
    Box,
    SceneGraph,
    SceneGraphConfig,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.controllers import InverseDynamics

from apprentice.models.drake_models import (
    CUP_URL,
    SPONGE_URL,
    add_baxter,
    add_table,
    register_models,
)
from apprentice.systems.baxter.arm_planner import LEFT_ARM_PARK

OBJECTS = ("sponge", "cup")
FLOOR_Z = -0.924
# Implicit PD gains (N m / rad, N m s / rad) of s0, s1, e0, e1, w0, w1, w2.
KP = np.array([1500.0, 1500.0, 800.0, 800.0, 200.0, 200.0, 100.0])
KD = np.array([80.0, 80.0, 40.0, 40.0, 8.0, 8.0, 4.0])


WELD_GAP = 0.001
"""Where a held object's grasp face sits under the lip (m): the weld holds it flat against the
cup, a millimetre clear of the gripper's own collision cylinder so that the two do not touch."""
POINT_STIFFNESS = 1e5
"""N/m of every point contact (Drake's default lets a 50 g sponge sink through the table)."""
RELAXATION_TIME = 0.1
"""SAP's contact dissipation (s): it damps a contact with the relaxation time times its
stiffness (Drake's SAP contact model; it ignores the Hunt-Crossley dissipation, which belongs
to the TAMSI and similar models)."""


def _contact_config() -> SceneGraphConfig:
    """Point contact stiff enough to hold a 50 g sponge on the table (Drake's default point
    stiffness lets it sink through), damped by SAP's relaxation time."""
    config = SceneGraphConfig()
    props = config.default_proximity_properties
    props.point_stiffness = POINT_STIFFNESS
    props.relaxation_time = RELAXATION_TIME
    props.static_friction = 0.8
    props.dynamic_friction = 0.6
    return config


@dataclasses.dataclass
class BaxterPlant:
    """The plant of a station and handles to its parts."""

    plant: MultibodyPlant
    scene_graph: SceneGraph
    baxter: object
    bodies: dict
    """The objects' bodies by name ("sponge", "cup")."""
    tip: object
    """The body of frame ``right_suction_tip`` (the suction cup's lip)."""
    table: object
    control_plant: MultibodyPlant
    """The Baxter alone, which the gravity compensation holds by reference (kept alive here)."""
    welds: dict
    """Each object's weld constraint to the cup's lip, by name (off unless the cup holds it)."""

    def set_weld(self, plant_context, held: str | None) -> None:
        """Switch the welds on ``plant_context`` so that only ``held``'s is on (None: none)."""
        for name, weld in self.welds.items():
            on = name == held
            if self.plant.GetConstraintActiveStatus(plant_context, weld) != on:
                self.plant.SetConstraintActiveStatus(plant_context, weld, on)

    def set_start_as_default(self, config, arm_q: np.ndarray) -> np.ndarray:
        """Make an episode's start the plant's default state (so a new Context begins there)
        and return that state: the right arm at ``arm_q``, the left arm parked, the sponge at
        home and the cup on the left zone, at rest."""
        self.plant.SetDefaultPositions(self.baxter, np.concatenate([arm_q, LEFT_ARM_PARK]))
        for name, xy in (("sponge", config.home), ("cup", config.left_zone)):
            self.plant.SetDefaultFloatingBaseBodyPose(
                self.bodies[name], RigidTransform([xy[0], xy[1], config.table_top_z])
            )
        return self.plant.GetPositionsAndVelocities(self.plant.CreateDefaultContext())


def AddBaxterPlant(builder, config) -> BaxterPlant:
    """Add the station's physics to ``builder`` (``config``: a BaxterStationConfig).

    The plant's ``desired_state`` input for the Baxter is left for the caller to connect (the
    right arm's and the parked left arm's [q; v]); so is its applied spatial force input.
    """
    plant_config = MultibodyPlantConfig(
        time_step=config.time_step,
        discrete_contact_approximation="sap",
    )
    plant, scene_graph = AddMultibodyPlant(plant_config, _contact_config(), builder)
    parser = Parser(plant)
    register_models(parser)
    baxter = add_baxter(plant, parser)
    add_table(plant, parser, config)
    plant.RegisterCollisionGeometry(
        plant.world_body(),
        RigidTransform([0, 0, FLOOR_Z - 0.05]),
        Box(4.0, 4.0, 0.1),
        "floor",
        CoulombFriction(0.8, 0.6),
    )
    bodies = {
        name: plant.GetBodyByName(name, parser.AddModelsFromUrl(url)[0])
        for name, url in (("sponge", SPONGE_URL), ("cup", CUP_URL))
    }
    for side in ("right", "left"):
        for j, joint in enumerate(("s0", "s1", "e0", "e1", "w0", "w1", "w2")):
            plant.GetJointActuatorByName(f"{side}_{joint}_motor").set_controller_gains(
                PdControllerGains(p=KP[j], d=KD[j])
            )
    tip = plant.GetBodyByName("right_suction_tip")
    welds = {
        name: plant.AddWeldConstraint(
            tip,
            RigidTransform(),
            body,
            grasp_pose_in_body(plant, body) @ RigidTransform([0, 0, -WELD_GAP]),
        )
        for name, body in bodies.items()
    }
    plant.Finalize()
    # Self-contact is on: the Baxter's links collide with each other except where its model's
    # collision filter groups say they touch by design (neighbouring links of an arm, the
    # shoulders in the torso), as the planner checks them.

    control_plant = MultibodyPlant(0.0)
    control_parser = Parser(control_plant)
    register_models(control_parser)
    add_baxter(control_plant, control_parser)
    control_plant.Finalize()
    gravity = builder.AddNamedSystem(
        "gravity_compensation",
        InverseDynamics(control_plant, InverseDynamics.InverseDynamicsMode.kGravityCompensation),
    )
    builder.Connect(plant.get_state_output_port(baxter), gravity.get_input_port_estimated_state())
    builder.Connect(
        gravity.get_output_port_generalized_force(), plant.get_actuation_input_port(baxter)
    )
    return BaxterPlant(
        plant=plant,
        scene_graph=scene_graph,
        baxter=baxter,
        bodies=bodies,
        tip=tip,
        table=plant.GetBodyByName("table_top"),
        control_plant=control_plant,
        welds=welds,
    )


def grasp_pose_in_body(plant, body) -> RigidTransform:
    """Frame ``grasp`` of an object (the centre of its top face, z into the object) in the
    object's body frame."""
    return plant.GetFrameByName("grasp", body.model_instance()).GetFixedPoseInBodyFrame()
