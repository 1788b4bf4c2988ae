"""The yardstick of ``benchmarks/baxter_speed.py``: the bare plant with the suction cup, replaying
the station's logged arm motion and suction switch episode by episode, does the same
manipulation as the station (its cup holds in as many samples), so that its speed is a fair
comparison. (A replay that did not put the scene back at each RESET held in half as many.)"""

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
    held_share,
    logged_segment,
    replay_segments,
    run_episodes,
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


@pytest.mark.slow
def test_the_replay_with_the_cup_holds_as_the_station_did_in_every_episode():
    config = ExperimentConfig().baxter
    station = MakeBaxterStation(config, log_period=LOG_PERIOD)
    driver = BaxterDriver(station)
    results = run_episodes(driver, 2)
    assert all(succeeded == 13 and final for _, _, _, succeeded, final in results)
    segments = replay_segments(driver, 0.0)
    assert len(segments) == 3  # two RESETs
    _, simulated, _, replay_held = bare_plant_speed(
        config,
        station.start_arm,
        station.command_log.FindLog(driver.context),
        segments,
        suction_log=station.suction_log.FindLog(driver.context),
    )
    station_held = held_share(station.held_log.FindLog(driver.context).data()[0])
    assert simulated == pytest.approx(driver.time)
    assert station_held > 0.5
    assert replay_held == pytest.approx(station_held, abs=0.01)
