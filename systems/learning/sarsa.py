"""The learner's protocol over afforded actions, vectorised over independent runs.

The learner's whole memory is a ``SarsaState``: one Q-table per run plus the bookkeeping of the
current episode. ``sarsa_decide`` is the one step the learner takes whenever the robot reports a
fresh observation; the Drake ``Learner`` system and the plain reference loop both call it, so
the two give identical episodes for the same seed. What every learner does lives here; what a
learning rule decides (its choice a' and the value V(s') it bootstraps on) is the rule's, a
``learning_rules.LearningRule`` (SARSA, the paper's Algorithm 1, by default).

Per fresh observation a run starts an episode, ends one at a terminal observation (update,
record, RESET) or at ``max_actions`` (truncated: recorded with reward 0, no terminal update),
or chooses a', lets afforded heard advice replace it and updates Q(s, a). Every command gets the
run's next sequence number, so the robot carries it out exactly once. The step by step rule,
with Algorithm 1's line numbers and the default epsilon-greedy choice: docs/learning_rules.md.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from apprentice.systems.errors import ParameterError
from apprentice.systems.learning.learning_rules import LearningRule, Sarsa
from apprentice.systems.learning.spare_buffer import own_array
from apprentice.systems.task.messages import RESET, AffordanceMask, HeardInstruction, Observation
from apprentice.systems.task.task_model import NUM_ACTIONS, NUM_STATES


@dataclasses.dataclass(frozen=True)
class SarsaParameters:
    """Learning rate, discount, exploration rate, and the episode budget of each run."""

    alpha: float = 0.3
    gamma: float = 0.9
    epsilon: float = 0.2
    episodes: int = 100
    max_actions: int = 100_000

    def __post_init__(self):
        for name, ok, requirement in (
            ("alpha", 0.0 < self.alpha <= 1.0, "in (0, 1]"),
            ("gamma", 0.0 <= self.gamma <= 1.0, "in [0, 1]"),
            ("epsilon", 0.0 <= self.epsilon <= 1.0, "a probability in [0, 1]"),
            ("episodes", _is_count(self.episodes), "a whole number, at least 1"),
            ("max_actions", _is_count(self.max_actions), "a whole number, at least 1"),
        ):
            if not ok:
                raise ParameterError(
                    f"SarsaParameters.{name} = {getattr(self, name)!r} is invalid: it must be "
                    f"{requirement} (learner.{name} in a config; episodes and "
                    f"max_actions_per_episode at its top level)"
                )


def _is_count(value) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= 1


@dataclasses.dataclass
class SarsaState:
    """Everything the learner remembers, one row per run (arrays are updated in place)."""

    keys: np.ndarray  # (R,) uint64 counter_rng keys of the runs
    q: np.ndarray  # (R, 46, 8) action values
    state: np.ndarray  # (R,) s_t
    action: np.ndarray  # (R,) a_t
    in_episode: np.ndarray  # (R,) bool: a_t has been chosen in this episode
    last_step: np.ndarray  # (R,) the newest observation step acted upon
    episode: np.ndarray  # (R,) episodes finished
    actions_in_episode: np.ndarray  # (R,) actions commanded in the current episode
    episode_actions: np.ndarray  # (R, E) actions per finished episode
    episode_rewards: np.ndarray  # (R, E) reward collected per finished episode
    advice_heard: np.ndarray  # (R,) decisions at which an instruction was heard
    advice_followed: np.ndarray  # (R,) ... and it was afforded, so it replaced a'
    advice_correct: np.ndarray  # (R,) ... and it was the teacher's correct advice
    hearing_failures: np.ndarray  # (R,) decisions where something was said, nothing heard
    decisions: np.ndarray  # (R,) decisions a_{t+1} taken inside episodes
    command_action: np.ndarray  # (R,) the last command sent to the robot
    command_sequence: np.ndarray  # (R,) how many commands were sent

    @staticmethod
    def initial(keys: np.ndarray, episodes: int) -> SarsaState:
        runs = len(keys)
        rows = {name: np.zeros(runs, dtype=np.int64) for name in _COUNTER_FIELDS}
        rows["last_step"][:] = -1
        rows["command_action"][:] = -1
        return SarsaState(
            keys=np.asarray(keys, dtype=np.uint64).copy(),
            q=np.zeros((runs, NUM_STATES, NUM_ACTIONS)),
            in_episode=np.zeros(runs, dtype=bool),
            episode_actions=np.zeros((runs, episodes), dtype=np.int64),
            episode_rewards=np.zeros((runs, episodes)),
            **rows,
        )

    @property
    def done(self) -> np.ndarray:
        """(R,) bool: the run has finished all its episodes."""
        return self.episode >= self.episode_actions.shape[1]

    def all_done(self) -> bool:
        """Every run has finished all its episodes (one reduction, not ``done.all()``'s two)."""
        return bool(np.minimum.reduce(self.episode) >= self.episode_actions.shape[1])

    def __post_init__(self):
        self._shared = False
        self._spares = {}
        # The (R,) counters become rows of one block, so that owning them after a copy is one
        # array copy, not twelve (see ``make_writable``).
        self._counters = np.stack(
            [np.asarray(getattr(self, name), dtype=np.int64) for name in _COUNTER_FIELDS]
        )
        for name, row in zip(_COUNTER_FIELDS, self._counters):
            setattr(self, name, row)

    def __deepcopy__(self, memo) -> SarsaState:
        # Drake copies abstract state twice per unrestricted update (the context's into its
        # scratch state, and the updated scratch back). A copy shares the arrays and both
        # objects are marked shared; the first write to either (``make_writable``) copies
        # them, so an update copies the arrays once, and no state ever sees another's writes.
        twin = object.__new__(SarsaState)
        twin.__dict__.update(self.__dict__)
        twin._spares = dict(self._spares)
        twin._shared = self._shared = True
        return twin

    def make_writable(self) -> None:
        """Own the arrays before writing to them in place (see ``__deepcopy__``). The keys are
        never written, so they stay shared. The arrays written at a few entries per update
        (Q-values, episode records) are made from the previous version's buffer where nothing
        observes it any more (``spare_buffer``), the others are copied."""
        if not self._shared:
            return
        self._counters = self._counters.copy()
        for name, row in zip(_COUNTER_FIELDS, self._counters):
            setattr(self, name, row)
        self.in_episode = self.in_episode.copy()
        spares = {}
        for name in _SPARSELY_WRITTEN:
            array, spares[name] = own_array(getattr(self, name), self._spares.get(name))
            setattr(self, name, array)
        self._spares = spares
        self._shared = False

    def put(self, name: str, flat_index: np.ndarray, values: np.ndarray) -> None:
        """``np.put`` into one of the sparsely written arrays (after ``make_writable``), noted
        for the spare buffer; neither argument may be changed afterwards."""
        np.put(getattr(self, name), flat_index, values)
        spare = self._spares.get(name)
        if spare is not None:
            spare.record(flat_index, values)


_COUNTER_FIELDS = (
    "state",
    "action",
    "last_step",
    "episode",
    "actions_in_episode",
    "advice_heard",
    "advice_followed",
    "advice_correct",
    "hearing_failures",
    "decisions",
    "command_action",
    "command_sequence",
)
_SPARSELY_WRITTEN = ("q", "episode_actions", "episode_rewards")
"""The fields an update writes at a few entries (``SarsaState.put``), not whole rows."""


def fresh_runs(learner: SarsaState, observation: Observation) -> np.ndarray:
    """Indices of the runs with an observation newer than the last one acted upon."""
    return ((observation.step > learner.last_step) & ~learner.done).nonzero()[0]


def sarsa_decide(
    learner: SarsaState,
    params: SarsaParameters,
    observation: Observation,
    affordances: AffordanceMask,
    heard: HeardInstruction,
    rule: LearningRule | None = None,
) -> np.ndarray:
    """Act on every fresh observation (see the module docstring) with ``rule`` (default
    SARSA); updates ``learner`` in place. Returns the indices of the runs sent a new command.
    """
    runs = fresh_runs(learner, observation)
    if runs.size == 0:
        return runs
    return decide_fresh(learner, params, runs, observation, affordances, heard, rule)


_SARSA = Sarsa()


def decide_fresh(
    learner: SarsaState,
    params: SarsaParameters,
    runs: np.ndarray,
    observation: Observation,
    affordances: AffordanceMask,
    heard: HeardInstruction,
    rule: LearningRule | None = None,
) -> np.ndarray:
    """``sarsa_decide`` for the given fresh runs (``fresh_runs``, not empty); returns them."""
    rule = _SARSA if rule is None else rule
    learner.make_writable()
    # Per-run fields are read and written through ``pick``: the fresh runs' indices, or, when
    # every run is fresh (all but the last periods of a batch), a slice, which is a view
    # rather than a gather. The Q-table is always indexed by ``runs``.
    pick = runs if runs.size < len(learner.keys) else slice(None)
    steps = observation.step[pick]
    learner.last_step[pick] = steps
    new_state = observation.state[pick]
    afforded = affordances.afforded[pick]
    keys = learner.keys[pick]
    # A run not in an episode starts one; a run in one ends it (terminal or truncated) or
    # continues it.
    in_episode = learner.in_episode[pick]
    terminal = in_episode & observation.terminated[pick]
    truncated = in_episode & ~terminal & (learner.actions_in_episode[pick] >= params.max_actions)
    ending = terminal | truncated
    continuing = in_episode & ~ending

    q_next = learner.q[runs, new_state]
    choice = rule.choose(q_next, afforded, keys, steps, params)
    choice = _follow_heard_advice(learner, pick, continuing, choice, afforded, heard, observation)

    old_state, old_action = learner.state[pick], learner.action[pick]
    reward = observation.reward[pick]
    q_index = np.ravel_multi_index((runs, old_state, old_action), learner.q.shape)
    q_old = learner.q.reshape(-1)[q_index]
    bootstrap = np.where(continuing, rule.next_value(q_next, afforded, choice, params), 0.0)
    # One scatter for every fresh run: the runs that do not update (episode starts and
    # truncations) write their old value back, which is cheaper than selecting the others.
    q_new = q_old + params.alpha * (reward + params.gamma * bootstrap - q_old)
    learner.put("q", q_index, np.where(continuing | terminal, q_new, q_old))

    if np.count_nonzero(ending):  # (a direct C call: ndarray.any() wraps it in Python)
        _record_episodes(learner, runs[ending], np.where(terminal, reward, 0.0)[ending])

    acting = ~ending  # starting or continuing
    learner.state[pick] = np.where(acting, new_state, old_state)
    learner.action[pick] = np.where(acting, choice, old_action)
    learner.in_episode[pick] = acting
    learner.actions_in_episode[pick] += acting
    learner.decisions[pick] += continuing
    learner.command_action[pick] = np.where(acting, choice, RESET)
    learner.command_sequence[pick] += 1
    return runs


def _follow_heard_advice(
    learner: SarsaState,
    pick: np.ndarray | slice,
    continuing: np.ndarray,
    choice: np.ndarray,
    afforded: np.ndarray,
    heard: HeardInstruction,
    observation: Observation,
) -> np.ndarray:
    """Algorithm 1 lines 19-24: an instruction heard about this observation, if afforded,
    replaces the learner's own choice. Counts what was heard, followed and correct (the
    ``correct`` flag is ground truth for measuring the feedback rate I, never decided on)."""
    about_this = continuing & (heard.step[pick] == observation.step[pick])
    action = heard.action[pick]
    was_heard = about_this & (action >= 0)
    followed = was_heard & afforded[np.arange(len(action)), np.maximum(action, 0)]
    learner.advice_heard[pick] += was_heard
    learner.advice_followed[pick] += followed
    learner.hearing_failures[pick] += about_this & (heard.failure[pick] != 0)
    learner.advice_correct[pick] += followed & heard.correct[pick]
    return np.where(followed, action, choice)


def _record_episodes(learner: SarsaState, runs: np.ndarray, rewards: np.ndarray) -> None:
    index = runs * learner.episode_actions.shape[1] + learner.episode[runs]
    learner.put("episode_actions", index, learner.actions_in_episode[runs])
    learner.put("episode_rewards", index, rewards)
    learner.episode[runs] += 1
    learner.actions_in_episode[runs] = 0
