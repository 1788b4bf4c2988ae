"""``AffordancePredictor``: the learner's situated affordances (SA in Algorithm 1) as a Drake
LeafSystem.

Wraps a trained affordance network (``models``): for each run's observed state it
outputs which of the 8 actions the network predicts afforded, and the next-state codes it
predicts. The learner asks this system, never the task model, so the network's mistakes, if it
has any, are the learner's too.

Speed: the network's answer depends only on (state, action), and there are 368 such inputs, so
the system evaluates the network once, on all of them, at construction, and each output calc
is a table look-up (numpy fancy indexing over the runs). This is exactly the network's answer,
mistakes included; it only moves the torch calls out of the loop. Given the network's
``models.AffordanceAnswers`` (its table, cached beside the weights) instead of the network, it
serves the same answers without torch.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.affordance.common import AffordanceModel
from apprentice.systems.affordance.models import AffordanceAnswers
from apprentice.systems.task.messages import AffordanceMask, Observation
from apprentice.systems.task.task_model import NOT_AFFORDED, NUM_ACTIONS, NUM_STATES, START


class AffordancePredictor(LeafSystem):
    """Input "observation" (Observation), output "affordances" (AffordanceMask, (runs, 8)).

    ``runs`` only sizes the port's model value; the output follows the observation's batch.
    """

    def __init__(self, model: AffordanceModel | AffordanceAnswers, runs: int = 1):
        super().__init__()
        table = np.asarray(model.predict_table(), dtype=np.int64)
        if table.shape != (NUM_STATES, NUM_ACTIONS):
            raise ValueError(
                f"the affordance model's table has shape {table.shape}, "
                f"expected {(NUM_STATES, NUM_ACTIONS)}"
            )
        table.setflags(write=False)
        self._predicted_next = table
        self._afforded = table != NOT_AFFORDED
        self._afforded.setflags(write=False)
        self._observation = self.DeclareAbstractInputPort(
            "observation", AbstractValue.Make(Observation.initial(runs, START))
        )
        self.DeclareAbstractOutputPort(
            "affordances",
            lambda: AbstractValue.Make(
                AffordanceMask(
                    afforded=np.zeros((runs, NUM_ACTIONS), dtype=bool),
                    predicted_next=np.full((runs, NUM_ACTIONS), NOT_AFFORDED, dtype=np.int64),
                )
            ),
            self._calc_affordances,
            prerequisites_of_calc={self.input_port_ticket(self._observation.get_index())},
        )

    @property
    def predicted_next(self) -> np.ndarray:
        """The network's (46, 8) next-state table this system answers from (read-only)."""
        return self._predicted_next

    def _calc_affordances(self, context, output) -> None:
        states = self._observation.Eval(context).state
        output.set_value(
            AffordanceMask(
                afforded=self._afforded[states], predicted_next=self._predicted_next[states]
            )
        )
