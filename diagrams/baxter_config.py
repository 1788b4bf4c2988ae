"""Settings of the Baxter station: where the table and objects are, and how motions are made.

``BaxterStationConfig`` is the ``baxter`` section of a scenario file (``scenarios/baxter.yaml``).
Positions are in the robot's ``base`` frame (the torso frame; x forward, y to the robot's left,
z up, the floor at z = -0.924). The three spots of the task (home, where the sponge is kept, and
the left and right zones of the table) are given as table-top (x, y) points; the right arm
reaches x 0.4-0.7 m over y -0.8..+0.2 m with the suction tip pointing down, 4 cm above the
table. This file must not use ``from __future__ import annotations``: Drake's
``yaml_load_typed`` reads the field types.
"""

import dataclasses

PLANNERS = ("RRTConnect", "RRT", "RRTstar", "PRM", "KPIECE1", "BKPIECE1", "LBKPIECE1")
"""OMPL geometric planners the station can plan ``go`` motions with."""
TABLE_SIZE = (0.5, 1.1)
"""The table top's (x, y) size in m, as in ``models/scene/table.sdf``."""
HOME_MARGIN = 0.05
"""How far (m) the home spot must lie inside the table's edge: the sponge kept there is
0.07 m x 0.10 m."""


@dataclasses.dataclass
class BaxterStationConfig:
    """The table, the objects and the motion settings of the physical robot.

    Positions are (x, y) in the world frame (the table, the spots home, left and right zone),
    with the zones' dirt grid, the planner and its speeds, the suction cup's reach and pull, the
    periods of the executor, the differential IK, the dirt and the cup, the wiping thresholds
    and the press of ``clean``, the learner's poll period and the real-time rate. Periods that
    are whole numbers of ``time_step`` put every event on a plant step. What each field means,
    with its unit: docs/baxter_station.md (*Settings*).
    """

    time_step: float = 0.004
    table_top_z: float = -0.14
    table_center: list[float] = dataclasses.field(default_factory=lambda: [0.70, -0.40])
    home: list[float] = dataclasses.field(default_factory=lambda: [0.50, -0.44])
    left_zone: list[float] = dataclasses.field(default_factory=lambda: [0.60, -0.22])
    right_zone: list[float] = dataclasses.field(default_factory=lambda: [0.60, -0.66])
    zone_size: float = 0.18
    dirt_cells: int = 4
    clean_fraction: float = 0.9
    hover_height: float = 0.16
    planner: str = "RRTConnect"
    planning_timeout: float = 1.0
    speed_fraction: float = 0.5
    cartesian_speed: float = 0.15
    suction_tolerance: float = 0.006
    suction_range: float = 0.005
    suction_vacuum: float = 30e3
    suction_lip_radius: float = 0.02
    suction_period: float = 0.012
    wipe_force: float = 1.0
    wipe_speed: float = 0.02
    wipe_time: float = 0.05
    press_force: float = 4.0
    press_depth: float = 0.015
    poll_period: float = 0.05
    realtime_rate: float = 0.0
    executor_period: float = 0.012
    diff_ik_period: float = 0.02
    dirt_period: float = 0.02


def check_station_config(config: BaxterStationConfig, check) -> None:
    """Validate the ``baxter`` section with ``check(condition, field, value, requirement)``."""

    def between(name: str, low: float, high: float, unit: str = "") -> None:
        value = getattr(config, name)
        check(low <= value <= high, f"baxter.{name}", value, f"between {low:g} and {high:g}{unit}")

    between("time_step", 0.0005, 0.01, " s")
    for name in ("table_center", "home", "left_zone", "right_zone"):
        value = getattr(config, name)
        check(len(value) == 2, f"baxter.{name}", value, "a list of two numbers [x, y]")
    for name in ("home", "left_zone", "right_zone"):
        x, y = getattr(config, name)
        check(
            0.4 <= x <= 0.72 and -0.8 <= y <= 0.2,
            f"baxter.{name}",
            [x, y],
            "within the arm's reach (x 0.4..0.72 m, y -0.8..0.2 m)",
        )
    between("zone_size", 0.05, 0.3, " m")
    for name, margin in (
        ("home", HOME_MARGIN),
        ("left_zone", config.zone_size / 2),
        ("right_zone", config.zone_size / 2),
    ):
        spot = getattr(config, name)
        inside = all(
            abs(spot[i] - config.table_center[i]) + margin <= TABLE_SIZE[i] / 2 for i in range(2)
        )
        check(
            inside,
            f"baxter.{name}",
            spot,
            f"on the table top ({TABLE_SIZE[0]} m x {TABLE_SIZE[1]} m around "
            f"baxter.table_center = {config.table_center}), {margin:g} m inside its edge",
        )
    (lx, ly), (rx, ry), (hx, hy) = config.left_zone, config.right_zone, config.home
    check(
        max(abs(lx - rx), abs(ly - ry)) >= config.zone_size,
        "baxter.right_zone",
        config.right_zone,
        f"clear of the left zone {config.left_zone} (the zones are "
        f"baxter.zone_size = {config.zone_size} m squares and must not overlap)",
    )
    for name, (x, y) in (("left_zone", (lx, ly)), ("right_zone", (rx, ry))):
        check(
            max(abs(hx - x), abs(hy - y)) - HOME_MARGIN >= config.zone_size / 2,
            "baxter.home",
            config.home,
            f"clear of the {name.replace('_', ' ')} {[x, y]} (the sponge kept at "
            "home must not stand on a zone's dirt)",
        )
    between("dirt_cells", 2, 12)
    between("clean_fraction", 0.5, 1.0)
    between("hover_height", 0.14, 0.35, " m (a held cup must clear the table)")
    check(
        config.planner in PLANNERS,
        "baxter.planner",
        config.planner,
        f"one of {', '.join(PLANNERS)}",
    )
    check(
        config.planning_timeout > 0, "baxter.planning_timeout", config.planning_timeout, "positive"
    )
    check(
        0 < config.speed_fraction <= 1, "baxter.speed_fraction", config.speed_fraction, "in (0, 1]"
    )
    check(
        0 < config.cartesian_speed <= 0.5,
        "baxter.cartesian_speed",
        config.cartesian_speed,
        "in (0, 0.5] m/s",
    )
    between("suction_tolerance", 0.001, 0.02, " m")
    between("suction_range", 0.001, 0.02, " m (a vacuum cup acts within a few mm)")
    check(config.wipe_force > 0, "baxter.wipe_force", config.wipe_force, "positive (N)")
    check(config.wipe_speed > 0, "baxter.wipe_speed", config.wipe_speed, "positive (m/s)")
    check(config.wipe_time > 0, "baxter.wipe_time", config.wipe_time, "positive (s)")
    check(
        config.wipe_force <= config.press_force <= 30.0,
        "baxter.press_force",
        config.press_force,
        f"between baxter.wipe_force = {config.wipe_force} and 30 N",
    )
    between("press_depth", 0.002, 0.03, " m")
    between("suction_vacuum", 1e3, 90e3, " Pa (below the ambient 101 kPa)")
    between("suction_lip_radius", 0.005, 0.05, " m")
    check(config.poll_period > 0, "baxter.poll_period", config.poll_period, "positive")
    for name in ("suction_period", "executor_period", "diff_ik_period", "dirt_period"):
        between(name, config.time_step, 0.1, " s (at least baxter.time_step)")
    check(
        config.realtime_rate >= 0,
        "baxter.realtime_rate",
        config.realtime_rate,
        "0 (as fast as possible) or a positive rate",
    )
