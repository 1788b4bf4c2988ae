"""The yardstick of ``benchmarks/baxter_speed.py``: the bare plant holding the objects with its
weld constraints switched where the station's cup switched, replaying the station's logged arm
motion episode by episode, does the same manipulation as the station (the objects end where the
station had them, within a few mm), so that its speed is a fair comparison."""

import sys
from pathlib import Path

import numpy as np
import pytest

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from baxter_speed import (  # noqa: E402
    LOG_PERIOD,
    bare_plant_speed,
    logged_segment,
    replay_segments,
    run_episodes,
    weld_switches,
)


class _Log:
    """A VectorLog's two accessors, on given samples."""

    def __init__(self, times, data):
        self._times, self._data = np.asarray(times, float), np.asarray(data, float)

    def sample_times(self):
        return self._times

    def data(self):
        return self._data


def test_a_segment_keeps_its_own_samples_held_back_to_its_start():
    log = _Log([0.0, 0.5, 1.0, 1.5, 2.0], [[0, 1, 2, 3, 4]])
    times, data = logged_segment(log, 1.0, 2.0)
    np.testing.assert_array_equal(times, [1.0, 1.5, 2.0])
    np.testing.assert_array_equal(data, [[3, 3, 4]])  # not the sample of the episode before


def test_a_weld_switch_is_made_one_period_before_it_is_first_logged():
    log = _Log([0.0, 0.5, 1.0, 1.5, 2.0, 2.5], [[-1, -1, 1, 1, -1, 0]])
    assert weld_switches(log, 0.0, 2.5, 0.5) == [(0.5, 1), (1.5, -1), (2.0, 0)]
    # An episode starts with nothing held (the RESET let go): only later changes count.
    assert weld_switches(log, 1.5, 2.5, 0.5) == [(2.0, 0)]


@pytest.mark.slow
def test_the_weld_replay_puts_the_objects_where_the_station_did_in_every_episode():
    config = ExperimentConfig().baxter
    station = MakeBaxterStation(config, log_period=LOG_PERIOD)
    driver = BaxterDriver(station)
    results = run_episodes(driver, 2)
    assert all(succeeded == 13 and final for _, _, _, succeeded, final in results)
    segments = replay_segments(driver, 0.0)
    assert len(segments) == 3  # two RESETs
    _, simulated, _, offset = bare_plant_speed(
        config,
        station.start_arm,
        station.command_log.FindLog(driver.context),
        segments,
        held_log=station.held_log.FindLog(driver.context),
        state_log=station.state_log.FindLog(driver.context),
    )
    assert simulated == pytest.approx(driver.time)
    assert offset < 0.005
