"""``apprentice/CleanTable-v0`` with ``robot="baxter"``: the simulated Baxter station carries out
the agent's actions one at a time, and the teacher advises on what its estimator reads."""

import gymnasium
import numpy as np

from apprentice import gym_env
from apprentice.systems.learning.advise import AdviseParameters, advise
from apprentice.systems.task import counter_rng, task_model
from apprentice.systems.task.messages import Observation


def test_the_baxter_station_carries_out_the_actions_and_the_teacher_advises_on_its_states():
    env = gymnasium.make(gym_env.ENV_ID, robot="baxter", teacher={"L": 1.0, "C": 1.0})
    keys = counter_rng.run_keys(0, gym_env.KEY_LABEL, [0])
    state, info = env.reset(seed=0)
    assert state == task_model.START
    seen = [(state, info)]
    plan = ["get sponge", "drop cup", "go right"]  # "drop cup" is not afforded holding the sponge
    for name in plan:
        previous = state
        action = task_model.action_code(name)
        state, reward, terminated, truncated, info = env.step(action)
        assert info["afforded"] == task_model.AFFORDED[previous, action]
        expected = task_model.TRANSITIONS[previous, action] if info["afforded"] else previous
        assert state == expected and reward == 0.0 and not terminated
        seen.append((state, info))
    steps = [info["step"] for _, info in seen]
    assert steps == list(range(steps[0], steps[0] + len(plan) + 1))
    for state, info in seen:  # the advise core on the station's observations, keyed the same
        observation = Observation(
            state=np.array([state]),
            reward=np.zeros(1),
            terminated=np.zeros(1, bool),
            succeeded=np.ones(1, bool),
            step=np.array([info["step"]]),
        )
        advice = advise(AdviseParameters(1.0, 1.0), keys, observation)
        assert info["heard"] == info["advice"] == advice.action[0] >= 0
    state, info = env.reset()  # RESET: the scene is put back, the run goes on
    assert state == task_model.START and info["step"] == steps[-1] + 1
