"""Speed of the one-Diagram Baxter station, against the bare plant in the same run.

Goals (issue 10): the full station's real-time factor at least 0.7 of the bare plant's (the same
plant, controller and objects, without the skill executor, differential IK, suction cup, dirt
and estimator; measured both with the objects left lying and doing the same manipulation
through the suction cup) and at least 2; OMPL time per ``go`` with a median of at most 50 ms;
one optimal episode in at most 30 s of wall time.

- rounds: ``--rounds`` times, a fresh station runs ``--episodes`` optimal episodes (13 actions
  and a RESET each, ``BaxterDriver``), timed whole: simulated seconds over wall and CPU
  seconds, planning included. The arm's desired state is logged every 20 ms, the suction
  switch and what the cup holds at their systems' period (12 ms; they change only then).
  Then, in the same round, the bare plant (the plant with gravity compensation and PD joint
  control, the sponge and the cup) replays the logged desired state (a C++ trajectory
  source), each episode from its start state as the station's RESET leaves it; and so does
  the bare plant with the station's suction cup replaying the logged switch, which picks up,
  carries and presses the objects as the station does (it must hold in as many samples as
  the station's cup did: printed). The rounds alternate the three, and the ratios are of the
  best rates (simulated s per CPU s) over the rounds, each round's printed too: the machine
  is shared and noisy.
- planning: every ``go`` between the three spots, with nothing / the sponge / the cup held
  (the other objects standing at their start places), ``--repeats`` times each, each plan
  seeded as the executor seeds it (RRTConnect, simplification and dense re-check included).
- ``--profile``: the Python functions that take the most time in one more episode (cProfile).
- ``--floor``: where the station's cost beyond the bare plant comes from, over the same logged
  motion, each variant against the bare plant (best of 3, alternating): the desired state from
  a minimal Python system instead of the C++ trajectory source (what any Python source of the
  arm's command costs per step); that and a minimal Python system on the applied-spatial-force
  input (an empty force list that reads the plant's state); and the bare plant with the
  station's suction cup replaying the executor's logged suction switch, so that it picks up,
  carries and presses the objects as the station does (the cup's Python force and the physics
  of held and pressed objects). What the last leaves to the station's rate is the executor,
  the differential IK, the dirt and the estimator.

Prints the machine's calibration line (``benchmarks/calibration.py``) first and the load
average between the parts: the machine is shared. Beside each wall-clock real-time factor it
prints the same per CPU second of this process (what the run would take on a core of its own,
whatever the other load).

    python benchmarks/baxter_speed.py [--episodes 2] [--rounds 3] [--repeats 10] [--floor]
        [--profile]
"""

import argparse
import contextlib
import cProfile
import itertools
import os
import pstats
import statistics
import time

import numpy as np
from calibration import print_calibration
from pydrake.common.value import Value
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_plant import AddBaxterPlant
from apprentice.diagrams.baxter_station import AddSuctionCup, MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.baxter.skill_executor import plan_seed
from apprentice.systems.baxter.suction_cup import PERIOD as CUP_PERIOD
from apprentice.systems.baxter.suction_cup import SuctionCup
from apprentice.systems.task.messages import RESET
from apprentice.systems.task.task_model import CLEAN, GET_SPONGE, GO_RIGHT, optimal_plan

LOG_PERIOD = 0.02
"""The desired-state log's period (s): a multiple of the 4 ms plant step, so that logging adds
no Simulator steps of its own."""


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


class PythonTrajectorySource(LeafSystem):
    """The desired state from a trajectory, evaluated in Python at every step (``--floor``)."""

    def __init__(self, trajectory):
        super().__init__()
        self._trajectory = trajectory
        self.DeclareVectorOutputPort(
            "desired_state",
            trajectory.rows(),
            self._calc,
            prerequisites_of_calc={self.time_ticket()},
        )

    def _calc(self, context, output) -> None:
        output.SetFromVector(self._trajectory.value(context.get_time()).ravel())


