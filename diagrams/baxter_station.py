"""The Baxter station: one Diagram with the physics, the skills and the arm's controllers.

``MakeBaxterStation`` builds a ``BaxterStation`` (a Diagram, named "baxter_station"): the plant
with its PD control and gravity compensation (``baxter_plant.py``), the ``SkillExecutor``, the
``DifferentialIK`` and the switch between them, the ``SuctionCup``, the ``DirtWiper``, the
``TaskStateEstimator`` and, given a Meshcat, a ``MeshcatVisualizer``; with the robot interface
of ``SymbolicTable``: input ``command``, outputs ``observation`` and ``busy``. It goes into the
learning Diagram whole (``AddBaxterRobot``), so one Simulator advances the learner and the
physics on one clock.

Two things no system can do inside it: ``RESET`` (the scene is teleported) and switching the
suction cup's weld constraints (a parameter of the plant's Context). For either, a system ends
its event with a termination status, ``AdvanceTo`` returns, and whoever owns the Simulator calls
``handle_termination`` on the Context and goes on (``BaxterDriver``, and ``AdvanceUntilDone``
for ``SimulateUntilDone`` and ``SimulatePolicy``, which also calls it once before the first
step so that a new Context's welds are put in order). The wiring drawn port by port:
docs/baxter_station.md (*The one Diagram*).
"""

import numpy as np
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, PortSwitch

from apprentice.diagrams.baxter_plant import AddBaxterPlant, grasp_pose_in_body
from apprentice.diagrams.baxter_recording import AddBaxterVisualizer, Recording
from apprentice.diagrams.config import ConfigError
from apprentice.models.drake_models import GRASP_HEIGHTS
from apprentice.systems.baxter.arm_planner import ARM_DOF, ArmPlanner, PlanningError
from apprentice.systems.baxter.baxter_face import AddBaxterFace
from apprentice.systems.baxter.differential_ik import DifferentialIK
from apprentice.systems.baxter.dirt_wiper import DirtWiper
from apprentice.systems.baxter.skill_executor import SkillExecutor
from apprentice.systems.baxter.skills import SkillPlanner
from apprentice.systems.baxter.suction_cup import SuctionCup
from apprentice.systems.baxter.task_state_estimator import TaskStateEstimator

ACTION_TIME = 30.0
"""Simulated seconds no action exceeds (a ``clean`` takes about 6 s, a ``go`` 1-2 s)."""


