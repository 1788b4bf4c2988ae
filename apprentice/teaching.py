"""A person teaches one robot live: the session loop of ``apprentice teach`` and what it keeps.

``TeachingSession`` builds the learning Diagram with ``teacher.kind: human`` (the learner, the
affordance predictor and the robot as in every experiment; a ``HumanTeacher`` in the teacher's
and the hearing's place), runs it until every episode is done or the person stops, and after
every finished action writes the run folder whole (each file atomically):

- ``advice.csv``: everything said, typed or clicked, one row each: time (s since the session
  began), episode, step (the action of the episode it was for), state, channel, said,
  understood (the class; empty if not understood), confidence, followed (yes/no), note;
- ``episodes.csv``: ``setup,run,episode,actions,reward`` as ``apprentice reproduce`` writes it
  (set-up ``teach``), finished episodes only;
- ``qtable.npz``: the learner's Q-table as ``reproduce``'s ``qtables.npz`` holds them, one
  (1, 46, 8) array under the key ``teach`` (``apprentice simulate --policy qtable --qtable
  DIR/qtable.npz --qtable-setup teach`` replays it);
- ``actions_per_episode.png``: actions per finished episode, with the advice followed and not
  followed in each;
- ``config.yaml`` and ``command.txt``: the resolved config and the owning command (``teach``),
  as every run folder has them (``apprentice.results.RunFolder``).

So a session stopped by Ctrl-C, the stop button or a crash keeps everything up to its last
finished action. The plot is redrawn at the end of each episode and when the session ends.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import typing
from pathlib import Path

import numpy as np

from apprentice.results import RunFolder, npz_bytes
from apprentice.sweep_summary import OPTIMUM
from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import UsageError

SETUP = "teach"
COMMAND = "teach"
"""The command that owns a teaching session's folder (its ``command.txt``)."""


@dataclasses.dataclass
class SessionResult:
    """What a session did: the finished episodes' action counts and why it ended."""

    episode_actions: np.ndarray
    advice: int
    followed: int
    ended: str  # "done" | "stopped" | "interrupted"
    out: Path


def advice_csv(records: typing.Sequence) -> str:
    """The advice records as CSV text (columns ``AdviceRecord.FIELDS``)."""
    from apprentice.systems.learning.human_teacher import AdviceRecord

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(AdviceRecord.FIELDS)
    for record in records:
        row = dataclasses.asdict(record)
        row["followed"] = "yes" if record.followed else "no"
        writer.writerow([row[field] for field in AdviceRecord.FIELDS])
    return buffer.getvalue()