class NoForces(LeafSystem):
    """An empty applied-force list that depends on the plant's state (``--floor``)."""

    def __init__(self, plant):
        super().__init__()
        self._state = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self.DeclareAbstractOutputPort(
            "applied_forces",
            lambda: Value([ExternallyAppliedSpatialForce()]),
            lambda context, output: output.set_value([]),
            prerequisites_of_calc={self._state.ticket()},
        )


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


def bare_plant_speed(
    config,
    start_arm,
    log,
    segments,
    python_source=False,
    python_forces=False,
    suction_log=None,
) -> tuple:
    """(wall s, simulated s, CPU s, held share) of the bare plant replaying the logged desired
    state over ``segments`` (``replay_segments``), each from the episode's start state;
    ``python_source``, ``python_forces``, ``suction_log``: see ``--floor``. Only ``AdvanceTo``
    is timed. The held share: with the cup, the share of its logged samples in which it held
    an object (``held_share``); else None."""
    wall = simulated = cpu = 0.0
    held = []
    for began, ended in segments:
        builder = DiagramBuilder()
        physics = AddBaxterPlant(builder, config)
        physics.set_start_as_default(config, start_arm)
        trajectory = PiecewisePolynomial.FirstOrderHold(*logged_segment(log, began, ended))
        source = builder.AddSystem(
            PythonTrajectorySource(trajectory) if python_source else TrajectorySource(trajectory)
        )
        builder.Connect(
            source.get_output_port(), physics.plant.get_desired_state_input_port(physics.baxter)
        )
        if suction_log is not None:
            switch = builder.AddSystem(
                TrajectorySource(
                    PiecewisePolynomial.ZeroOrderHold(*logged_segment(suction_log, began, ended))
                )
            )
            cup = AddSuctionCup(builder, physics, config)
            builder.Connect(switch.get_output_port(), cup.GetInputPort("suction_on"))
            held_log = LogVectorOutput(cup.GetOutputPort("held"), builder, CUP_PERIOD)
        elif python_forces:
            forces = builder.AddSystem(NoForces(physics.plant))
            builder.Connect(physics.plant.get_state_output_port(), forces.get_input_port())
            builder.Connect(
                forces.get_output_port(), physics.plant.get_applied_spatial_force_input_port()
            )
        simulator = Simulator(builder.Build())
        simulator.get_mutable_context().SetTime(began)
        simulator.Initialize()
        wall_start, cpu_start = time.perf_counter(), time.process_time()
        simulator.AdvanceTo(ended)
        wall += time.perf_counter() - wall_start
        cpu += time.process_time() - cpu_start
        simulated += ended - began
        if suction_log is not None:
            held.append(held_log.FindLog(simulator.get_context()).data()[0])
    return wall, simulated, cpu, held_share(np.concatenate(held)) if held else None


def held_share(held: np.ndarray) -> float:
    """The share of logged samples in which the cup held an object (``held`` >= 0)."""
    return float(np.mean(held >= 0))


