"""The cleaning task as a Gymnasium environment, ``apprentice/CleanTable-v0``, with the teacher.

For users who want to try their own agents on the paper's task with Gymnasium's tooling
(Stable-Baselines3, sb3-contrib's MaskablePPO, vector envs), with or without the teacher's
spoken advice. Observation: the state code, ``Discrete(46)`` (or a ``Dict`` with the heard
advice); action: ``Discrete(8)`` in the task model's order; reward 1 on reaching FINAL. The
advice is reported in ``info``, keyed by the run's seed and the step; the agent decides whether
to follow it. ``TEACHER_ENV_ID`` is the same env with the paper's IRL set-up as defaults.

The episode limit is ``max_episode_steps=1000`` in the registered spec: a uniform random walk
over afforded actions reaches FINAL in 221 actions on average and takes more than 1000 with
probability 0.18 %. ``info["action_mask"]`` and ``action_masks()`` give the afforded actions
(every action at FINAL). Importing this module registers both ids.

The options, the ``info`` keys, the keyed randomness, the episode limit, the masks (and why
FINAL's mask allows every action) and registration are explained in docs/gym_env.md.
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
