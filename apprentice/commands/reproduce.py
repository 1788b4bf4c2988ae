"""``apprentice reproduce``: the paper's Fig. 11 (RL against IRL) and its table."""

from __future__ import annotations

import argparse
import sys
import time

from apprentice.graphviz import add_graphviz_argument
from apprentice.systems.errors import UsageError

DEFAULT_OUT = "results/reproduce"


def add_config_arguments(
    parser: argparse.ArgumentParser,
    scenario_help: str = "scenario YAML (see scenarios/); default: the paper's set-ups",
) -> None:
    """``--scenario FILE`` and ``--set FIELD=VALUE``: every command that loads a config."""
    parser.add_argument("--scenario", metavar="FILE", help=scenario_help)
    parser.add_argument(
        "--set",
        metavar="FIELD=VALUE",
        action="append",
        default=[],
        dest="overrides",
        help="override one config field, e.g. --set learner.epsilon=0.1 "
        "(repeatable; applied after the scenario)",
    )


def add_experiment_arguments(parser: argparse.ArgumentParser) -> None:
    """The options every experiment command shares: scenario, overrides, size and seed."""
    add_config_arguments(parser)
    parser.add_argument("--runs", type=int, help="runs per set-up (default 100)")
    parser.add_argument("--episodes", type=int, help="episodes per run (default 100)")
    parser.add_argument("--seed", type=int, help="the one seed all randomness flows from")
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        help="processes of the local pool (default: all cores); results do not depend on it",
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_experiment_arguments(parser)
    parser.add_argument(
        "--setups",
        metavar="NAMES",
        help="comma-separated set-ups to run (default: all of the scenario's: "
        "rl, irl_pro1_1m, irl_snowflake_1m)",
    )
    parser.add_argument(
        "--out",
        default=DEFAULT_OUT,
        metavar="DIR",
        help=f"run folder (default {DEFAULT_OUT}); rerun with the same folder "
        "to finish a killed run",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_graphviz_argument(parser)


def resolve_config(args: argparse.Namespace):
    """The validated config of an experiment command: scenario, then --set, then options."""
    from apprentice.diagrams.config import load_config

    overrides = list(args.overrides)
    for field in ("runs", "episodes", "seed"):
        value = getattr(args, field)
        if value is not None:
            overrides.append(f"{field}={value}")
    config = load_config(args.scenario, overrides)
    if getattr(args, "setups", None) is not None:
        config.setups = [config.setup(name) for name in parse_setups(args.setups)]
    if config.hearing.mode == "speech":
        from apprentice.diagrams.speech_settings import check_speech_hearing

        check_speech_hearing(config)
    return config


def comma_separated(option: str, text: str, example: str, what: str = "entry") -> list[str]:
    """The entries of a comma-separated option, stripped; none, or an empty entry (``a,``,
    ``,a``, ``a,,b``: a comma too many), is a UsageError naming the option (``what``: what
    an entry is, for the message)."""
    names = [name.strip() for name in text.split(",")]
    if not any(names):
        raise UsageError(
            f"{option} {text!r} names no {what}; give comma-separated names such as {example}"
        )
    if not all(names):
        raise UsageError(
            f"{option} {text!r} has an empty entry (a comma too many); give comma-separated "
            f"names such as {example}"
        )
    return names


def parse_setups(text: str) -> list[str]:
    """``--setups a,b``: the names in order; none, an empty entry or one named twice is a
    UsageError."""
    names = comma_separated(
        "--setups", text, "rl,irl_pro1_1m (or leave --setups out for all)", "set-up"
    )
    twice = sorted({name for name in names if names.count(name) > 1})
    if twice:
        raise UsageError(
            f"--setups {text!r} names {', '.join(twice)} more than once; name each set-up once"
        )
    return names


def resolve_workers(args: argparse.Namespace) -> int:
    from apprentice.worker import default_workers

    if args.workers is None:
        return default_workers()
    if args.workers < 1:
        raise UsageError(f"--workers {args.workers} is invalid: give 1 or more processes")
    return args.workers


def write_setup_graphs(config, path: str) -> None:
    """``--graphviz``: the learning Diagram of each set-up (one run), as Drake draws it, all in
    one DOT file (one cluster per set-up when there are several)."""
    from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram
    from apprentice.graphviz import write_graphviz

    diagrams = {
        setup.name: MakeCleaningDiagram(config, setup.name, [0]).diagram for setup in config.setups
    }
    written = write_graphviz(diagrams, path)
    print(f"Diagram of {', '.join(diagrams)}: {written}")


def run(args: argparse.Namespace) -> int:
    config = resolve_config(args)
    workers = resolve_workers(args)
    from apprentice.experiment import prepare_reproduce, reproduce
    from apprentice.runner import TasksFailed
    from apprentice.summary import format_table

    if args.graphviz:
        from apprentice.graphviz import check_graphviz_target

        check_graphviz_target(args.graphviz, args.out)
    prepare_reproduce(config, args.out, workers)  # every refusal before anything is written
    if args.graphviz:
        write_setup_graphs(config, args.graphviz)
    started = time.perf_counter()
    try:
        summary, runs_now = reproduce(config, args.out, workers, progress=not args.quiet)
    except KeyboardInterrupt:
        from apprentice.results import interrupted_note

        raise KeyboardInterrupt(interrupted_note(args.out)) from None
    except TasksFailed as failed:
        print(
            f"apprentice reproduce: {failed}\nthe finished tasks are kept in {args.out}/; "
            f"rerun the same command to try the failed ones again",
            file=sys.stderr,
        )
        return 1
    print(format_table(summary))
    size = f"{config.runs} runs x {config.episodes} episodes per set-up"
    total = config.runs * len(config.setups)
    if runs_now == 0:
        done = f"{size}: every run was already done in {args.out}/ (none computed now)"
    else:
        kept = f" ({total - runs_now} were kept from before)" if runs_now < total else ""
        done = (
            f"{size}: {runs_now} of {total} runs computed now{kept} on {workers} worker(s) in "
            f"{time.perf_counter() - started:.1f} s"
        )
    print(
        f"\n{done}; results in {args.out}/ (fig11.png, episodes.csv, summary.json, "
        f"qtables.npz, config.yaml)"
    )
    return 0