class BaxterStation(Diagram):
    """The station Diagram and handles to its systems (see the module's docstring)."""

    def __init__(
        self, config, planner: ArmPlanner, key: int, meshcat=None, log_period: float | None = None
    ):
        """``log_period``: given, the arm's desired state (the switch's output) and the
        plant's state are logged at that period into ``command_log`` and ``state_log``, the
        suction switch and what the cup holds at their systems' periods into ``suction_log``
        and ``held_log`` (the speed benchmark replays the desired state and the holds on the
        bare plant and checks the objects' positions against the plant's state)."""
        super().__init__()
        self.config = config
        self.planner = planner
        start_arm = planner.hover_q("home", config.home)
        builder = DiagramBuilder()
        physics = AddBaxterPlant(builder, config)
        plant = physics.plant
        self.physics = physics
        self.plant = plant
        self._start_state = physics.set_start_as_default(config, start_arm)
        state_port = plant.get_state_output_port()
        switch = builder.AddNamedSystem("arm_switch", PortSwitch(4 * ARM_DOF))
        joint_port = switch.DeclareInputPort("joint_trajectory").get_index()
        pose_port = switch.DeclareInputPort("differential_ik").get_index()
        builder.Connect(
            switch.get_output_port(), plant.get_desired_state_input_port(physics.baxter)
        )

        diff_ik = builder.AddNamedSystem(
            "differential_ik",
            DifferentialIK(
                physics.control_plant,
                pose_port,
                planner.velocity_limits,
                start_arm,
                config.diff_ik_period,
            ),
        )
        builder.Connect(
            plant.get_state_output_port(physics.baxter), diff_ik.GetInputPort("robot_state")
        )
        builder.Connect(diff_ik.GetOutputPort("desired_state"), switch.get_input_port(pose_port))

        suction = AddSuctionCup(builder, physics, config)

        wiper = builder.AddNamedSystem(
            "dirt_wiper", DirtWiper(config, plant, physics.bodies["sponge"], physics.table, meshcat)
        )
        builder.Connect(state_port, wiper.GetInputPort("plant_state"))
        builder.Connect(
            plant.get_contact_results_output_port(), wiper.GetInputPort("contact_results")
        )
        estimator = builder.AddNamedSystem(
            "task_state_estimator",
            TaskStateEstimator(
                config,
                plant,
                physics.tip,
                physics.bodies["sponge"],
                physics.bodies["cup"],
                GRASP_HEIGHTS,
            ),
        )
        builder.Connect(state_port, estimator.GetInputPort("plant_state"))
        builder.Connect(
            wiper.GetOutputPort("wiped_fraction"), estimator.GetInputPort("wiped_fraction")
        )

        executor = builder.AddNamedSystem(
            "skill_executor",
            SkillExecutor(
                SkillPlanner(config, planner, GRASP_HEIGHTS),
                plant,
                physics.tip,
                {name: physics.bodies[name] for name in suction.names},
                physics.baxter,
                start_arm,
                key,
                joint_port,
                pose_port,
                config.executor_period,
            ),
        )
        for source, sink in (
            (state_port, "plant_state"),
            (estimator.GetOutputPort("task_state"), "task_state"),
            (estimator.GetOutputPort("scene"), "scene"),
            (suction.GetOutputPort("held"), "held"),
            (wiper.GetOutputPort("press_force"), "press_force"),
        ):
            builder.Connect(source, executor.GetInputPort(sink))
        builder.Connect(executor.GetOutputPort("desired_state"), switch.get_input_port(joint_port))
        builder.Connect(executor.GetOutputPort("tip_command"), diff_ik.GetInputPort("tip_command"))
        builder.Connect(executor.GetOutputPort("arm_mode"), switch.get_port_selector_input_port())
        builder.Connect(executor.GetOutputPort("arm_mode"), diff_ik.GetInputPort("arm_mode"))
        builder.Connect(executor.GetOutputPort("suction_on"), suction.GetInputPort("suction_on"))
        builder.ExportInput(executor.GetInputPort("command"), "command")
        builder.ExportOutput(executor.GetOutputPort("observation"), "observation")
        builder.ExportOutput(executor.GetOutputPort("busy"), "busy")
        self.command_log = self.suction_log = self.held_log = self.state_log = None
        if log_period is not None:
            self.command_log = LogVectorOutput(switch.get_output_port(), builder, log_period)
            self.state_log = LogVectorOutput(state_port, builder, log_period)
            # Each changes only at its system's events: logged at their period, it is exact.
            self.suction_log = LogVectorOutput(
                executor.GetOutputPort("suction_on"), builder, config.executor_period
            )
            self.held_log = LogVectorOutput(
                suction.GetOutputPort("held"), builder, config.suction_period
            )
        visualizer = None
        if meshcat is not None:
            visualizer = AddBaxterVisualizer(builder, physics.scene_graph, meshcat, config)
            AddBaxterFace(
                builder, plant, physics.tip, state_port, executor.GetOutputPort("activity"), meshcat
            )
        builder.BuildInto(self)
        self.executor, self.diff_ik, self.suction = executor, diff_ik, suction
        self.wiper, self.estimator = wiper, estimator
        self.recording = Recording(visualizer, meshcat, wiper)
        self.start_arm = start_arm

    # --- reading the scene (``context``: the root context, or this Diagram's) ----------------
    def _sub(self, system, context):
        return system.GetMyContextFromRoot(context)

    def plant_context(self, context):
        return self._sub(self.plant, context)

    def task_state(self, context):
        """The estimator's reading of the scene (a ``TaskState``)."""
        return self.estimator.GetOutputPort("task_state").Eval(self._sub(self.estimator, context))

    def wiped(self, context) -> dict:
        """Which dirt cells are wiped, ``{"left": bools, "right": bools}``."""
        return self.wiper.wiped(self._sub(self.wiper, context))

    def set_object_mass(self, context, name: str, mass: float) -> None:
        """Make object ``name`` weigh ``mass`` kg in ``context`` (its inertia scaled with it)."""
        body = self.physics.bodies[name]
        plant_context = self.plant_context(context)
        M = body.CalcSpatialInertiaInBodyFrame(plant_context)
        body.SetSpatialInertiaInBodyFrame(
            plant_context,
            SpatialInertia(mass, M.get_com(), M.get_unit_inertia()),
        )

    def held(self, context) -> str | None:
        """The object the suction cup holds, or None."""
        index = self.suction.grip(self._sub(self.suction, context)).held
        return self.suction.names[index] if index >= 0 else None

    def arm_q(self, context) -> np.ndarray:
        return self.plant.GetPositions(self.plant_context(context), self.physics.baxter)[:ARM_DOF]

    def tip_pose(self, context):
        return self.plant.EvalBodyPoseInWorld(self.plant_context(context), self.physics.tip)

    def object_pose(self, context, name: str):
        return self.plant.EvalBodyPoseInWorld(
            self.plant_context(context), self.physics.bodies[name]
        )

    def last_failure(self, context) -> str:
        return self.executor.last_failure(self._sub(self.executor, context))

    # --- the episode's start ---------------------------------------------------------------
    def reset(self, context) -> None:
        """The start of an episode, on a (mutable) Context: arm at home, sponge at home, cup
        on the left zone, all at rest, suction off, all dirt back. Objects, dirt and arm are
        put back directly (teleported), not carried back."""
        self.plant.SetPositionsAndVelocities(self._sub(self.plant, context), self._start_state)
        suction = self._sub(self.suction, context)
        self.suction.release(suction)
        self.suction.sync_welds(suction, self.plant_context(context))
        self.wiper.reset(self._sub(self.wiper, context))
        self.diff_ik.set_arm(self._sub(self.diff_ik, context), self.start_arm)
        self.executor.finish_reset(self._sub(self.executor, context))

    def reset_pending(self, context) -> bool:
        """Whether the executor asked for a RESET that ``handle_termination`` will carry out."""
        return self.executor.reset_pending(self._sub(self.executor, context))

    def handle_termination(self, context) -> bool:
        """After ``AdvanceTo`` returned early, or before the first step: carry out a pending
        RESET, and what the suction cup asked for (seal, check the hold, let go: it switches
        the welds), on ``context`` (the root context, mutable). Returns True (it is always
        safe to go on: a termination of another system's is that system's to report)."""
        if self.reset_pending(context):
            self.reset(context)
        self.suction.apply(self._sub(self.suction, context), self.plant_context(context))
        return True


