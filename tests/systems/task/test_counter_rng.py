"""Counter-based random numbers: uniform, and independent of how runs are batched."""

import numpy as np

from apprentice.systems.task import counter_rng


def test_uniform_range_and_moments():
    keys = counter_rng.run_keys(1, "x", [0])
    u = counter_rng.uniform(np.repeat(keys, 50_000), np.arange(50_000), stream=2)
    assert 0.0 <= u.min() and u.max() < 1.0
    assert abs(u.mean() - 0.5) < 0.01 and abs(u.var() - 1 / 12) < 0.005


def test_a_draw_depends_only_on_its_run_counter_and_stream():
    keys = counter_rng.run_keys(7, "rl", range(6))
    counters = np.array([3, 9, 0, 5, 5, 1])
    batch = counter_rng.uniform(keys, counters, 4)
    single = [counter_rng.uniform(keys[i:i + 1], counters[i:i + 1], 4)[0] for i in range(6)]
    assert np.array_equal(batch, single)
    assert not np.array_equal(batch, counter_rng.uniform(keys, counters, 5))
    assert len(set(keys.tolist())) == 6


def test_keys_differ_by_seed_and_label():
    a = counter_rng.run_keys(0, "rl", [0, 1])
    assert not np.array_equal(a, counter_rng.run_keys(1, "rl", [0, 1]))
    assert not np.array_equal(a, counter_rng.run_keys(0, "irl", [0, 1]))
    assert np.array_equal(a, counter_rng.run_keys(0, "rl", [0, 1]))


def test_choose_among_is_uniform_over_true_entries():
    mask = np.tile(np.array([True, False, True, True, False]), (30_000, 1))
    u = counter_rng.uniform(np.repeat(counter_rng.run_keys(0, "c", [0]), 30_000),
                            np.arange(30_000), 0)
    picks = counter_rng.choose_among(mask, u)
    counts = np.bincount(picks, minlength=5)
    assert counts[1] == counts[4] == 0
    assert np.all(np.abs(counts[[0, 2, 3]] / 30_000 - 1 / 3) < 0.015)
    assert counter_rng.choose_among(np.zeros((1, 5), bool), np.array([0.5]))[0] == -1
