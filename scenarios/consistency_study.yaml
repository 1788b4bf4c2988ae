# How the teacher's feedback probability L and consistency C shape learning, the kind of study
# of the authors' 2016 follow-up: an inconsistent teacher advises a wrong action
# (teacher.inconsistency: wrong_advice), and the advice is heard exactly (the Snowflake in its
# normal position has a sentence error rate of 0 in Table II), so only L and C vary.
# The 5 x 4 grid of issue 5, 20 runs x 100 episodes per point:
#
#   apprentice sweep --scenario scenarios/consistency_study.yaml \
#       --grid L=0,0.1,0.2,0.5,1 --grid C=0.5,0.7,0.9,1 --out results/consistency_study
#
# add --backend ray (and --address for a cluster) to run it on Ray; same numbers.
runs: 20
episodes: 100
seed: 0
runs_per_task: 20
learner: {alpha: 0.3, gamma: 0.9, epsilon: 0.2}
teacher: {feedback_probability: 0.2, consistency: 0.9, inconsistency: wrong_advice}
hearing: {mode: channel}
setups:
  - {name: irl_snowflake_normal, teacher: true, microphone: snowflake, placement: normal}
