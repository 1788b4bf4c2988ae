# The paper's Fig. 11: RL alone against IRL with spoken advice heard through the worst (Pro1)
# and the best (Snowflake) microphone, both at 1 m. These are also the built-in defaults, so
# `apprentice reproduce` and `apprentice reproduce --scenario scenarios/fig11.yaml` agree.
#
# The advice goes through the real speech path (issue 3): spoken by offline synthetic voices,
# captured by the set-up's emulated microphone, recognised offline (pocketsphinx, 10-best,
# phonetic post-processing). `cached` replays the recognitions of a pool of pre-rendered
# utterances shipped in models/speech_cache.json.gz (rebuild it with
# `apprentice build-speech-cache`); `live` decodes in the loop, which is slow:
#   apprentice reproduce --set hearing.speech=live --runs 2 --episodes 3 --out results/live
# scenarios/fig11_channel.yaml runs the same set-ups through a channel with Table II's accuracy.
runs: 100
episodes: 100
seed: 0
learner: {alpha: 0.3, gamma: 0.9, epsilon: 0.2}
teacher: {feedback_probability: 0.2, consistency: 0.9, inconsistency: silent}
hearing:
  mode: speech
  speech: cached
  voices: [piper:joe, flite:slt, flite:rms, flite:awb, flite:kal16]
  noise_draws: 3
  language_model: generic
  rejection_threshold: 0.0
setups:
  - {name: rl, teacher: false}
  - {name: irl_pro1_1m, teacher: true, microphone: pro1, placement: 1m}
  - {name: irl_snowflake_1m, teacher: true, microphone: snowflake, placement: 1m}
