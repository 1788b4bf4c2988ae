"""``MakePolicyDiagram``: a robot driven by a fixed policy (the teacher's, or a saved Q-table's).

    robot (SymbolicTable | Baxter station) --observation--> affordance predictor, policy driver
    affordance predictor --affordances--> policy driver --command--> robot

The same robot interface as ``MakeCleaningDiagram``, with a ``PolicyDriver`` in the learner's
place; ``apprentice simulate --policy optimal|qtable`` and notebook 03 run it.
"""

import dataclasses
import typing

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, Diagram, DiagramBuilder

from apprentice.diagrams.cleaning_diagram import AddRobot
from apprentice.diagrams.run_until import AdvanceUntilDone, episode_time_bound
from apprentice.systems.affordance.models import load_affordance_answers
from apprentice.systems.affordance.predictor import AffordancePredictor
from apprentice.systems.learning.policy_driver import PolicyDriver


@dataclasses.dataclass
class PolicyDiagram:
    """A built Diagram and its policy driver."""

    diagram: Diagram
    driver: PolicyDriver
    time_bound: float
    """A simulated time by which the driver has surely finished (a bug if not)."""
    on_termination: typing.Callable | None = None
    """The robot's handler of an early return of ``AdvanceTo`` (``RobotPorts``)."""


def MakePolicyDiagram(config, values: np.ndarray, meshcat=None) -> PolicyDiagram:
    """One run of ``config.episodes`` episodes of the greedy policy over ``values`` (46 x 8)."""
    builder = DiagramBuilder()
    robot = AddRobot(builder, config, 1, meshcat)
    command_in, observation_out, period = robot.command, robot.observation, robot.period
    affordances = builder.AddNamedSystem(
        "affordance_predictor",
        AffordancePredictor(
            load_affordance_answers(config.affordance.model, config.affordance.weights)
        ),
    )
    driver = builder.AddNamedSystem(
        "policy",
        PolicyDriver(values, config.episodes, config.max_actions_per_episode, period, period / 2),
    )
    builder.Connect(observation_out, affordances.GetInputPort("observation"))
    builder.Connect(observation_out, driver.GetInputPort("observation"))
    builder.Connect(affordances.GetOutputPort("affordances"), driver.GetInputPort("affordances"))
    builder.Connect(driver.GetOutputPort("command"), command_in)
    diagram = builder.Build()
    diagram.set_name("policy")
    return PolicyDiagram(
        diagram=diagram,
        driver=driver,
        time_bound=episode_time_bound(
            config.episodes, config.max_actions_per_episode, robot.action_time
        ),
        on_termination=robot.on_termination,
    )


def SimulatePolicy(
    policy: PolicyDiagram,
    on_start: typing.Callable[[Diagram], None] | None = None,
    on_step: typing.Callable[[Context], None] | None = None,
) -> tuple:
    """Run until the driver has finished its episodes; return (actions, rewards), each (1, E).

    ``on_start(diagram)`` is called before the first step (e.g. to start a recording);
    ``on_step`` (if given) sees the driver's context after every step, e.g. to show progress.
    """
    simulator = Simulator(policy.diagram)
    if on_start is not None:
        on_start(policy.diagram)
    driver = policy.driver
    AdvanceUntilDone(
        simulator,
        driver,
        lambda context: driver.episodes(context).done,
        policy.time_bound,
        on_step=on_step,
        on_termination=policy.on_termination,
    )
    record = driver.episodes(driver.GetMyContextFromRoot(simulator.get_context()))
    return np.array([record.episode_actions]), np.array([record.episode_rewards])
