"""The cleaning task as a Gymnasium environment, ``apprentice/CleanTable-v0``, with the teacher.

For users who want to try their own agents on the paper's task with Gymnasium's tooling
(Stable-Baselines3, sb3-contrib's MaskablePPO, Gymnasium's vector envs), with or without the
paper's contribution, the teacher's spoken advice:

- observation: the state code, ``Discrete(46)`` (``task_model.STATES[code]`` describes it); with
  ``observe_advice=True`` a ``Dict`` of ``"state"`` and ``"heard"`` (``Discrete(9)``: 0 nothing
  heard, else the heard action + 1);
- action: ``Discrete(8)`` in the task model's order (get sponge, get cup, drop sponge, drop cup,
  go home, go left, go right, clean);
- reward 1 on reaching FINAL, else 0; ``terminated`` on FINAL;
- an action that is not afforded leaves the state unchanged, gives reward 0 and sets
  ``info["afforded"] = False``.

**Options** (``gymnasium.make(ENV_ID, teacher=..., hearing=..., robot=..., observe_advice=...)``;
their defaults are the registered ``spec.kwargs``, as Gymnasium's FrozenLake keeps its map;
the forms are in ``gym_options``): ``teacher`` None (RL alone), ``"advise"`` or a dict of L, C
and the reading of inconsistency (``silent`` | ``wrong_advice``); ``hearing`` ``"perfect"``, a
channel's sentence accuracy, or a microphone and placement for the cached speech path;
``robot`` ``"symbolic"`` (the task model) or ``"baxter"`` (the simulated Baxter station, one
action at a time, seconds each). An unknown option, a bad value or any ``reset`` option raises
``CleanTableError`` naming it. ``TEACHER_ENV_ID`` (``apprentice/CleanTableIRL-v0``) is the same
env registered with the paper's IRL set-up as its defaults: L = 0.2, C = 0.9, the ``silent``
reading, heard through the Pro1 microphone at 1 m (cached speech).

**The advice in ``info``**, at reset and after every step, about the observation just returned:
``heard`` (the instruction class the agent heard, -1 for none), ``heard_confidence``; for
analysis only, the teacher's intended ``advice`` (-1: silent), ``advice_correct`` (it was an
optimal action) and ``heard_correct`` (what was heard is the teacher's correct advice); and
``step``, the observation's step. The env does not act on the advice: the agent decides whether
to follow it (Algorithm 1 follows a heard instruction when it is afforded, but not for an
episode's first action; ``gym_teacher.FollowAdvice`` does so through the action mask).

**Keyed randomness.** The teacher and the hearing are the Diagram's cores with its keyed random
numbers (``counter_rng``): what is said and heard is a pure function of the run's key and the
observation step. ``reset(seed=s)`` starts a fresh run keyed by ``counter_rng.run_keys(s,
"gym", [0])`` (the symbolic robot at step 0, a new Baxter station; without a seed, the first
reset draws the key from ``self.np_random``); a
``reset()`` without a seed goes on with the run, as the Diagram's learner does with RESET: the
step counts on (a reset is a command), so every episode of a run hears fresh draws. The same
seed and the same actions give the same advice and the same hearing.

**Episode limit.** The limit is in the registered spec, ``max_episode_steps=1000``
(``DEFAULT_MAX_EPISODE_STEPS``; a uniform random walk over afforded actions reaches FINAL in 221
actions on average, exactly, and takes more than 1000 with probability 0.18 %), so
``gymnasium.make`` wraps the env in Gymnasium's ``TimeLimit``, tools that read
``env.spec.max_episode_steps`` see it, and ``gymnasium.make(ENV_ID, max_episode_steps=N)`` sets
any other limit (``-1``: none). The env itself has no hidden cap: ``CleanTableEnv()`` made
directly never truncates. ``truncated`` (the limit) is kept apart from ``terminated`` (FINAL):
a learner must still bootstrap from a truncated episode's last state. When FINAL falls on the
limit's last step, ``TimeLimit`` sets both flags; ``terminated`` is the one that counts (no
bootstrap), as everywhere in Gymnasium.
**Action masks.** ``info["action_mask"]`` (int8, shape (8,)) at reset and after every step, and
the method ``action_masks()`` (bool, the same values) that sb3-contrib's MaskablePPO looks up
with ``env.get_wrapper_attr("action_masks")``, which reaches through the wrappers
``gymnasium.make`` adds (TimeLimit, OrderEnforcing, PassiveEnvChecker): no ``ActionMasker`` of
the user's is needed. Gymnasium 1.x wrappers do not forward other attributes, so outside
MaskablePPO call ``env.get_wrapper_attr("action_masks")()`` or read ``info["action_mask"]``.
In every state but FINAL the mask is 1 exactly where the action is afforded
(``task_model.AFFORDED``).

**The mask at FINAL allows every action.** Nothing is afforded at FINAL
(``task_model.AFFORDED[FINAL]`` is all False), but an all-zero mask breaks masked policies: a
policy that sets masked logits to ``-inf`` gets a softmax of 0/0 = NaN (sb3-contrib itself uses
-1e8, so MaskablePPO would not; hand-written policies often do), and under Gymnasium
1.x's default ``AutoresetMode.NEXT_STEP`` a vector env returns FINAL as an observation, so the
policy is evaluated on it and its action is passed to the next ``step``, which resets that
sub-env and ignores the action. With no affordance to describe, the mask at FINAL says what the
env accepts there: any action, all eight equally. The masked distribution stays a proper
(uniform) one and carries no information. The other candidate, the reset state's mask, would
tie FINAL to START's three actions, structure a learner could fit that has no meaning. A
learner never needs a FINAL action (no bootstrap from a terminal state). The env raises
``CleanTableError`` if ``step`` is called on the env itself after FINAL without ``reset``.

**Registration.** Importing this module registers both ids with the entry point string
``"apprentice.gym_env:CleanTableEnv"``, as Gymnasium's docs describe for a package. So either
``import apprentice.gym_env`` (or ``gymnasium.register_envs(apprentice.gym_env)``, which keeps
linters from calling the import unused) and then ``gymnasium.make("apprentice/CleanTable-v0")``,
or, with no import, Gymnasium's module-prefix form
``gymnasium.make("apprentice.gym_env:apprentice/CleanTable-v0")``, which imports the module
first. (``import apprentice`` alone does not register it: the package root is shared by every
layer, which should not have to import Gymnasium.) The task is deterministic; ``reset(seed=...)``
seeds ``self.np_random`` as Gymnasium requires, and the teacher's and hearing's keyed draws.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from apprentice.gym_options import CleanTableError, EnvOptions, resolve_options
from apprentice.gym_robots import make_robot
from apprentice.gym_teacher import Interaction
from apprentice.systems.task import counter_rng, task_model
from apprentice.systems.task.messages import RESET

ENV_ID = "apprentice/CleanTable-v0"
TEACHER_ENV_ID = "apprentice/CleanTableIRL-v0"
ENTRY_POINT = "apprentice.gym_env:CleanTableEnv"
DEFAULT_MAX_EPISODE_STEPS = 1000
KEY_LABEL = "gym"
"""The label of the env's run keys (``counter_rng.run_keys(seed, KEY_LABEL, [0])``)."""
DEFAULT_OPTIONS = {
    "teacher": None,
    "hearing": "perfect",
    "robot": "symbolic",
    "observe_advice": False,
}
"""The options' defaults: ``ENV_ID``'s registered ``spec.kwargs``."""
PAPER_IRL_OPTIONS = {
    **DEFAULT_OPTIONS,
    "teacher": "advise",
    "hearing": {"microphone": "pro1", "placement": "1m"},
}
"""``TEACHER_ENV_ID``'s ``spec.kwargs``: the paper's irl_pro1_1m set-up."""

