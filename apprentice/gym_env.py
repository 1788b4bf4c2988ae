"""The cleaning task as a Gymnasium environment, ``apprentice/CleanTable-v0``.

For users who want to try their own agents on the paper's task with Gymnasium's tooling. It
steps ``task_model`` directly (the symbolic robot, no Drake):

- observation: the state code, ``Discrete(46)`` (``task_model.STATES[code]`` describes it);
- action: ``Discrete(8)`` in SPEC order (get sponge, get cup, drop sponge, drop cup, go home,
  go left, go right, clean);
- ``info["action_mask"]``: int8 of shape (8,), 1 where the action is afforded in the observed
  state, at reset and after every step (pass it to a masked policy);
- reward 1 on reaching FINAL, else 0; ``terminated`` on FINAL;
- an action that is not afforded leaves the state unchanged, gives reward 0 and sets
  ``info["afforded"] = False``;
- ``truncated`` once ``max_episode_steps`` actions have been taken without reaching FINAL.
  Truncation is not termination: a learner must still bootstrap from the last state.

Importing this module registers the id, so both ``gymnasium.make("apprentice/CleanTable-v0")``
(after ``import apprentice.gym_env``) and
``gymnasium.make("apprentice.gym_env:apprentice/CleanTable-v0")`` work. The environment is
deterministic; ``reset(seed=...)`` seeds ``self.np_random`` as Gymnasium requires. (Passing
``max_episode_steps`` to ``gymnasium.make`` adds Gymnasium's own TimeLimit wrapper, which
truncates the same way.)
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from apprentice.systems.task import task_model

ENV_ID = "apprentice/CleanTable-v0"
DEFAULT_MAX_EPISODE_STEPS = 1000


class CleanTableEnv(gymnasium.Env):
    """The table-cleaning task of Cruz et al. (2015), SPEC 1; see the module docstring."""

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(self, max_episode_steps: int = DEFAULT_MAX_EPISODE_STEPS,
                 render_mode: str | None = None):
        if int(max_episode_steps) < 1:
            raise ValueError(f"max_episode_steps={max_episode_steps} must be at least 1")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} is not supported; use 'ansi' or None")
        self.max_episode_steps = int(max_episode_steps)
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(task_model.NUM_STATES)
        self.action_space = spaces.Discrete(task_model.NUM_ACTIONS)
        self._state = task_model.START
        self._steps = 0
        self._over = True

    def _mask(self) -> np.ndarray:
        return task_model.AFFORDED[self._state].astype(np.int8)

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        self._state = task_model.START
        self._steps = 0
        self._over = False
        return self._state, {"action_mask": self._mask(), "steps": 0}

    def step(self, action) -> tuple[int, float, bool, bool, dict[str, Any]]:
        if self._over:
            raise RuntimeError("the episode is over (terminated or truncated); call reset()")
        if not self.action_space.contains(action):
            raise ValueError(f"action {action!r} is not an action code "
                             f"0..{task_model.NUM_ACTIONS - 1}")
        nxt = int(task_model.TRANSITIONS[self._state, int(action)])
        afforded = nxt != task_model.NOT_AFFORDED
        if afforded:
            self._state = nxt
        self._steps += 1
        terminated = self._state == task_model.FINAL
        truncated = not terminated and self._steps >= self.max_episode_steps
        self._over = terminated or truncated
        reward = float(task_model.reward(self._state)) if afforded else 0.0
        info = {"action_mask": self._mask(), "steps": self._steps, "afforded": afforded}
        return self._state, reward, terminated, truncated, info

    def render(self) -> str | None:
        if self.render_mode == "ansi":
            return task_model.STATES[self._state].describe() + "\n"
        return None


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="apprentice.gym_env:CleanTableEnv")
