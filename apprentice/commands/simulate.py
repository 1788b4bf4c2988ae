"""``apprentice simulate``: episodes on one robot, the Baxter watched live in Meshcat.

Policies: ``learn`` (SARSA with the set-up's teacher, the full learning Diagram), ``optimal``
(the teacher's shortest-path policy) and ``qtable`` (the greedy policy of a Q-table saved by
``apprentice reproduce``). ``--html`` saves the Meshcat recording as a self-contained page;
``--out`` writes ``episodes.csv`` (as ``reproduce`` does) and the resolved ``config.yaml``.
A line of progress every few seconds (``episode_progress``) shows a long episode moving. At a
terminal, the Meshcat page stays served after the episodes until the user presses Enter or
Ctrl-C (``--no-wait``, or a stdin that is not a terminal, ends at once).
"""

import argparse
import sys
import time
import zipfile
import zlib
from pathlib import Path

import numpy as np

from apprentice.episode_progress import EpisodeProgress
from apprentice.graphviz import add_graphviz_argument
from apprentice.systems.errors import UsageError
from apprentice.systems.task.task_model import NUM_ACTIONS, NUM_STATES

POLICIES = ("learn", "optimal", "qtable")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from apprentice.commands.reproduce import add_config_arguments

    add_config_arguments(
        parser,
        "scenario YAML, e.g. scenarios/baxter.yaml (default: the built-in settings, which that "
        "file spells out)",
    )
    from apprentice.diagrams.config import ROBOTS

    parser.add_argument(
        "--robot", choices=ROBOTS, default="baxter", help="the robot (default baxter)"
    )
    parser.add_argument(
        "--policy",
        choices=POLICIES,
        default="optimal",
        help="learn (SARSA + teacher), optimal (the teacher's policy) or "
        "qtable (greedy on a saved Q-table); default optimal",
    )
    parser.add_argument(
        "--episodes",
        type=int,
        default=1,
        help="episodes to run (default 1; replaces the scenario's)",
    )
    parser.add_argument(
        "--max-actions",
        type=int,
        default=None,
        help="actions before an episode is cut short (default: the config's "
        "max_actions_per_episode)",
    )
    parser.add_argument("--seed", type=int, help="the one seed all randomness flows from")
    parser.add_argument(
        "--setup",
        default="irl_snowflake_1m",
        help="set-up whose teacher and hearing --policy learn uses (default irl_snowflake_1m)",
    )
    parser.add_argument(
        "--qtable",
        metavar="FILE",
        help="qtables.npz written by `apprentice reproduce` (--policy qtable)",
    )
    parser.add_argument(
        "--qtable-setup",
        default="irl_snowflake_1m",
        help="which set-up's Q-tables of the file (default irl_snowflake_1m)",
    )
    parser.add_argument("--qtable-run", type=int, default=0, help="which run's Q-table (default 0)")
    parser.add_argument("--html", metavar="FILE", help="save the Meshcat recording here")
    parser.add_argument("--out", metavar="DIR", help="write episodes.csv and config.yaml here")
    add_graphviz_argument(parser)
    parser.add_argument(
        "--no-viewer", action="store_true", help="no Meshcat (faster; --html needs the viewer)"
    )
    parser.add_argument(
        "--no-wait",
        action="store_true",
        help="end when the episodes end; by default, at a terminal, the Meshcat page stays "
        "until you press Enter or Ctrl-C",
    )
    parser.add_argument(
        "--realtime",
        action="store_true",
        help="pace the physics at real time, to watch it live (default: as fast as it runs)",
    )


def _config(args):
    from apprentice.diagrams.config import load_config

    overrides = list(args.overrides) + [
        f"robot={args.robot}",
        "runs=1",
        "runs_per_task=1",
        f"episodes={args.episodes}",
    ]
    if args.seed is not None:
        overrides.append(f"seed={args.seed}")
    if args.realtime:
        overrides.append("baxter.realtime_rate=1.0")
    if args.max_actions is not None:
        overrides.append(f"max_actions_per_episode={args.max_actions}")
    config = load_config(args.scenario, overrides)
    if args.policy == "learn":
        config.setups = [config.setup(args.setup)]
    return config


