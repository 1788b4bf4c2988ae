"""The ``baxter`` section of a scenario: the shipped scenario loads, bad values name their field,
and a spot the arm cannot reach is refused when the station is built."""

from pathlib import Path

import numpy as np
import pytest

from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ConfigError, ExperimentConfig, load_config

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "baxter.yaml"


def test_shipped_scenario_matches_the_defaults():
    config = load_config(SCENARIO)
    assert config.robot == "baxter" and config.runs_per_task == 1
    assert config.baxter == ExperimentConfig().baxter


@pytest.mark.parametrize(
    "override, field",
    [
        ("baxter.time_step=0.05", "baxter.time_step"),
        ("baxter.planner=Dijkstra", "baxter.planner"),
        ("baxter.left_zone=[0.9, 0.0]", "baxter.left_zone"),
        ("baxter.home=[0.5]", "baxter.home"),
        ("baxter.home=[0.42, -0.44]", "baxter.home"),  # in reach, but off the table's edge
        ("baxter.table_center=[0.9, -0.4]", "baxter.home"),  # the table moved away from the spots
        ("baxter.right_zone=[0.6, -0.32]", "baxter.right_zone"),  # overlaps the left zone
        ("baxter.home=[0.6, -0.32]", "baxter.home"),  # the sponge would stand on the left zone
        ("baxter.clean_fraction=0.2", "baxter.clean_fraction"),
        ("baxter.suction_period=0.001", "baxter.suction_period"),  # below the plant's step
        ("baxter.dirt_period=0.5", "baxter.dirt_period"),
        ("baxter.suction_vacuum=200000", "baxter.suction_vacuum"),  # more than the atmosphere
        ("baxter.no_such_field=1", "no_such_field"),
    ],
)
def test_bad_values_name_their_field(override, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        load_config(overrides=[override])


def test_unreachable_spot_is_refused_at_build():
    config = ExperimentConfig().baxter
    config.hover_height = 0.35
    config.left_zone = [0.72, 0.2]
    with pytest.raises(ConfigError, match=r"baxter\.left_zone"):
        MakeBaxterStation(config)


def test_the_suction_cups_pull_is_its_vacuum_times_its_lip_area_from_the_config():
    """``--set`` reaches the cup: half the vacuum on half the lip radius pulls an eighth."""
    config = load_config(
        overrides=["baxter.suction_vacuum=15000", "baxter.suction_lip_radius=0.01"]
    ).baxter
    station = MakeBaxterStation(config)
    assert station.suction.pull == pytest.approx(np.pi * 0.01**2 * 15000)
    assert station.suction.moment_limit == pytest.approx(station.suction.pull * 0.01)
