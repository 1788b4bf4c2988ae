# Fig. 11 with the paper's own recogniser stood in for by a channel: an instruction is heard as
# its class with the sentence accuracy S_acc = 1 - SER of the paper's Table II for the set-up's
# microphone (Pro1 at 1 m: 69.7 %, Snowflake at 1 m: 97.0 %), as another class otherwise. This
# gives the paper's I = L x C x S_acc = 12.55 % and 17.45 % exactly.
#   apprentice reproduce --scenario scenarios/fig11_channel.yaml --out results/fig11_channel
runs: 100
episodes: 100
seed: 0
learner: {alpha: 0.3, gamma: 0.9, epsilon: 0.2}
teacher: {feedback_probability: 0.2, consistency: 0.9, inconsistency: silent}
hearing: {mode: channel}
setups:
  - {name: rl, teacher: false}
  - {name: irl_pro1_1m, teacher: true, microphone: pro1, placement: 1m}
  - {name: irl_snowflake_1m, teacher: true, microphone: snowflake, placement: 1m}
