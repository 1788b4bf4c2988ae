"""The teacher and the hearing inside the Gymnasium env, and a wrapper that follows the advice.

``Interaction`` is what stands between the robot's observation and the agent in the env: the
advise teacher (``advise.advise``) and the hearing (``noisy_channel.hear_through_channel``, or
the speech path's cores as the plain reference loop chains them, ``PlainSpeechHearing``): the
same cores as the Diagram's ``Teacher``, ``RecognitionChannel`` and speech systems, with the
same keyed randomness (``counter_rng``: a pure function of the run's key and the observation
step), so an env with a given key hears what a Diagram run with that key would hear in the
same states at the same steps.

``FollowAdvice`` is Algorithm 1's use of the advice for any masked agent (sb3-contrib's
MaskablePPO, a hand-written one): where an instruction was heard and it is afforded, the action
mask allows only it, so the agent carries it out and learns from what it did.
"""

from __future__ import annotations

import functools
import typing

import gymnasium
import numpy as np

from apprentice.gym_options import EnvOptions
from apprentice.systems.learning.advise import advise
from apprentice.systems.speech.noisy_channel import hear_through_channel
from apprentice.systems.task.messages import Advice, HeardInstruction, Observation


class Interaction:
    """The teacher's advice and what the agent hears of it, per observation of one run."""

    def __init__(self, options: EnvOptions):
        self._teacher = options.teacher
        self._options = options
        self._keys = np.zeros(1, dtype=np.uint64)
        self._hear: typing.Callable[[Advice], HeardInstruction] | None = None
        self._silence = (Advice.silent(1), HeardInstruction.silent(1))  # made once: immutable

    @property
    def active(self) -> bool:
        """Whether there is a teacher at all (False: RL alone, nothing is ever said)."""
        return self._teacher is not None

    def start(self, key: int) -> None:
        """Begin a run whose randomness is keyed by ``key`` (a ``counter_rng`` run key)."""
        self._keys = np.array([key], dtype=np.uint64)
        if self.active:
            self._hear = self._hearing(self._keys)

    def _hearing(self, keys: np.ndarray) -> typing.Callable[[Advice], HeardInstruction]:
        config, setup = self._options.config, self._options.setup
        if config.hearing.mode == "speech":
            from apprentice.diagrams.speech_hearing import PlainSpeechHearing

            return PlainSpeechHearing(config, setup, keys)
        from apprentice.diagrams.cleaning_diagram import channel_accuracy

        return functools.partial(hear_through_channel, channel_accuracy(config, setup), keys)

    def listen(self, observation: Observation) -> tuple[Advice, HeardInstruction]:
        """What the teacher advises about ``observation`` and what the agent hears of it."""
        if not self.active:
            return self._silence
        advice = advise(self._teacher, self._keys, observation)
        return advice, self._hear(advice)


class FollowAdvice(gymnasium.Wrapper):
    """Narrow the action mask to the heard instruction where one was heard and is afforded.

    Wraps an env made with a teacher (``info["heard"]``); ``action_masks()`` is what
    sb3-contrib's MaskablePPO asks (``get_wrapper_attr`` finds this one first), and
    ``info["action_mask"]`` is narrowed the same way. Elsewhere the mask is the env's. The
    agent then chooses the advised action itself, so an on-policy learner's log-probabilities
    stay those of what was done.
    """

    def __init__(self, env: gymnasium.Env):
        super().__init__(env)
        self._mask = np.ones(int(env.action_space.n), dtype=bool)

    def _narrow(self, info: dict) -> dict:
        mask = np.asarray(info["action_mask"]).astype(bool)
        heard = int(info["heard"])
        if heard >= 0 and mask[heard]:
            mask = np.zeros_like(mask)
            mask[heard] = True
        self._mask = mask
        return {**info, "action_mask": mask.astype(np.int8)}

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        return observation, self._narrow(info)

    def step(self, action):
        observation, reward, terminated, truncated, info = self.env.step(action)
        return observation, reward, terminated, truncated, self._narrow(info)

    def action_masks(self) -> np.ndarray:
        """The env's mask, narrowed to the heard instruction (bool, shape (8,))."""
        return self._mask.copy()