def AddSuctionCup(builder, physics, config) -> SuctionCup:
    """The station's suction cup on ``physics`` (``AddBaxterPlant``'s), reading the plant's
    state; it holds through the plant's welds, which its ``apply`` switches (the caller's
    ``handle_termination``). Its ``suction_on`` input is left for the caller to connect."""
    plant = physics.plant
    X_OG = {name: grasp_pose_in_body(plant, body) for name, body in physics.bodies.items()}
    suction = builder.AddNamedSystem("suction_cup", SuctionCup(physics, X_OG, config))
    builder.Connect(plant.get_state_output_port(), suction.GetInputPort("plant_state"))
    return suction


def MakeBaxterStation(
    config, meshcat=None, key: int = 0, log_period: float | None = None
) -> BaxterStation:
    """The station of ``config`` (a BaxterStationConfig); ``key``: the run's counter_rng key,
    which seeds each OMPL plan with the action's step; ``log_period``: see BaxterStation.

    Raises ConfigError naming the spot whose hover pose the arm cannot reach.
    """
    planner = ArmPlanner(config)
    for spot in ("home", "left_zone", "right_zone"):
        try:
            planner.hover_q(spot, getattr(config, spot))
        except PlanningError as error:
            raise ConfigError(
                f"baxter.{spot} = {getattr(config, spot)!r} is invalid: {error}; "
                "move the spot within reach (x 0.4..0.72 m, y -0.8..0.2 m) or change "
                "baxter.hover_height"
            ) from None
    return BaxterStation(config, planner, key, meshcat, log_period)


def AddBaxterRobot(builder, config, key: int, meshcat=None) -> tuple:
    """Add the Baxter station to ``builder`` as the robot of the learning Diagram.

    ``config`` is the ExperimentConfig (its ``baxter`` section is used); ``key`` the run's
    counter_rng key. Returns the station's "command" input port, its "observation" output
    port, the period at which the learner should poll for fresh observations, the longest an
    action takes (``ACTION_TIME``) and the station's ``handle_termination`` (for the
    Simulator's owner, see the module docstring): the fields of ``RobotPorts``.
    """
    station = builder.AddNamedSystem(
        "baxter_station", MakeBaxterStation(config.baxter, meshcat, key)
    )
    return (
        station.GetInputPort("command"),
        station.GetOutputPort("observation"),
        config.baxter.poll_period,
        ACTION_TIME,
        station.handle_termination,
    )
