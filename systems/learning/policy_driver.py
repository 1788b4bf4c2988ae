"""PolicyDriver: a fixed policy in the learner's place (the teacher's, or a saved Q-table's).

``apprentice simulate --policy optimal|qtable`` runs episodes of a policy that does not learn:
the teacher's optimal policy (a shortest-path action, ties broken at random) or the greedy
policy of a Q-table saved by ``apprentice reproduce``, restricted to the actions the
affordance predictor allows. It speaks the learner's protocol: a fresh observation (a larger
``step``) gets one command, a terminal one (or an episode at ``max_actions``) a ``RESET``.

The core, ``PolicyEpisodes``, is plain Python; the LeafSystem wraps it.
"""

import dataclasses

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import LeafSystem

from apprentice.systems.task.messages import RESET, ActionCommand, AffordanceMask, Observation
from apprentice.systems.task.task_model import NUM_ACTIONS, OPTIMAL_ACTIONS, START


def optimal_policy(rng: np.random.Generator) -> np.ndarray:
    """Action values that make the greedy choice a shortest-path action, ties at random.

    Every optimal action of a state gets a random value in [1, 2), everything else 0.
    """
    return np.where(OPTIMAL_ACTIONS, 1.0 + rng.random(OPTIMAL_ACTIONS.shape), 0.0)


@dataclasses.dataclass
class PolicyEpisodes:
    """A greedy policy over ``values`` (46 x 8) and the record of its episodes."""

    values: np.ndarray
    episodes: int
    max_actions: int
    last_step: int = -1
    in_episode: bool = False
    actions: int = 0
    sequence: int = 0
    command: int = -1
    episode_actions: list = dataclasses.field(default_factory=list)
    episode_rewards: list = dataclasses.field(default_factory=list)

    @property
    def done(self) -> bool:
        return len(self.episode_actions) >= self.episodes

    def decide(self, observation: Observation, afforded: np.ndarray) -> None:
        """Act on a fresh observation (one run); updates the command."""
        step = int(observation.step[0])
        if step <= self.last_step or self.done:
            return
        self.last_step = step
        terminal = bool(observation.terminated[0])
        if self.in_episode and (terminal or self.actions >= self.max_actions):
            self.episode_actions.append(self.actions)
            self.episode_rewards.append(float(observation.reward[0]) if terminal else 0.0)
            self.in_episode, self.actions, self.command = False, 0, RESET
        else:
            values = np.where(afforded, self.values[int(observation.state[0])], -np.inf)
            self.command = int(np.argmax(values))
            self.in_episode = True
            self.actions += 1
        self.sequence += 1


class PolicyDriver(LeafSystem):
    """Inputs ``observation`` and ``affordances``; output ``command`` (one run)."""

    def __init__(
        self, values: np.ndarray, episodes: int, max_actions: int, period: float, offset: float
    ):
        super().__init__()
        initial = PolicyEpisodes(
            values=np.asarray(values, dtype=float), episodes=episodes, max_actions=max_actions
        )
        self._state = self.DeclareAbstractState(Value(initial))
        self._observation = self.DeclareAbstractInputPort(
            "observation", Value(Observation.initial(1, START))
        )
        self._affordances = self.DeclareAbstractInputPort(
            "affordances",
            Value(
                AffordanceMask(
                    afforded=np.ones((1, NUM_ACTIONS), bool),
                    predicted_next=np.full((1, NUM_ACTIONS), -1),
                )
            ),
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, offset, self._decide)
        self.DeclareAbstractOutputPort(
            "command",
            lambda: Value(ActionCommand.initial(1)),
            self._calc_command,
            prerequisites_of_calc={self.xa_ticket()},
        )

    def episodes(self, context) -> PolicyEpisodes:
        return context.get_abstract_state(self._state).get_value()

    def _decide(self, context, state) -> None:
        episodes = dataclasses.replace(self.episodes(context))
        episodes.episode_actions = list(episodes.episode_actions)
        episodes.episode_rewards = list(episodes.episode_rewards)
        episodes.decide(
            self._observation.Eval(context), self._affordances.Eval(context).afforded[0]
        )
        state.get_mutable_abstract_state(self._state).set_value(episodes)

    def _calc_command(self, context, output) -> None:
        episodes = self.episodes(context)
        output.set_value(
            ActionCommand(
                action=np.array([episodes.command]), sequence=np.array([episodes.sequence])
            )
        )
