"""Speed of the one-Diagram Baxter station, against Drake-native yardsticks in the same run.

Goals: the full station's rate (simulated s per CPU s) at least 0.7 of the bare plant's doing
the same manipulation with Drake's own weld constraints, and its real-time factor at least 2;
OMPL time per ``go`` with a median of at most 50 ms; one optimal episode in at most 30 s of
wall time. Also printed: the station against the bare plant with the objects lying still.

- rounds: ``--rounds`` times, a fresh station runs ``--episodes`` optimal episodes (13 actions
  and a RESET each, ``BaxterDriver``), timed whole: simulated seconds over wall and CPU
  seconds, planning included. The arm's desired state and the plant's state are logged every
  20 ms, what the cup holds at its period (it changes only then). Then, in the same round, two
  yardsticks replay the logged desired state (a C++ trajectory source), each episode from its
  start state as the station's RESET leaves it: the bare plant (the plant with gravity
  compensation and PD joint control, the sponge and the cup) with the objects left lying, and
  the bare plant holding the objects with its weld constraints, switched on and off at the
  logged times (``AdvanceTo`` each switch, ``SetConstraintActiveStatus``; no Python per
  step), which picks up, carries and presses the objects as the station does: the objects'
  largest distance from where the station had them is printed. The rounds alternate the
  three, and the ratios are of the best rates over the rounds, each round's printed too: the
  machine is shared and noisy.
- planning: every ``go`` between the three spots, with nothing / the sponge / the cup held
  (the other objects standing at their start places), ``--repeats`` times each, each plan
  seeded as the executor seeds it (RRTConnect, simplification and dense re-check included).
- ``--profile``: the Python functions that take the most time in one more episode (cProfile).

Prints the machine's calibration line (``benchmarks/calibration.py``) first and the load
average between the parts: the machine is shared. Beside each wall-clock real-time factor it
prints the same per CPU second of this process (what the run would take on a core of its own,
whatever the other load).

    python benchmarks/baxter_speed.py [--episodes 2] [--rounds 3] [--repeats 10] [--profile]
"""

import argparse
import cProfile
import itertools
import os
import pstats
import statistics
import time

import numpy as np
from calibration import print_calibration
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_plant import AddBaxterPlant
from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.baxter.skill_executor import plan_seed
from apprentice.systems.task.messages import RESET
from apprentice.systems.task.task_model import CLEAN, GET_SPONGE, GO_RIGHT, optimal_plan

LOG_PERIOD = 0.02
"""The desired-state and plant-state logs' period (s): a multiple of the 4 ms plant step, so
that logging adds no Simulator steps of its own."""


def run_episodes(driver: BaxterDriver, episodes: int) -> list:
    """(wall s, simulated s, CPU s, actions succeeded) per optimal episode."""
    results = []
    for _ in range(episodes):
        sim_start, wall_start, cpu_start = driver.time, time.perf_counter(), time.process_time()
        succeeded = sum(driver.execute(action) for action in optimal_plan())
        final = driver.task_state().is_final
        driver.execute(RESET)
        results.append(
            (
                time.perf_counter() - wall_start,
                driver.time - sim_start,
                time.process_time() - cpu_start,
                succeeded,
                final,
            )
        )
    return results


def replay_segments(driver: BaxterDriver, began: float) -> list:
    """The (start, end) simulated times of the station's run since ``began`` between the
    RESETs that put its scene back: the bare plant replays each from the episode's start
    state, as the station's RESET leaves it."""
    boundaries = [began, *(t for t in driver.reset_times if t > began), driver.time]
    return list(itertools.pairwise(boundaries))


def logged_segment(log, began: float, ended: float) -> tuple:
    """The samples of ``log`` (a VectorLog) after ``began`` up to ``ended``, held back to
    ``began`` (a RESET at ``began`` put the scene back: what was logged before belongs to the
    episode before)."""
    times, data = log.sample_times(), log.data()
    inside = (times > began) & (times <= ended)
    times, data = times[inside], data[:, inside]
    return np.concatenate([[began], times]), np.hstack([data[:, :1], data])


def weld_switches(held_log, began: float, ended: float, period: float) -> list:
    """``(time, name index or -1)`` at which the station's cup changed what it holds within
    ``(began, ended]``, from ``held_log`` (sampled every ``period``, the cup's own period): a
    change first logged at t was made by the driver at t - period, before that instant's plant
    step, which is where the replay makes it too."""
    times, held = held_log.sample_times(), held_log.data()[0]
    switches, before = [], -1
    for t, h in zip(times, held):
        if began < t <= ended + 1e-9 and h != before:
            switches.append((max(began, t - period), int(h)))
        if t > began:
            before = h
    return switches


