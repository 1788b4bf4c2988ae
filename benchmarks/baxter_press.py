"""Pressing as a force sensor would see it: the sponge-table force and the arm in one episode.

Runs one optimal episode on the Baxter station (``BaxterDriver``) with a Simulator monitor that
samples every plant step: the sponge's normal force on the table (the dirt's ``press_force``,
from the plant's contact results), the right arm's joint velocities and the net joint torques
(``net_actuation``: gravity compensation plus the implicit PD), and which step the executor is
walking. It prints, against the goals:

- in the wiping strokes of the ``clean`` actions: the normal force's mean, standard deviation
  (goal: at most 25 % of the mean), range, share of samples below ``wipe_force`` (goal: at most
  5 %) and its median step-to-step change;
- the joint accelerations (velocity change per step) in the strokes against those in the
  ``go`` motions, per joint, as 99th percentiles (goal: within 5x);
- the largest step-to-step change of any right-arm joint torque over the episode, and in the
  strokes (goal: none above 10 N m).

    python benchmarks/baxter_press.py [--set baxter.press_force=8] [--time-step 0.004]
"""

import argparse

import numpy as np
from calibration import print_calibration

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import load_config
from apprentice.systems.baxter.arm_planner import ARM_DOF
from apprentice.systems.task.task_model import GO_HOME, GO_LEFT, GO_RIGHT, optimal_plan

GOS = (GO_HOME, GO_LEFT, GO_RIGHT)


def sample_episode(station, driver) -> dict:
    """Arrays sampled at every plant step of one optimal episode: time, action, the executor's
    step kind, the press force, the right arm's joint velocities and net torques."""
    plant, baxter = station.plant, station.physics.baxter
    executor, wiper = station.executor, station.wiper
    torque_port = plant.get_net_actuation_output_port(baxter)
    samples = {"time": [], "action": [], "kind": [], "force": [], "v": [], "torque": []}
    current = [-1]

    def monitor(root):
        s = executor.state(executor.GetMyContextFromRoot(root))
        kind = s.steps[s.index].kind if s.busy else ""
        plant_context = plant.GetMyContextFromRoot(root)
        samples["time"].append(root.get_time())
        samples["action"].append(current[0])
        samples["kind"].append(kind)
        samples["force"].append(
            wiper.GetOutputPort("press_force").Eval(wiper.GetMyContextFromRoot(root))[0]
        )
        samples["v"].append(plant.GetVelocities(plant_context, baxter)[:ARM_DOF].copy())
        samples["torque"].append(torque_port.Eval(plant_context)[:ARM_DOF].copy())

    driver.simulator.set_monitor(monitor)
    failures = []
    for action in optimal_plan():
        current[0] = action
        if not driver.execute(action):
            failures.append((action, driver.last_failure))
    driver.simulator.clear_monitor()
    out = {key: np.array(value) for key, value in samples.items()}
    out["failures"] = failures
    out["final"] = driver.task_state().is_final
    return out


def report(samples: dict, config) -> None:
    """Print the figures of the module's docstring from ``sample_episode``'s arrays."""
    time, kind, force = samples["time"], samples["kind"], samples["force"]
    dt = np.diff(time)
    step = float(np.median(dt))
    # Accelerations and torque jumps between consecutive plant steps only (the driver's
    # RESET and the suction's terminations may sample one instant twice).
    consecutive = np.abs(dt - step) < 1e-9
    acceleration = np.diff(samples["v"], axis=0) / step
    jump = np.abs(np.diff(samples["torque"], axis=0))
    stroke = kind == "stroke"
    in_go = np.isin(samples["action"], GOS) & (kind == "joints")
    pairs_stroke = consecutive & stroke[1:] & stroke[:-1]
    pairs_go = consecutive & in_go[1:] & in_go[:-1]
    f = force[stroke]
    print(
        f"episode: final {samples['final']}, failures {samples['failures'] or 'none'}; "
        f"plant step {1000 * step:.0f} ms, press_force {config.press_force:g} N, "
        f"wipe_force {config.wipe_force:g} N"
    )
    print(
        f"strokes: {f.size} samples; normal force mean {f.mean():.2f} N, std {f.std():.2f} N "
        f"({100 * f.std() / f.mean():.0f} % of the mean; goal <= 25 %), min {f.min():.2f} N, "
        f"max {f.max():.2f} N; below wipe_force in {100 * np.mean(f < config.wipe_force):.1f} "
        f"% of samples (goal <= 5 %); median step-to-step change "
        f"{np.median(np.abs(np.diff(f))):.3f} N"
    )
    p99_stroke = np.percentile(np.abs(acceleration[pairs_stroke]), 99, axis=0)
    p99_go = np.percentile(np.abs(acceleration[pairs_go]), 99, axis=0)
    ratio = p99_stroke / p99_go
    print(
        "joint accelerations, 99th percentile (rad/s^2), s0 s1 e0 e1 w0 w1 w2: strokes "
        + " ".join(f"{a:.2f}" for a in p99_stroke)
        + "; go "
        + " ".join(f"{a:.2f}" for a in p99_go)
        + f"; strokes / go at most {ratio.max():.2f} (goal <= 5)"
    )
    worst = jump[consecutive].max(axis=0)
    where = np.flatnonzero(consecutive)[np.argmax(jump[consecutive].max(axis=1))]
    print(
        "largest one-step torque change (N m), s0 s1 e0 e1 w0 w1 w2: "
        + " ".join(f"{j:.2f}" for j in worst)
        + f"; in the strokes at most {jump[pairs_stroke].max():.2f} (goal: none > 10 N m); "
        f"the largest at t = {time[where + 1]:.3f} s, action {samples['action'][where + 1]}, "
        f"step '{kind[where + 1]}'"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", action="append", default=[], help="a config override")
    args = parser.parse_args()
    print_calibration()
    config = load_config(overrides=args.set).baxter
    station = MakeBaxterStation(config)
    driver = BaxterDriver(station)
    report(sample_episode(station, driver), config)


if __name__ == "__main__":
    main()
