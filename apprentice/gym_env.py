"""The cleaning task as a Gymnasium environment, ``apprentice/CleanTable-v0``.

For users who want to try their own agents on the paper's task with Gymnasium's tooling
(Stable-Baselines3, sb3-contrib's MaskablePPO, Gymnasium's vector envs). It steps ``task_model``
directly (the symbolic robot, no Drake):

- observation: the state code, ``Discrete(46)`` (``task_model.STATES[code]`` describes it);
- action: ``Discrete(8)`` in SPEC order (get sponge, get cup, drop sponge, drop cup, go home,
  go left, go right, clean);
- reward 1 on reaching FINAL, else 0; ``terminated`` on FINAL;
- an action that is not afforded leaves the state unchanged, gives reward 0 and sets
  ``info["afforded"] = False``.

**Episode limit.** The limit is in the registered spec, ``max_episode_steps=1000``
(``DEFAULT_MAX_EPISODE_STEPS``; a uniform random walk over afforded actions reaches FINAL in 223
actions on average, and 0.1 % of 2000 seeded walks took over 1000), so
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

**Registration.** Importing this module registers the id with the entry point string
``"apprentice.gym_env:CleanTableEnv"``, as Gymnasium's docs describe for a package. So either
``import apprentice.gym_env`` (or ``gymnasium.register_envs(apprentice.gym_env)``, which keeps
linters from calling the import unused) and then ``gymnasium.make("apprentice/CleanTable-v0")``,
or, with no import, Gymnasium's module-prefix form
``gymnasium.make("apprentice.gym_env:apprentice/CleanTable-v0")``, which imports the module
first. (``import apprentice`` alone does not register it: the package root is shared by every
layer, which should not have to import Gymnasium.) The environment is deterministic;
``reset(seed=...)`` seeds ``self.np_random`` as Gymnasium requires.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from apprentice.systems.errors import ApprenticeError
from apprentice.systems.task import task_model

ENV_ID = "apprentice/CleanTable-v0"
ENTRY_POINT = "apprentice.gym_env:CleanTableEnv"
DEFAULT_MAX_EPISODE_STEPS = 1000


class CleanTableError(ApprenticeError, ValueError):
    """A bad argument or call to the environment (render mode, action, step after FINAL)."""


class CleanTableEnv(gymnasium.Env):
    """The table-cleaning task of Cruz et al. (2015), SPEC 1; see the module docstring."""

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(self, render_mode: str | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise CleanTableError(
                f"render_mode={render_mode!r} is not supported; use 'ansi' or None (Stable-"
                f"Baselines3's make_vec_env asks for 'rgb_array' unless given "
                f"env_kwargs={{'render_mode': None}})"
            )
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(task_model.NUM_STATES)
        self.action_space = spaces.Discrete(task_model.NUM_ACTIONS)
        self._state = task_model.START
        self._needs_reset = True

    def action_masks(self) -> np.ndarray:
        """Which actions the policy may choose now (bool, shape (8,)); all of them at FINAL."""
        if self._state == task_model.FINAL:
            return np.ones(task_model.NUM_ACTIONS, dtype=bool)
        return task_model.AFFORDED[self._state].copy()

    def _info(self, **extra: Any) -> dict[str, Any]:
        return {"action_mask": self.action_masks().astype(np.int8), **extra}

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        self._state = task_model.START
        self._needs_reset = False
        return self._state, self._info()

    def step(self, action) -> tuple[int, float, bool, bool, dict[str, Any]]:
        if self._needs_reset:
            raise CleanTableError(
                "step() after the episode reached FINAL (or before the first reset); call reset()"
            )
        if not self.action_space.contains(action):
            raise CleanTableError(
                f"action {action!r} is not an action code 0..{task_model.NUM_ACTIONS - 1}"
            )
        nxt = int(task_model.TRANSITIONS[self._state, int(action)])
        afforded = nxt != task_model.NOT_AFFORDED
        if afforded:
            self._state = nxt
        terminated = self._state == task_model.FINAL
        self._needs_reset = terminated
        reward = float(task_model.reward(self._state)) if afforded else 0.0
        return self._state, reward, terminated, False, self._info(afforded=afforded)

    def render(self) -> str | None:
        if self.render_mode == "ansi":
            return task_model.STATES[self._state].describe() + "\n"
        return None


if ENV_ID not in gymnasium.registry:
    gymnasium.register(
        id=ENV_ID, entry_point=ENTRY_POINT, max_episode_steps=DEFAULT_MAX_EPISODE_STEPS
    )
