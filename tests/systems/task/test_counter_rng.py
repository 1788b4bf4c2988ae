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
    single = [counter_rng.uniform(keys[i : i + 1], counters[i : i + 1], 4)[0] for i in range(6)]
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
    u = counter_rng.uniform(
        np.repeat(counter_rng.run_keys(0, "c", [0]), 30_000), np.arange(30_000), 0
    )
    picks = counter_rng.choose_among(mask, u)
    counts = np.bincount(picks, minlength=5)
    assert counts[1] == counts[4] == 0
    assert np.all(np.abs(counts[[0, 2, 3]] / 30_000 - 1 / 3) < 0.015)
    assert counter_rng.choose_among(np.zeros((1, 5), bool), np.array([0.5]))[0] == -1


def _reference_uniform(key: int, counter: int, stream: int) -> float:
    """The generator's definition in Python integers (SplitMix64's finaliser, twice)."""
    mask = (1 << 64) - 1

    def mix(z):
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        return z ^ (z >> 31)

    golden = 0x9E3779B97F4A7C15
    inner = mix(((counter * 256 + stream) * golden + golden) & mask)
    return (mix(key ^ inner) >> 11) / float(1 << 53)


def test_lockstep_and_mixed_counters_both_follow_the_definition():
    keys = counter_rng.run_keys(3, "irl", range(5))
    for counters in (np.full(5, 41), np.array([41, 41, 7, 41, 0])):
        draws = counter_rng.uniform_streams(keys, counters, (0, 3, 18))
        expected = [
            [_reference_uniform(int(k), int(c), s) for k, c in zip(keys, counters)]
            for s in (0, 3, 18)
        ]
        assert np.array_equal(draws, np.array(expected))


def test_choose_among_picks_the_kth_true_entry_for_every_pattern():
    rng = np.random.default_rng(5)
    for width in (5, 8, 12):
        masks = rng.random((512, width)) < rng.random((512, 1))
        masks[:256, : min(width, 8)] = (np.arange(256)[:, None] >> np.arange(min(width, 8))) & 1
        u = rng.random(512)
        expected = []
        for row, draw in zip(masks, u):
            columns = np.flatnonzero(row)
            expected.append(columns[int(draw * columns.size)] if columns.size else -1)
        assert np.array_equal(counter_rng.choose_among(masks, u), expected)
