"""Speed of the Baxter station: real-time factor, OMPL time per ``go``, optimal-episode wall time.

Goals (issue 4): real-time factor with the arm and objects at least 3, OMPL planning time per
``go`` with a median of at most 50 ms, one optimal episode in at most 60 s.

- episodes: ``--episodes`` optimal episodes (13 actions each), timed whole; the real-time
  factor is simulated seconds over wall seconds, once for the whole episode (planning and
  diff IK included) and once for the physics alone (the time inside the simulator).
- planning: every ``go`` between the three spots, with nothing / the sponge / the cup held
  (the other objects standing at their start places), ``--repeats`` times each (OMPL's
  RRTConnect, simplification and dense re-check included).

    python benchmarks/baxter_speed.py [--episodes 3] [--repeats 10] [--meshcat]
"""

import argparse
import itertools
import statistics
import time

from calibration import print_calibration

from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.task.task_model import optimal_plan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--meshcat", action="store_true", help="with a Meshcat visualizer")
    args = parser.parse_args()
    print_calibration()
    config = ExperimentConfig().baxter
    meshcat = None
    if args.meshcat:
        from pydrake.geometry import Meshcat
        meshcat = Meshcat()
    began = time.perf_counter()
    skills = MakeBaxterStation(config, meshcat)
    print(f"station built in {time.perf_counter() - began:.2f} s")
    world = skills.world
    for episode in range(args.episodes):
        world.reset()
        physics_start = world.physics_wall_time
        sim_start, began = world.time, time.perf_counter()
        results = [skills.execute(action) for action in optimal_plan()]
        wall = time.perf_counter() - began
        sim = world.time - sim_start
        physics = world.physics_wall_time - physics_start
        print(f"optimal episode {episode + 1}: {sum(results)}/13 actions succeeded, final "
              f"{world.task_state().is_final}; wall {wall:.2f} s, simulated {sim:.1f} s, "
              f"real-time factor {sim / wall:.2f} (physics alone {sim / physics:.2f})")
    planner = skills.planner
    spots = {name: planner.hover_q(name, getattr(config, name))
             for name in ("home", "left_zone", "right_zone")}
    times = []
    world.reset()
    standing = {name: world.object_pose(name) for name in ("sponge", "cup")}
    for held in (None, "sponge", "cup"):
        planner.set_held_object(held)
        planner.set_obstacles({n: X for n, X in standing.items() if n != held})
        for (a, qa), (b, qb) in itertools.permutations(spots.items(), 2):
            for _ in range(args.repeats):
                planner.plan(qa, qb)
                times.append(planner.last_planning_time)
    planner.set_held_object(None)
    times.sort()
    print(f"OMPL {config.planner} per go: {len(times)} plans, median "
          f"{1000 * statistics.median(times):.1f} ms, p90 {1000 * times[int(0.9 * len(times))]:.1f}"
          f" ms, max {1000 * times[-1]:.1f} ms")


if __name__ == "__main__":
    main()