def bare_plant_speed(config, start_arm, log, segments, held_log=None, state_log=None) -> tuple:
    """(wall s, simulated s, CPU s, largest object offset m) of the bare plant replaying the
    logged desired state over ``segments`` (``replay_segments``), each from the episode's start
    state; given ``held_log`` it holds the objects with its welds switched where the station's
    cup switched, and the largest distance between the objects' positions in the replay and in
    the station's ``state_log`` (at the same samples) is returned; else the objects lie still
    (welds off) and the offset is None. Only ``AdvanceTo`` is timed."""
    wall = simulated = cpu = 0.0
    offset = 0.0
    for began, ended in segments:
        builder = DiagramBuilder()
        physics = AddBaxterPlant(builder, config)
        physics.set_start_as_default(config, start_arm)
        trajectory = PiecewisePolynomial.FirstOrderHold(*logged_segment(log, began, ended))
        source = builder.AddSystem(TrajectorySource(trajectory))
        builder.Connect(
            source.get_output_port(), physics.plant.get_desired_state_input_port(physics.baxter)
        )
        replay_log = None
        if held_log is not None:
            replay_log = LogVectorOutput(physics.plant.get_state_output_port(), builder, LOG_PERIOD)
        simulator = Simulator(builder.Build())
        context = simulator.get_mutable_context()
        plant_context = physics.plant.GetMyMutableContextFromRoot(context)
        physics.set_weld(plant_context, None)
        context.SetTime(began)
        simulator.Initialize()
        names = tuple(physics.bodies)
        switches = (
            [] if held_log is None else weld_switches(held_log, began, ended, config.suction_period)
        )
        wall_start, cpu_start = time.perf_counter(), time.process_time()
        for at, held in switches:
            simulator.AdvanceTo(at)
            physics.set_weld(plant_context, names[held] if held >= 0 else None)
        simulator.AdvanceTo(ended)
        wall += time.perf_counter() - wall_start
        cpu += time.process_time() - cpu_start
        simulated += ended - began
        if replay_log is not None:
            replayed = replay_log.FindLog(context)
            offset = max(offset, object_offset(physics, state_log, replayed, began, ended))
    return wall, simulated, cpu, offset if held_log is not None else None


def object_offset(physics, station_log, replay_log, began: float, ended: float) -> float:
    """The largest distance (m) between an object's position in ``replay_log`` and in
    ``station_log`` (plant-state logs of the same plant) at the samples they share strictly
    between ``began`` and ``ended`` (at a RESET's instant the station's log may show the scene
    before or after the teleport)."""
    station_times = np.round(station_log.sample_times(), 9)
    column = {t: i for i, t in enumerate(station_times)}
    largest = 0.0
    for j, t in enumerate(np.round(replay_log.sample_times(), 9)):
        i = column.get(t)
        if i is None or not began + 1e-9 < t < ended - 1e-9:
            continue
        for body in physics.bodies.values():
            start = body.floating_positions_start() + 4
            a = station_log.data()[start : start + 3, i]
            b = replay_log.data()[start : start + 3, j]
            largest = max(largest, float(np.linalg.norm(a - b)))
    return largest


def held_share(held: np.ndarray) -> float:
    """The share of logged samples in which the cup held an object (``held`` >= 0)."""
    return float(np.mean(held >= 0))


def planning_times(station, driver, repeats: int) -> list:
    planner, config = station.planner, station.config
    spots = {
        name: planner.hover_q(name, getattr(config, name))
        for name in ("home", "left_zone", "right_zone")
    }
    standing = {name: station.object_pose(driver.context, name) for name in ("sponge", "cup")}
    times = []
    for held in (None, "sponge", "cup"):
        planner.set_held_object(held)
        planner.set_obstacles({n: X for n, X in standing.items() if n != held})
        for (_, qa), (_, qb) in itertools.permutations(spots.items(), 2):
            for _ in range(repeats):
                planner.plan(qa, qb, plan_seed(0, len(times)))
                times.append(planner.last_planning_time)
    planner.set_held_object(None)
    return sorted(times)


