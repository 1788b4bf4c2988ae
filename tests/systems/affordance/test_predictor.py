"""``AffordancePredictor`` in a Diagram: it answers from the network, mistakes included."""

import numpy as np
import torch
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

from apprentice.systems.affordance.common import AffordanceModel
from apprentice.systems.affordance.models import load_affordance_model
from apprentice.systems.affordance.predictor import AffordancePredictor
from apprentice.systems.task import task_model
from apprentice.systems.task.messages import Observation


class _TableModel(AffordanceModel):
    """A stand-in network answering from a given table (held as a buffer)."""

    NAME = "table"

    def predict(self, states, actions):
        return self.network.table.numpy()[states, actions]

    @classmethod
    def build_network(cls, metadata):
        network = torch.nn.Module()
        network.register_buffer("table", torch.zeros(46, 8, dtype=torch.int64))
        return network

    @classmethod
    def with_table(cls, table):
        model = cls(cls.build_network({}))
        model.network.table.copy_(torch.as_tensor(table))
        return model


def _evaluate(model, states):
    observation = Observation.initial(len(states), task_model.START)
    observation = Observation(
        state=np.asarray(states),
        reward=observation.reward,
        terminated=observation.terminated,
        succeeded=observation.succeeded,
        step=observation.step,
    )
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(observation)))
    predictor = builder.AddSystem(AffordancePredictor(model))
    builder.Connect(source.get_output_port(), predictor.GetInputPort("observation"))
    builder.ExportOutput(predictor.GetOutputPort("affordances"), "affordances")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    return diagram.GetOutputPort("affordances").Eval(context)


def test_mask_from_the_shipped_network_matches_the_task_for_a_few_states():
    states = [task_model.START, task_model.FINAL, 7, 30, task_model.START]
    mask = _evaluate(load_affordance_model("dmlp"), states)
    assert mask.afforded.shape == (5, 8) and mask.afforded.dtype == bool
    np.testing.assert_array_equal(mask.afforded, task_model.AFFORDED[states])
    np.testing.assert_array_equal(mask.predicted_next, task_model.TRANSITIONS[states])
    # From the start only "get sponge", "go left" and "go right" are afforded.
    assert list(np.flatnonzero(mask.afforded[0])) == [
        task_model.GET_SPONGE,
        task_model.GO_LEFT,
        task_model.GO_RIGHT,
    ]
    assert not mask.afforded[1].any()


def test_the_networks_mistakes_reach_the_learner():
    wrong = task_model.TRANSITIONS.copy()
    wrong[task_model.START, task_model.CLEAN] = 3  # claims "clean" works at the start
    wrong[task_model.START, task_model.GO_LEFT] = -1  # and that "go left" does not
    mask = _evaluate(_TableModel.with_table(wrong), [task_model.START])
    assert mask.afforded[0, task_model.CLEAN] and not mask.afforded[0, task_model.GO_LEFT]
    assert mask.predicted_next[0, task_model.CLEAN] == 3


def test_output_depends_on_the_observation_only():
    predictor = AffordancePredictor(load_affordance_model("onehot"))
    assert predictor.HasDirectFeedthrough(0, 0)
    assert predictor.num_input_ports() == 1 and predictor.num_output_ports() == 1
