"""The Baxter station: the cleaning task carried out by a simulated Baxter arm.

Two levels:
- ``MakeBaxterWorld`` builds the physics: a discrete MultibodyPlant (SAP) with the Baxter, the
  table, the sponge and the cup, contact properties that hold objects on the table, implicit PD
  joint control towards a ``JointTrajectorySource`` with gravity compensation feed-forward
  (``InverseDynamics`` on a control plant of the robot alone), suction as one weld constraint per
  object (off until the tip touches that object), the ``DirtWiper``, the ``TaskStateEstimator``
  and, given a Meshcat, a visualizer. It runs in its own Simulator: the suction welds are
  switched with ``SetConstraintActiveStatus`` on the plant's context, which no system can do
  from inside a Diagram's events, and the learner's clock (one tick per decision) is not the
  physics clock (seconds of motion per action).
- ``AddBaxterRobot`` puts an ``ActionExecutor`` driving that world into the learning Diagram,
  with the robot interface of ``SymbolicTable``: input ``command``, output ``observation``.
"""

import dataclasses
from pathlib import Path
from time import perf_counter

import numpy as np
from pydrake.geometry import (
    Box,
    CollisionFilterDeclaration,
    GeometrySet,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Role,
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
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder

from apprentice.diagrams.config import ConfigError
from apprentice.models.drake_models import (
    CUP_URL,
    GRASP_HEIGHTS,
    SPONGE_URL,
    add_baxter,
    add_table,
    register_models,
)
from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.baxter.action_executor import ActionExecutor, ActionSkills
from apprentice.systems.baxter.arm_planner import ARM_DOF, LEFT_ARM_PARK, ArmPlanner, PlanningError
from apprentice.systems.baxter.dirt_wiper import DirtWiper
from apprentice.systems.baxter.joint_trajectory_source import (
    JointTrajectorySource,
    TimedTrajectory,
    hold,
)
from apprentice.systems.baxter.task_state_estimator import TaskStateEstimator

OBJECTS = ("sponge", "cup")
FLOOR_Z = -0.924
CAMERA_POSITION, CAMERA_TARGET, CAMERA_ZOOM = [1.75, -1.55, 0.55], [0.5, -0.45, -0.12], 1.3
# Implicit PD gains (N m / rad, N m s / rad) of s0, s1, e0, e1, w0, w1, w2.
KP = np.array([1500.0, 1500.0, 800.0, 800.0, 200.0, 200.0, 100.0])
KD = np.array([80.0, 80.0, 40.0, 40.0, 8.0, 8.0, 4.0])


def _contact_config() -> SceneGraphConfig:
    """SPEC 6: the default point stiffness lets a 50 g sponge sink through the table."""
    config = SceneGraphConfig()
    props = config.default_proximity_properties
    props.point_stiffness = 1e5
    props.hunt_crossley_dissipation = 20.0
    props.static_friction = 0.8
    props.dynamic_friction = 0.6
    return config


@dataclasses.dataclass
class BaxterWorld:
    """The physics of the station and handles to what the executor reads and switches."""

    config: object
    diagram: object
    plant: MultibodyPlant
    baxter: object
    bodies: dict
    welds: dict
    source: JointTrajectorySource
    wiper: DirtWiper
    estimator: TaskStateEstimator
    visualizer: object
    meshcat: object
    simulator: Simulator
    start_arm: np.ndarray
    control_plant: MultibodyPlant
    physics_wall_time: float = 0.0
    """Wall-clock seconds spent advancing the physics so far (for the speed benchmark)."""

    # --- contexts ------------------------------------------------------------------------
    @property
    def root_context(self):
        return self.simulator.get_mutable_context()

    def _context(self, system):
        """The (mutable) context of one of the world's systems."""
        return system.GetMyMutableContextFromRoot(self.root_context)

    @property
    def time(self) -> float:
        return self.root_context.get_time()

    # --- what the robot can read -----------------------------------------------------------
    def arm_q(self) -> np.ndarray:
        return self.plant.GetPositions(self._context(self.plant), self.baxter)[:ARM_DOF]

    def tip_pose(self) -> RigidTransform:
        return self.plant.GetFrameByName("right_suction_tip").CalcPoseInWorld(
            self._context(self.plant))

    def object_pose(self, name: str) -> RigidTransform:
        return self.plant.EvalBodyPoseInWorld(self._context(self.plant), self.bodies[name])

    def grasp_point(self, name: str) -> np.ndarray:
        return self.object_pose(name).multiply([0.0, 0.0, GRASP_HEIGHTS[name]])

    def task_state(self):
        """The estimator's reading of the scene (a ``TaskState``)."""
        return self.estimator.get_output_port().Eval(self._context(self.estimator))

    def wiped(self) -> dict:
        """Which dirt cells are wiped, ``{"left": bools, "right": bools}``."""
        return self.wiper.wiped(self._context(self.wiper))

    def suction_on(self, name: str) -> bool:
        return self.plant.GetConstraintActiveStatus(self._context(self.plant), self.welds[name])

    # --- what the robot can do ---------------------------------------------------------------
    def set_suction(self, name: str, on: bool) -> None:
        self.plant.SetConstraintActiveStatus(self._context(self.plant), self.welds[name], on)

    def run(self, trajectory, settle: float = 0.25) -> None:
        """Track a right-arm joint trajectory from now to its end, then ``settle`` seconds."""
        timed = TimedTrajectory(trajectory, self.time)
        self.source.set_trajectory(self._context(self.source), timed)
        self._advance_to(timed.end_time() + settle)

    def wait(self, duration: float) -> None:
        self._advance_to(self.time + duration)

    def _advance_to(self, time: float) -> None:
        began = perf_counter()
        self.simulator.AdvanceTo(time)
        self.physics_wall_time += perf_counter() - began

    def reset(self, settle: float = 0.3) -> None:
        """The start of an episode: arm at home, sponge at home, cup on the left, all dirty.

        Objects, dirt and arm are put back directly (teleported), not carried back.
        """
        plant_context = self._context(self.plant)
        for name in OBJECTS:
            self.set_suction(name, False)
        q = np.concatenate([self.start_arm, LEFT_ARM_PARK])
        self.plant.SetPositions(plant_context, self.baxter, q)
        for name, xy in (("sponge", self.config.home), ("cup", self.config.left_zone)):
            self.plant.SetFreeBodyPose(plant_context, self.bodies[name],
                                       RigidTransform([xy[0], xy[1], self.config.table_top_z]))
        self.plant.SetVelocities(plant_context, np.zeros(self.plant.num_velocities()))
        self.source.set_trajectory(self._context(self.source), hold(self.start_arm, self.time))
        self.wiper.reset(self._context(self.wiper))
        self.wait(settle)

    def snapshot(self):
        """A copy of the whole physical state (poses, suction, dirt, arm command)."""
        return self.root_context.Clone()

    def restore(self, snapshot) -> None:
        """Go back to a ``snapshot`` (its time included)."""
        self.root_context.SetTimeStateAndParametersFrom(snapshot)
        self.simulator.Initialize()

    # --- recording --------------------------------------------------------------------------
    def start_recording(self) -> None:
        """Record what Meshcat shows from now on (robot, objects and dirt)."""
        if self.visualizer is not None:
            self.visualizer.StartRecording()
            self.wiper.redraw(self._context(self.wiper))

    def save_recording(self, path) -> None:
        """Write the Meshcat animation so far as a self-contained HTML page."""
        if self.visualizer is None:
            raise RuntimeError("the station was built without a Meshcat (meshcat=None): there "
                               "is no recording to save")
        self.visualizer.StopRecording()
        self.visualizer.PublishRecording()
        write_atomically(Path(path), self.meshcat.StaticHtml())


def MakeBaxterWorld(config, start_arm: np.ndarray, meshcat=None) -> BaxterWorld:
    """Build and initialise the station's physics (``config`` is a ``BaxterStationConfig``).

    ``start_arm`` is the right arm's home configuration (the planner's hover over home).
    """
    builder = DiagramBuilder()
    plant_config = MultibodyPlantConfig(time_step=config.time_step,
                                        discrete_contact_approximation="sap")
    plant, scene_graph = AddMultibodyPlant(plant_config, _contact_config(), builder)
    parser = Parser(plant)
    register_models(parser)
    baxter = add_baxter(plant, parser)
    add_table(plant, parser, config)
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform([0, 0, FLOOR_Z - 0.05]),
                                    Box(4.0, 4.0, 0.1), "floor", CoulombFriction(0.8, 0.6))
    sponge = plant.GetBodyByName("sponge", parser.AddModelsFromUrl(SPONGE_URL)[0])
    cup = plant.GetBodyByName("cup", parser.AddModelsFromUrl(CUP_URL)[0])
    bodies = {"sponge": sponge, "cup": cup}
    gripper = plant.GetBodyByName("right_suction_gripper")
    tip = plant.GetBodyByName("right_suction_tip")
    welds = {name: plant.AddWeldConstraint(tip, RigidTransform(), body,
                                           plant.GetFrameByName("grasp", body.model_instance())
                                           .GetFixedPoseInBodyFrame())
             for name, body in bodies.items()}
    for side in ("right", "left"):
        for j, joint in enumerate(("s0", "s1", "e0", "e1", "w0", "w1", "w2")):
            plant.GetJointActuatorByName(f"{side}_{joint}_motor").set_controller_gains(
                PdControllerGains(p=KP[j], d=KD[j]))
    plant.Finalize()
    _filter_collisions(plant, scene_graph, baxter, gripper, bodies)

    control_plant = MultibodyPlant(0.0)
    control_parser = Parser(control_plant)
    register_models(control_parser)
    add_baxter(control_plant, control_parser)
    control_plant.Finalize()
    gravity = builder.AddNamedSystem("gravity_compensation", InverseDynamics(
        control_plant, InverseDynamics.InverseDynamicsMode.kGravityCompensation))
    builder.Connect(plant.get_state_output_port(baxter), gravity.get_input_port_estimated_state())
    builder.Connect(gravity.get_output_port_generalized_force(),
                    plant.get_actuation_input_port(baxter))
    source = builder.AddNamedSystem("joint_trajectory_source",
                                    JointTrajectorySource(start_arm, LEFT_ARM_PARK))
    builder.Connect(source.get_output_port(), plant.get_desired_state_input_port(baxter))
    table = plant.GetBodyByName("table_top")
    wiper = builder.AddNamedSystem("dirt_wiper", DirtWiper(config, sponge.index(),
                                                           table.index(), meshcat))
    builder.Connect(plant.get_body_poses_output_port(), wiper.GetInputPort("body_poses"))
    builder.Connect(plant.get_contact_results_output_port(),
                    wiper.GetInputPort("contact_results"))
    estimator = builder.AddNamedSystem("task_state_estimator", TaskStateEstimator(
        config, tip.index(), sponge.index(), cup.index(), GRASP_HEIGHTS))
    builder.Connect(plant.get_body_poses_output_port(),
                    estimator.GetInputPort("body_poses"))
    builder.Connect(wiper.get_output_port(), estimator.GetInputPort("wiped_fraction"))
    visualizer = None
    if meshcat is not None:
        _frame_the_view(meshcat)
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, meshcat,
            MeshcatVisualizerParams(publish_period=1 / 30, role=Role.kIllustration))
    diagram = builder.Build()
    diagram.set_name("baxter_world")
    simulator = Simulator(diagram)
    simulator.set_target_realtime_rate(config.realtime_rate)
    world = BaxterWorld(config=config, diagram=diagram, plant=plant, baxter=baxter,
                        bodies=bodies, welds=welds, source=source, wiper=wiper,
                        estimator=estimator, visualizer=visualizer, meshcat=meshcat,
                        simulator=simulator, start_arm=np.asarray(start_arm, dtype=float),
                        control_plant=control_plant)
    simulator.Initialize()
    world.reset()
    return world