def measure_round(config, episodes: int) -> tuple:
    """One round: a fresh station runs ``episodes`` optimal episodes, then the still-object
    bare plant and the weld replay replay its motion. Returns the station and its driver (for
    what follows) and the simulated seconds per CPU second of the three."""
    began = time.perf_counter()
    station = MakeBaxterStation(config, log_period=LOG_PERIOD)
    driver = BaxterDriver(station)
    print(f"station built in {time.perf_counter() - began:.2f} s")
    sim_began = driver.time
    results = run_episodes(driver, episodes)
    for episode, (wall, sim, cpu, succeeded, final) in enumerate(results, start=1):
        print(
            f"optimal episode {episode}: {succeeded}/13 actions succeeded, final {final}; "
            f"wall {wall:.2f} s (CPU {cpu:.2f} s), simulated {sim:.1f} s, real-time "
            f"factor {sim / wall:.2f}"
        )
    wall, sim, cpu = (sum(r[i] for r in results) for i in range(3))
    segments = replay_segments(driver, sim_began)
    log = station.command_log.FindLog(driver.context)
    held_log = station.held_log.FindLog(driver.context)
    _, bare_sim, bare_cpu, _ = bare_plant_speed(config, station.start_arm, log, segments)
    _, weld_sim, weld_cpu, offset = bare_plant_speed(
        config,
        station.start_arm,
        log,
        segments,
        held_log=held_log,
        state_log=station.state_log.FindLog(driver.context),
    )
    rates = (sim / cpu, bare_sim / bare_cpu, weld_sim / weld_cpu)
    print(
        f"round: simulated s per CPU s: full station {rates[0]:.2f} (real-time factor "
        f"{sim / wall:.2f} over {sim:.1f} s), weld replay {rates[2]:.2f}, still-object bare "
        f"plant {rates[1]:.2f}; station / weld replay {rates[0] / rates[2]:.2f}, station / "
        f"still plant {rates[0] / rates[1]:.2f}; the cup held an object in "
        f"{100 * held_share(held_log.data()[0]):.1f} % of the samples; the replay's objects "
        f"at most {1000 * offset:.1f} mm from the station's"
    )
    return station, driver, rates


def positive_int(text: str) -> int:
    """An argparse type: a whole number of at least 1."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text} is not a whole number of at least 1")
    return value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=positive_int, default=2)
    parser.add_argument("--rounds", type=positive_int, default=3)
    parser.add_argument("--repeats", type=positive_int, default=10)
    parser.add_argument(
        "--profile",
        action="store_true",
        help="profile one more episode and print the top Python functions",
    )
    args = parser.parse_args()
    print_calibration()
    config = ExperimentConfig().baxter
    rounds = []
    for _ in range(args.rounds):
        station, driver, rates = measure_round(config, args.episodes)
        rounds.append(rates)
    best = [max(r[i] for r in rounds) for i in range(3)]
    print(
        f"best of {len(rounds)} rounds, simulated s per CPU s: full station {best[0]:.2f}, "
        f"weld replay {best[2]:.2f}, still-object bare plant {best[1]:.2f}; station / weld "
        f"replay {best[0] / best[2]:.2f} (goal >= 0.7; per round "
        f"{', '.join(f'{r[0] / r[2]:.2f}' for r in rounds)}), station / still plant "
        f"{best[0] / best[1]:.2f}"
    )
    print(f"load average now {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    times = planning_times(station, driver, args.repeats)
    print(
        f"OMPL {config.planner} per go: {len(times)} plans, median "
        f"{1000 * statistics.median(times):.1f} ms, p90 "
        f"{1000 * times[int(0.9 * len(times))]:.1f} ms, max {1000 * times[-1]:.1f} ms"
    )
    wipe = wipe_tracking(driver)
    print(
        f"tip tracking along the table during the last clean's strokes: RMS "
        f"{1000 * wipe.rms:.1f} mm, largest {1000 * wipe.largest:.1f} mm over "
        f"{wipe.samples} samples"
    )
    if args.profile:
        profiler = cProfile.Profile()
        profiler.enable()
        run_episodes(driver, 1)
        profiler.disable()
        pstats.Stats(profiler).sort_stats("tottime").print_stats(15)
    print(f"load average now {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


def wipe_tracking(driver: BaxterDriver):
    """The executor's tracking record of a fresh ``clean`` of the right zone."""
    for action in (GET_SPONGE, GO_RIGHT, CLEAN):
        driver.execute(action)
    executor = driver.station.executor
    record = executor.state(executor.GetMyContextFromRoot(driver.context)).tracking
    driver.execute(RESET)
    return record


if __name__ == "__main__":
    main()
