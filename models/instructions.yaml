# The teacher's spoken instructions: action class -> sentences.
#
# 33 sentences in the 8 action classes of the cleaning task, 114 words in all, so that word and
# sentence error rates come in the same steps as the paper's Table II (multiples of 1/114 and
# 1/33). The five sentences for "get sponge" are the ones the paper names (Cruz et al. 2015);
# every other sentence is ours (a reconstruction: the paper does not list them).
#
# Loaded and validated by apprentice.systems.instructions.load_instructions: every class of the
# task must be present, no sentence may appear twice, and every word must have a pronunciation
# (CMUdict, or the offline letter-to-sound rules for words CMUdict lacks).
get sponge:
  - get the sponge
  - pick up the sponge
  - take the sponge
  - grasp the sponge
  - lift the sponge
get cup:
  - get the cup
  - pick up the cup
  - take the cup
  - grasp the cup
drop sponge:
  - drop the sponge
  - put the sponge down
  - release the sponge
  - leave the sponge at home
drop cup:
  - drop the cup
  - put the cup down
  - release the cup
  - leave the cup on the table
go home:
  - go home
  - go back home
  - return to the home position
  - move to the home position
go left:
  - go left
  - go to the left
  - move left
  - move to the left side
go right:
  - go right
  - go to the right
  - move right
  - move to the right side
clean:
  - clean the table
  - wipe the table
  - clean this side
  - scrub the dirty side