def _frame_the_view(meshcat) -> None:
    """Look at the robot and the table from the front right (for live viewers and pages)."""
    meshcat.SetCameraPose(CAMERA_POSITION, CAMERA_TARGET)
    meshcat.SetProperty("/Cameras/default/rotated/<object>", "zoom", CAMERA_ZOOM)


def _filter_collisions(plant, scene_graph, baxter, gripper, bodies) -> None:
    """No self-contact inside the robot (the planner keeps the arm clear of the torso, the
    parked arm and its own links three or more joints apart), and none between the suction
    gripper and the objects (a held object is welded to it)."""
    robot = GeometrySet([g for body_index in plant.GetBodyIndices(baxter)
                         for g in plant.GetCollisionGeometriesForBody(plant.get_body(body_index))])
    objects = GeometrySet([g for body in bodies.values()
                           for g in plant.GetCollisionGeometriesForBody(body)])
    gripper_set = GeometrySet(plant.GetCollisionGeometriesForBody(gripper))
    manager = scene_graph.collision_filter_manager()
    manager.Apply(CollisionFilterDeclaration().ExcludeWithin(robot)
                  .ExcludeBetween(gripper_set, objects))


def MakeBaxterStation(config, meshcat=None, seed: int = 0) -> ActionSkills:
    """The planner, the world and the skills of a station (``config``: BaxterStationConfig;
    ``seed``: the experiment's seed, for the motion planner).

    Raises ConfigError naming the spot whose hover pose the arm cannot reach.
    """
    planner = ArmPlanner(config, seed)
    for spot in ("home", "left_zone", "right_zone"):
        try:
            planner.hover_q(spot, getattr(config, spot))
        except PlanningError as error:
            raise ConfigError(f"baxter.{spot} = {getattr(config, spot)!r} is invalid: {error}; "
                              "move the spot within reach (SPEC 5) or change "
                              "baxter.hover_height") from None
    world = MakeBaxterWorld(config, planner.hover_q("home", config.home), meshcat)
    return ActionSkills(world, planner, GRASP_HEIGHTS)


def AddBaxterRobot(builder, config, meshcat=None):
    """Add the Baxter station to ``builder`` as the robot of the learning Diagram.

    ``config`` is the ExperimentConfig (its ``baxter`` section is used). Returns the
    executor's "command" input port, its "observation" output port and the period at which
    the learner should poll for fresh observations.
    """
    skills = MakeBaxterStation(config.baxter, meshcat, config.seed)
    executor = builder.AddNamedSystem("baxter_station",
                                      ActionExecutor(skills, config.baxter.poll_period))
    return (executor.GetInputPort("command"), executor.GetOutputPort("observation"),
            config.baxter.poll_period)
