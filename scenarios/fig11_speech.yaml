# Fig. 11 through the real speech path (issue 3): the teacher's advice is spoken, captured by
# the set-up's emulated microphone and recognised offline (pocketsphinx, 10-best, phonetic
# post-processing). `cached` replays the recognitions of a pool of pre-rendered utterances
# shipped in models/speech_cache.json.gz (rebuild it with `apprentice build-speech-cache`).
#   apprentice reproduce --scenario scenarios/fig11_speech.yaml --out runs/fig11_speech
#   apprentice reproduce --scenario scenarios/fig11_speech.yaml --set hearing.speech=live \
#       --runs 2 --episodes 3 --out runs/live          # decodes in the loop: slow
hearing:
  mode: speech
  speech: cached
  voices: [piper:joe, flite:slt, flite:rms, flite:awb, flite:kal16]
  noise_draws: 3
  language_model: generic
  rejection_threshold: 0.0