def print_floor(config, station, driver, segments, station_rate: float) -> None:
    """``--floor``: each variant's CPU-second rate against the bare plant's (best of 3 each,
    the variants alternating, none of them timed inside), the full station's
    (``station_rate``, simulated s per CPU s) against the bare plant with and without the cup,
    and, from one more run of the cup variant with its callbacks timed, an extrapolation of
    that variant without the cup's Python time."""
    log = station.command_log.FindLog(driver.context)
    with_cup = dict(suction_log=station.suction_log.FindLog(driver.context))
    variants = {
        "bare plant (C++ trajectory source)": {},
        "desired state from a Python system": dict(python_source=True),
        "... and an empty Python force list": dict(python_source=True, python_forces=True),
        "bare plant with the suction cup, replaying its switch": with_cup,
    }
    best = dict.fromkeys(variants, 0.0)
    for _ in range(3):
        for label, kwargs in variants.items():
            _, sim, cpu, _ = bare_plant_speed(config, station.start_arm, log, segments, **kwargs)
            best[label] = max(best[label], sim / cpu)
    bare = best["bare plant (C++ trajectory source)"]
    cup = best["bare plant with the suction cup, replaying its switch"]
    for label, rate in best.items():
        print(f"floor: {label}: {rate:.2f} simulated s per CPU s, {rate / bare:.2f} of the bare")
    print(
        f"floor: the full station: {station_rate:.2f} simulated s per CPU s, "
        f"{station_rate / bare:.2f} of the bare plant, {station_rate / cup:.2f} of the bare "
        "plant with the suction cup"
    )
    with timed_suction_callbacks() as in_cup:
        _, _, cpu, _ = bare_plant_speed(config, station.start_arm, log, segments, **with_cup)
    share = in_cup[0] / cpu
    print(
        f"floor: in a further timed run, {100 * share:.0f} % of the cup variant's CPU time "
        f"was inside the cup's Python callbacks; without it (extrapolated, not measured) "
        f"{cup / (1 - share):.2f} simulated s per CPU s, {cup / (1 - share) / bare:.2f} of "
        "the bare plant"
    )


@contextlib.contextmanager
def timed_suction_callbacks():
    """Accumulate the CPU time spent inside ``SuctionCup``'s force and update callbacks."""
    spent = [0.0]
    originals = {name: getattr(SuctionCup, name) for name in ("_calc_forces", "_update")}

    def timed(method):
        def wrapper(*args):
            began = time.process_time()
            try:
                return method(*args)
            finally:
                spent[0] += time.process_time() - began

        return wrapper

    for name, method in originals.items():
        setattr(SuctionCup, name, timed(method))
    try:
        yield spent
    finally:
        for name, method in originals.items():
            setattr(SuctionCup, name, method)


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
    """One round: a fresh station runs ``episodes`` optimal episodes, then the bare plant
    and the bare plant with the cup replay its motion. Returns the station and its driver
    (for what follows), the replay's segments and the simulated seconds per CPU second of
    the three."""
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
    suction_log = station.suction_log.FindLog(driver.context)
    _, bare_sim, bare_cpu, _ = bare_plant_speed(config, station.start_arm, log, segments)
    _, cup_sim, cup_cpu, replay_held = bare_plant_speed(
        config, station.start_arm, log, segments, suction_log=suction_log
    )
    station_held = held_share(station.held_log.FindLog(driver.context).data()[0])
    rates = (sim / cpu, bare_sim / bare_cpu, cup_sim / cup_cpu)
    print(
        f"round: simulated s per CPU s: full station {rates[0]:.2f} (real-time factor "
        f"{sim / wall:.2f} over {sim:.1f} s), bare plant {rates[1]:.2f}, bare plant with the "
        f"cup {rates[2]:.2f}; station / bare {rates[0] / rates[1]:.2f}, station / bare with "
        f"the cup {rates[0] / rates[2]:.2f}; the cup held an object in "
        f"{100 * station_held:.1f} % of the station's samples and "
        f"{100 * replay_held:.1f} % of the replay's"
    )
    return station, driver, segments, rates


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
        "--floor",
        action="store_true",
        help="measure the bare plant with minimal Python systems on its per-step inputs",
    )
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
        station, driver, segments, rates = measure_round(config, args.episodes)
        rounds.append(rates)
    best = [max(r[i] for r in rounds) for i in range(3)]
    print(
        f"best of {len(rounds)} rounds, simulated s per CPU s: full station {best[0]:.2f}, "
        f"bare plant {best[1]:.2f}, bare plant with the cup {best[2]:.2f}; station / bare "
        f"{best[0] / best[1]:.2f}, station / bare with the cup {best[0] / best[2]:.2f} "
        f"(per round {', '.join(f'{r[0] / r[2]:.2f}' for r in rounds)})"
    )
    if args.floor:
        print_floor(config, station, driver, segments, best[0])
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