__all__ = ["CleanTableEnv", "CleanTableError", "ENV_ID", "TEACHER_ENV_ID"]


class CleanTableEnv(gymnasium.Env):
    """The table-cleaning task of Cruz et al. (2015), with the advise teacher when asked; see
    the module docstring."""

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(
        self,
        render_mode: str | None = None,
        *,
        teacher=None,
        hearing="perfect",
        robot: str = "symbolic",
        observe_advice: bool = False,
        **unknown,
    ):
        if unknown:
            name = next(iter(unknown))
            hint = ""
            if name in ("L", "C", "inconsistency", "feedback_probability", "consistency"):
                hint = f" (a teacher's: teacher={{{name!r}: {unknown[name]!r}}})"
            raise CleanTableError(
                f"option {name}={unknown[name]!r} is unknown{hint}; CleanTable takes "
                f"render_mode, {', '.join(DEFAULT_OPTIONS)}"
            )
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise CleanTableError(
                f"render_mode={render_mode!r} is not supported; use 'ansi' or None (Stable-"
                f"Baselines3's make_vec_env asks for 'rgb_array' unless given "
                f"env_kwargs={{'render_mode': None}})"
            )
        if not isinstance(observe_advice, bool):
            raise CleanTableError(f"observe_advice={observe_advice!r} must be True or False")
        self.render_mode = render_mode
        self.options: EnvOptions = resolve_options(teacher, hearing, robot)
        self._observe_advice = observe_advice
        states = spaces.Discrete(task_model.NUM_STATES)
        self.observation_space = (
            spaces.Dict({"state": states, "heard": spaces.Discrete(task_model.NUM_ACTIONS + 1)})
            if observe_advice
            else states
        )
        self.action_space = spaces.Discrete(task_model.NUM_ACTIONS)
        self._robot = make_robot(robot, self.options.config)
        self._interaction = Interaction(self.options)
        self._observation = None
        self._needs_reset = True

    @property
    def _state(self) -> int:
        return (
            int(self._observation.state[0]) if self._observation is not None else task_model.START
        )

    def action_masks(self) -> np.ndarray:
        """Which actions the policy may choose now (bool, shape (8,)); all of them at FINAL."""
        if self._state == task_model.FINAL:
            return np.ones(task_model.NUM_ACTIONS, dtype=bool)
        return task_model.AFFORDED[self._state].copy()

    def _observe(self, **extra: Any):
        """The observation and info of the robot's newest observation, with the advice."""
        advice, heard = self._interaction.listen(self._observation)
        heard_action = int(heard.action[0])
        info = {
            "action_mask": self.action_masks().astype(np.int8),
            "step": int(self._observation.step[0]),
            "heard": heard_action,
            "heard_confidence": float(heard.confidence[0]),
            "heard_correct": bool(heard.correct[0]),
            "advice": int(advice.action[0]),
            "advice_correct": bool(advice.correct[0]),
            **extra,
        }
        if self._observe_advice:
            return {"state": self._state, "heard": heard_action + 1}, info
        return self._state, info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        if options:
            name = next(iter(options))
            raise CleanTableError(
                f"reset option {name!r} is unknown: CleanTable takes no reset options; give the "
                f"teacher, hearing and robot to gymnasium.make (e.g. teacher={{'L': 0.5}})"
            )
        super().reset(seed=seed)
        if seed is not None or self._observation is None:
            run_seed = seed if seed is not None else int(self.np_random.integers(2**63))
            key = int(counter_rng.run_keys(run_seed, KEY_LABEL, [0])[0])
            self._interaction.start(key)
            self._observation = self._robot.start(key)
        else:
            self._observation = self._robot.execute(RESET)
        self._needs_reset = False
        return self._observe()

    def step(self, action):
        if self._needs_reset:
            raise CleanTableError(
                "step() after the episode reached FINAL (or before the first reset); call reset()"
            )
        if not self.action_space.contains(action):
            raise CleanTableError(
                f"action {action!r} is not an action code 0..{task_model.NUM_ACTIONS - 1}"
            )
        observation = self._observation = self._robot.execute(int(action))
        terminated = bool(observation.terminated[0])
        self._needs_reset = terminated
        reward = float(observation.reward[0])
        observed, info = self._observe(afforded=bool(observation.succeeded[0]))
        return observed, reward, terminated, False, info

    def render(self) -> str | None:
        if self.render_mode == "ansi":
            return task_model.STATES[self._state].describe() + "\n"
        return None


for _id, _kwargs in ((ENV_ID, DEFAULT_OPTIONS), (TEACHER_ENV_ID, PAPER_IRL_OPTIONS)):
    if _id not in gymnasium.registry:
        gymnasium.register(
            id=_id,
            entry_point=ENTRY_POINT,
            max_episode_steps=DEFAULT_MAX_EPISODE_STEPS,
            kwargs=dict(_kwargs),
        )
