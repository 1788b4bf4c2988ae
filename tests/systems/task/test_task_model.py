"""The task model against every oracle of SPEC 1."""

import numpy as np
import pytest

from apprentice.systems.task import task_model as task


def test_46_states_all_reachable_from_start():
    assert task.NUM_STATES == 46
    reached, frontier = {task.START}, [task.START]
    while frontier:
        state = frontier.pop()
        for nxt in task.TRANSITIONS[state]:
            if nxt >= 0 and nxt not in reached:
                reached.add(int(nxt))
                frontier.append(int(nxt))
    assert reached == set(range(46))


def test_118_afforded_and_250_not():
    assert task.TRANSITIONS.shape == (46, 8)
    assert task.AFFORDED.sum() == 118
    assert (~task.AFFORDED).sum() == 250


def test_actions_in_spec_order():
    assert task.ACTIONS == (
        "get sponge",
        "get cup",
        "drop sponge",
        "drop cup",
        "go home",
        "go left",
        "go right",
        "clean",
    )


def test_the_spec_solution_is_valid_and_shortest():
    names = [
        "get sponge",
        "go right",
        "clean",
        "go home",
        "drop sponge",
        "go left",
        "get cup",
        "go right",
        "drop cup",
        "go home",
        "get sponge",
        "go left",
        "clean",
    ]
    state = task.START
    for name in names:
        state = int(task.TRANSITIONS[state, task.action_code(name)])
        assert state >= 0, name
    assert state == task.FINAL
    assert task.DISTANCE_TO_FINAL[task.START] == 13
    assert len(task.optimal_plan(rng=np.random.default_rng(3))) == 13


def test_optimal_actions_step_one_closer_to_final():
    for state in range(46):
        for action in np.flatnonzero(task.OPTIMAL_ACTIONS[state]):
            nxt = task.TRANSITIONS[state, action]
            assert task.DISTANCE_TO_FINAL[nxt] == task.DISTANCE_TO_FINAL[state] - 1
    assert not task.OPTIMAL_ACTIONS[task.FINAL].any()
    # Every non-final state has at least one optimal action.
    assert task.OPTIMAL_ACTIONS[: task.FINAL].any(axis=1).all()


def test_expected_random_afforded_walk_is_221_actions():
    assert task.expected_random_walk_length() == pytest.approx(221.0, abs=1e-9)


def test_random_walk_simulation_agrees_with_the_absorbing_chain():
    rng = np.random.default_rng(0)
    lengths = []
    for _ in range(400):
        state, steps = task.START, 0
        while state != task.FINAL:
            state = int(task.TRANSITIONS[state, rng.choice(np.flatnonzero(task.AFFORDED[state]))])
            steps += 1
        lengths.append(steps)
    assert abs(np.mean(lengths) - 221.0) < 4 * np.std(lengths) / np.sqrt(len(lengths))


def test_preconditions():
    start = task.STATES[task.START]
    assert start == task.TaskState("home", "free", "left", "both dirty")
    assert task.apply_action(start, task.GET_CUP) is None  # cup is on the left
    assert task.apply_action(start, task.CLEAN) is None  # no sponge
    assert task.apply_action(start, task.GO_HOME) is None  # already home
    holding_cup = task.TaskState("left", "cup", "hand", "both dirty")
    assert task.apply_action(holding_cup, task.GO_RIGHT).cup == "hand"
    assert task.apply_action(holding_cup, task.DROP_CUP).cup == "left"
    sponge_over_cup = task.TaskState("left", "sponge", "left", "both dirty")
    assert task.apply_action(sponge_over_cup, task.CLEAN) is None
    last_zone = task.TaskState("right", "sponge", "left", "left clean")
    assert task.apply_action(last_zone, task.CLEAN).is_final
    assert task.reward(task.FINAL) == 1.0 and task.reward(task.START) == 0.0


def test_unknown_action_name_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown action 'wash'"):
        task.action_code("wash")