def _qtable_values(args) -> np.ndarray:
    """The chosen run's Q-table from ``--qtable``: a UsageError naming the file for anything
    but a finite, not all-zero float table of the shape `apprentice reproduce` saves."""
    if not args.qtable:
        raise UsageError(
            "--policy qtable needs --qtable FILE (the qtables.npz of a run "
            "folder of `apprentice reproduce`)"
        )
    path = Path(args.qtable)
    if not path.is_file():
        raise UsageError(
            f"--qtable {args.qtable!r} does not exist; run `apprentice reproduce` "
            "and give its qtables.npz"
        )
    try:
        if not zipfile.is_zipfile(path):
            raise ValueError("not an .npz archive, or a truncated one")
        _check_qtable_size(path)
        with np.load(path) as tables:
            if args.qtable_setup not in tables:
                raise UsageError(
                    f"--qtable-setup {args.qtable_setup!r} is not in {path}; it "
                    f"holds: {', '.join(tables.files) or 'nothing'}"
                )
            q = tables[args.qtable_setup]
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as error:
        raise UsageError(
            f"--qtable {path} cannot be read as the qtables.npz of `apprentice "
            f"reproduce` ({_first_line(error)}); give that file"
        ) from None
    where = f"{path}[{args.qtable_setup!r}]"
    if q.ndim != 3 or q.shape[1:] != (NUM_STATES, NUM_ACTIONS) or q.dtype.kind not in "fiu":
        raise UsageError(
            f"{where} is a {q.dtype} array of shape {q.shape}; Q-tables of "
            f"`apprentice reproduce` are numbers of shape (runs, {NUM_STATES}, "
            f"{NUM_ACTIONS})"
        )
    if not 0 <= args.qtable_run < len(q):
        raise UsageError(
            f"--qtable-run {args.qtable_run} is out of range: {path} holds "
            f"runs 0..{len(q) - 1} of {args.qtable_setup}"
        )
    values = q[args.qtable_run].astype(float)
    if not np.isfinite(values).all():
        raise UsageError(
            f"{where} run {args.qtable_run} holds NaN or infinite values; give "
            f"the Q-tables of a finished `apprentice reproduce` run"
        )
    if not values.any():
        raise UsageError(
            f"{where} run {args.qtable_run} is all zeros (a learner that never "
            f"learned): its greedy policy repeats one action and never cleans "
            f"the table; give the Q-tables of a finished run"
        )
    return values


QTABLE_LIMIT = 256 * 1024 * 1024
"""The largest Q-tables file read, and the largest table in it once unpacked (bytes): a
reproduce run's is 46 x 8 x 8 bytes per run and set-up (294 kB for 100 runs)."""


def _check_qtable_size(path: Path) -> None:
    """Refuse by size, before anything is read whole: the file, and each table unpacked."""
    with zipfile.ZipFile(path) as archive:
        largest = max((member.file_size for member in archive.infolist()), default=0)
    if max(path.stat().st_size, largest) > QTABLE_LIMIT:
        raise UsageError(
            f"--qtable {path} holds {max(path.stat().st_size, largest) / 2**20:.0f} MB, more "
            f"than the {QTABLE_LIMIT / 2**20:.0f} MB Q-tables can be; give the qtables.npz of "
            f"a run folder of `apprentice reproduce`"
        )


def _first_line(error: BaseException) -> str:
    lines = str(error).strip().splitlines()
    return lines[0] if lines else type(error).__name__


def _run_policy(config, values, meshcat, on_start):
    from apprentice.diagrams.policy_diagram import MakePolicyDiagram, SimulatePolicy

    policy = MakePolicyDiagram(config, values, meshcat)

    def done_so_far(context):
        record = policy.driver.episodes(context)
        return len(record.episode_actions) + 1, record.actions

    progress = EpisodeProgress(done_so_far, config.episodes)
    return SimulatePolicy(policy, on_start, on_step=progress)


