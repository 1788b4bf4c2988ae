# The paper's Fig. 11: RL alone against IRL with spoken advice heard through the worst (Pro1)
# and the best (Snowflake) microphone, both at 1 m. These are also the built-in defaults;
# copy this file to change a set-up, then run `apprentice reproduce --scenario FILE`.
runs: 100
episodes: 100
seed: 0
learner: {alpha: 0.3, gamma: 0.9, epsilon: 0.2}
teacher: {feedback_probability: 0.2, consistency: 0.9, inconsistency: silent}
setups:
  - {name: rl, teacher: false}
  - {name: irl_pro1_1m, teacher: true, microphone: pro1, placement: 1m}
  - {name: irl_snowflake_1m, teacher: true, microphone: snowflake, placement: 1m}