def actions_plot_png(episode_actions: np.ndarray, records: typing.Sequence) -> bytes:
    """Actions per episode (log scale past 260) with the advice of each episode marked below:
    the instructions understood, followed and not followed."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    episodes = np.arange(1, len(episode_actions) + 1)
    followed = np.zeros(len(episode_actions), dtype=int)
    ignored = np.zeros(len(episode_actions), dtype=int)
    for record in records:
        if 1 <= record.episode <= len(episode_actions) and record.understood:
            (followed if record.followed else ignored)[record.episode - 1] += 1
    figure = Figure(figsize=(7.5, 5.0))
    top, bottom = figure.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1.4]})
    top.plot(episodes, episode_actions, "o-", color="tab:blue", label="actions")
    top.axhline(OPTIMUM, color="grey", ls="--", lw=1, label=f"optimum ({OPTIMUM})")
    top.set_ylabel("actions in the episode")
    if len(episode_actions) and episode_actions.max() > 20 * OPTIMUM:
        top.set_yscale("log")
    else:
        top.set_ylim(0, max(int(episode_actions.max(initial=OPTIMUM)) * 1.15, 16))
    top.legend(loc="best", fontsize=8)
    top.set_title("Teaching session: actions per episode and the person's advice")
    bottom.bar(episodes, followed, color="tab:green", label="followed")
    bottom.bar(episodes, ignored, bottom=followed, color="tab:red", label="not followed")
    bottom.set_ylabel("advice")
    bottom.set_xlabel("episode")
    bottom.xaxis.set_major_locator(MaxNLocator(integer=True))
    bottom.yaxis.set_major_locator(MaxNLocator(integer=True))
    bottom.legend(loc="best", fontsize=8)
    if len(episodes):
        bottom.set_xlim(0.4, len(episodes) + 0.6)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    return buffer.getvalue()


class TeachingSession:
    """One learning run taught by a person; ``run()`` steps it until done, stopped or Ctrl-C."""

    def __init__(
        self,
        config,
        out: str | Path,
        meshcat=None,
        channels=None,
        announce: typing.Callable[[str], None] = print,
    ):
        from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram
        from apprentice.diagrams.config import dump_config

        self.out = Path(out)
        if (self.out / "advice.csv").exists():
            raise UsageError(
                f"--out {str(out)!r} already holds a teaching session "
                "(advice.csv); choose another folder"
            )
        RunFolder(self.out, COMMAND).claim(dump_config(config))
        self.config = config
        self._announce = announce
        self.cleaning = MakeCleaningDiagram(
            config, SETUP, [0], meshcat=meshcat, human={"channels": channels, "announce": announce}
        )
        self.teacher = next(
            system
            for system in self.cleaning.diagram.GetSystems()
            if system.get_name() == "human_teacher"
        )
        self._written_sequence = -1
        self._plotted_episodes = -1

    def _write(self, state, plot: bool) -> None:
        from apprentice.experiment import episodes_csv

        finished = int(state.episode[0])
        actions = state.episode_actions[:, :finished]
        records = list(self.teacher.desk.records)
        write_atomically(self.out / "advice.csv", advice_csv(records))
        write_atomically(
            self.out / "episodes.csv",
            episodes_csv(
                {
                    SETUP: {
                        "runs": np.array([0]),
                        "episode_actions": actions,
                        "episode_rewards": state.episode_rewards[:, :finished],
                    }
                }
            ),
        )
        write_atomically(self.out / "qtable.npz", npz_bytes({SETUP: state.q.copy()}))
        if finished > max(self._plotted_episodes, 0):
            self._announce(f"episode {finished}: {int(actions[0, -1])} actions")
        if plot or finished != self._plotted_episodes:
            write_atomically(
                self.out / "actions_per_episode.png", actions_plot_png(actions[0], records)
            )
            self._plotted_episodes = finished

    def run(self) -> SessionResult:
        """Step until every episode is done, the person stops, or Ctrl-C; keep the results."""
        from pydrake.systems.analysis import Simulator

        from apprentice.diagrams.run_until import AdvanceUntilDone

        simulator = Simulator(self.cleaning.diagram)
        learner = self.cleaning.learner
        ended = "done"

        def done(context) -> bool:
            return bool(learner.learner_state(context).all_done()) or self.teacher.stopped

        def keep(context) -> None:
            state = learner.learner_state(context)
            if int(state.command_sequence[0]) != self._written_sequence:
                self._write(state, plot=False)
                self._written_sequence = int(state.command_sequence[0])

        try:
            AdvanceUntilDone(
                simulator,
                learner,
                done,
                self.cleaning.time_bound,
                on_step=keep,
                on_termination=self.cleaning.on_termination,
            )
            if self.teacher.stopped:
                ended = "stopped"
        except KeyboardInterrupt:
            ended = "interrupted"
        finally:
            self.teacher.desk.close()
        # The learner state of the last finished step (an event interrupted half-way leaves
        # the context as it was).
        state = learner.learner_state(learner.GetMyContextFromRoot(simulator.get_context()))
        self._write(state, plot=True)
        records = self.teacher.desk.records
        return SessionResult(
            episode_actions=state.episode_actions[0, : int(state.episode[0])].copy(),
            advice=sum(1 for record in records if record.understood),
            followed=sum(1 for record in records if record.followed),
            ended=ended,
            out=self.out,
        )