def _run_learning(config, meshcat, on_start):
    from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone

    cleaning = MakeCleaningDiagram(config, config.setups[0].name, [0], meshcat=meshcat)
    on_start(cleaning.diagram)

    def done_so_far(context):
        state = cleaning.learner.learner_state(context)
        return int(state.episode[0]) + 1, int(state.actions_in_episode[0])

    state = SimulateUntilDone(cleaning, on_step=EpisodeProgress(done_so_far, config.episodes))
    return state.episode_actions, state.episode_rewards


def _keep_meshcat_open(meshcat, args, stdin=None) -> None:
    """Keep the Meshcat page served (this process serves it) until the user presses Enter or
    Ctrl-C, as Drake's examples do; not with ``--no-wait`` or when stdin is not a terminal
    (a script, a test), so those end at once."""
    stdin = stdin or sys.stdin
    if meshcat is None or args.no_wait or not stdin.isatty():
        return
    print(
        f"Meshcat stays at {meshcat.web_url()}: press Enter or Ctrl-C to end (--no-wait ends "
        "at once).",
        flush=True,
    )
    try:
        stdin.readline()
    except KeyboardInterrupt:
        print()


def run(args: argparse.Namespace) -> int:
    config = _config(args)
    from apprentice.size_plan import Block, check_fits

    check_fits(
        [Block(1, config.episodes, 1)],
        1,
        f"1 run x {config.episodes} episodes",
        remedy="use fewer --episodes",
    )
    if args.html and (args.robot != "baxter" or args.no_viewer):
        raise UsageError(
            "--html records the Meshcat scene: it needs --robot baxter and "
            "the viewer (drop --no-viewer)"
        )
    if args.policy == "qtable":
        values = _qtable_values(args)
    elif args.policy == "optimal":
        from apprentice.systems.learning.policy_driver import optimal_policy

        values = optimal_policy(np.random.default_rng(config.seed))
    if args.graphviz:
        from apprentice.graphviz import check_graphviz_target

        check_graphviz_target(args.graphviz, args.out)
    if args.out:
        # Claim the folder before any work: one holding another config's results is refused.
        from apprentice.diagrams.config import dump_config
        from apprentice.results import RunFolder

        RunFolder(args.out, "simulate").claim(dump_config(config))
    meshcat = None
    if args.robot == "baxter" and not args.no_viewer:
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()
        print(f"Meshcat: {meshcat.web_url()}", flush=True)
    station = []

    def on_start(diagram):
        if args.graphviz:
            from apprentice.graphviz import write_graphviz

            print(f"Diagram: {write_graphviz(diagram, args.graphviz)}")
        if config.robot == "baxter":
            station.append(diagram.GetSubsystemByName("baxter_station"))
            if args.html:
                station[0].recording.start()

    started = time.perf_counter()
    if args.policy == "learn":
        actions, rewards = _run_learning(config, meshcat, on_start)
    else:
        actions, rewards = _run_policy(config, values, meshcat, on_start)
    wall = time.perf_counter() - started
    label = args.setup if args.policy == "learn" else args.policy
    for episode, (count, reward) in enumerate(zip(actions[0], rewards[0]), start=1):
        print(f"episode {episode}: {int(count)} actions, reward {reward:g}")
    physics = f", {station[0].executor.latest_time:.1f} s simulated" if station else ""
    print(f"{len(actions[0])} episode(s) on the {config.robot} robot in {wall:.1f} s{physics}")
    if args.html:
        station[0].recording.save(args.html)
        print(f"recording: {args.html}")
    if args.out:
        from apprentice.experiment import episodes_csv
        from apprentice.systems.atomic_file import write_atomically

        out = Path(args.out)
        results = {
            label: {"runs": np.array([0]), "episode_actions": actions, "episode_rewards": rewards}
        }
        write_atomically(out / "episodes.csv", episodes_csv(results))
        print(f"results: {out / 'episodes.csv'}")
    _keep_meshcat_open(meshcat, args)
    return 0
