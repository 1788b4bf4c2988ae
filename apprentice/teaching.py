"""A person teaches one robot live: the session loop of ``apprentice teach`` and its records.

``TeachingSession`` builds the learning Diagram with ``teacher.kind: human`` (the learner, the
affordance predictor and the robot as in every experiment; a ``HumanTeacher`` in the teacher's
and the hearing's place), runs it until every episode is done or the person stops, and keeps
a study's records in its folder (``session.json``, ``decisions.csv``, ``advice.csv``,
``events.csv``, the heard WAV files, the Q-tables, and the run folder's usual files), each row
written and flushed as its event happens, so a killed session keeps everything up to its last
row and a tool can follow a session live. Times in the CSV files are seconds since the session
opened its folder (``started_at``), on a monotonic clock.

What each record holds is in docs/teaching.md (*The session and its records*); the README's
teaching section documents every column and the rule that binds advice to decisions.
"""

from __future__ import annotations

import csv
import dataclasses
import datetime
import hashlib
import io
import json
import re
import shutil
import subprocess
import typing
from pathlib import Path

import numpy as np

from apprentice.results import RunFolder, npz_bytes
from apprentice.sweep_summary import OPTIMUM
from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.errors import UsageError
from apprentice.systems.learning.human_teacher import (
    UNTIL_ADVISED,
    AdviceRecord,
    DecisionRecord,
    SessionRecords,
)

SETUP = "teach"
COMMAND = "teach"
"""The command that owns a teaching session's folder (its ``command.txt``)."""
QTABLE_BYTES = 46 * 8 * 8 + 128
"""The size of one ``qtables/episode_NNNN.npy``."""
DISK_SHARE = 0.8


@dataclasses.dataclass
class SessionResult:
    """What a session did: the finished episodes' action counts and why it ended."""

    episode_actions: np.ndarray
    advice: int
    followed: int
    ended: str  # "done" | "stopped" | "interrupted"
    out: Path
    records: SessionRecords


def actions_plot_png(
    episode_actions: np.ndarray,
    records: typing.Sequence[AdviceRecord],
    decisions: typing.Sequence[DecisionRecord],
) -> bytes:
    """Actions per episode (log scale past 260) with the advice applied in each episode
    marked below: followed, and not possible where it was applied."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    episode_of = {decision.decision: decision.episode for decision in decisions}
    episodes = np.arange(1, len(episode_actions) + 1)
    followed = np.zeros(len(episode_actions), dtype=int)
    ignored = np.zeros(len(episode_actions), dtype=int)
    for record in records:
        episode = episode_of.get(record.applied_to, 0)
        if 1 <= episode <= len(episode_actions):
            (followed if record.followed else ignored)[episode - 1] += 1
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
    bottom.bar(episodes, ignored, bottom=followed, color="tab:red", label="not possible")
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


class _CsvLog:
    """A CSV file written row by row, each row flushed to the file as it is written."""

    def __init__(self, path: Path, fields: typing.Sequence[str]):
        self._handle = open(path, "w", newline="", encoding="utf-8", errors="backslashreplace")
        self._writer = csv.writer(self._handle, lineterminator="\n")
        self._writer.writerow(fields)
        self._handle.flush()

    def row(self, values: typing.Sequence) -> None:
        self._writer.writerow(values)
        self._handle.flush()

    def close(self) -> None:
        self._handle.close()


def _safe_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]", "_", name)[:80] or "heard.wav"


class FolderRecords(SessionRecords):
    """``SessionRecords`` that also write each row to the session folder as it comes."""

    def __init__(self, out: Path):
        super().__init__()
        self.out = out
        (out / "heard").mkdir(exist_ok=True)
        (out / "qtables").mkdir(exist_ok=True)
        self._decisions = _CsvLog(out / "decisions.csv", DecisionRecord.FIELDS)
        self._advice = _CsvLog(out / "advice.csv", AdviceRecord.FIELDS)
        self._events = _CsvLog(out / "events.csv", ("at", "event", "detail"))
        self._open = True

    def decision(self, record: DecisionRecord) -> None:
        super().decision(record)
        self._decisions.row([getattr(record, field) for field in DecisionRecord.FIELDS])

    def advice_done(self, record: AdviceRecord) -> None:
        super().advice_done(record)
        if record.audio:
            name = _safe_name(record.said.split(":", 1)[0])
            (self.out / "heard" / f"advice_{record.advice:04d}_{name}").write_bytes(record.audio)
        self._advice.row([getattr(record, field) for field in AdviceRecord.FIELDS])

    def event(self, at: float, event: str, detail: str = "") -> None:
        super().event(at, event, detail)
        if self._open:
            self._events.row([at, event, detail])

    def close(self) -> None:
        if self._open:
            self._open = False
            for log in (self._decisions, self._advice, self._events):
                log.close()


def git_commit() -> str:
    """The git commit of the source tree this package runs from, or "" if unknown."""
    try:
        done = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=5,
        )
    except (OSError, subprocess.SubprocessError):
        return ""
    return done.stdout.strip() if done.returncode == 0 else ""


def check_size(config, out: Path) -> None:
    """Refuse, before any work, a session whose episodes cannot fit this machine's memory (the
    learner's records, ``size_plan``) or the disk (a Q-table per episode)."""
    from apprentice.size_plan import Block, check_fits

    episodes = int(config.episodes)
    what = f"a teaching session of {episodes} episodes"
    check_fits([Block(1, episodes, 1)], 1, what, remedy="use fewer --episodes")
    folder = out
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    try:
        free = shutil.disk_usage(folder).free
    except OSError:
        return
    need = episodes * QTABLE_BYTES
    if need > DISK_SHARE * free:
        raise UsageError(
            f"{what} would write about {need / 2**30:.1f} GiB of Q-tables "
            f"(qtables/, one per episode) but {folder} has {free / 2**30:.1f} GiB free: "
            "use fewer --episodes"
        )


class TeachingSession:
    """One learning run taught by a person; ``run()`` steps it until done, stopped or Ctrl-C.

    ``channels`` default to the config's (``MakeAdviceChannels``); ``clock`` (default the
    wall clock) may be a ``SimulatedClock`` for scripted persons; ``participant`` goes to
    session.json.
    """

    def __init__(
        self,
        config,
        out: str | Path,
        meshcat=None,
        channels=None,
        announce: typing.Callable[[str], None] = print,
        clock=None,
        participant: str = "",
    ):
        from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, setup_run_keys
        from apprentice.diagrams.config import dump_config
        from apprentice.diagrams.human_teaching import MakeAdviceChannels
        from apprentice.systems.learning.human_teacher import explore_flags

        self.out = Path(out)
        if (self.out / "advice.csv").exists():
            raise UsageError(
                f"--out {str(out)!r} already holds a teaching session "
                "(advice.csv); choose another folder"
            )
        check_size(config, self.out)
        config_text = dump_config(config)
        # The channels first: one that cannot listen (a microphone) leaves no folder behind.
        own_channels = channels is None
        if own_channels:
            channels = MakeAdviceChannels(config, meshcat)
        try:
            RunFolder(self.out, COMMAND).claim(config_text)
        except BaseException:
            if own_channels:
                for channel in channels:
                    channel.close()
            raise
        self.config = config
        self._announce = announce
        human = config.teacher.human
        pace = UNTIL_ADVISED if human.until_advised else float(human.pace)
        started = datetime.datetime.now().astimezone()
        write_atomically(
            self.out / "session.json",
            json.dumps(
                {
                    "participant": participant,
                    "started_at": started.isoformat(timespec="milliseconds"),
                    "software_version": _version(),
                    "git_commit": git_commit(),
                    "config_sha256": hashlib.sha256(config_text.encode()).hexdigest(),
                    "robot": config.robot,
                    "channels": list(human.channels),
                    "pace": pace,
                    "correction": float(human.correction),
                    "episodes": int(config.episodes),
                    "seed": int(config.seed),
                    "max_actions_per_episode": int(config.max_actions_per_episode),
                },
                indent=2,
            )
            + "\n",
        )
        self.records = FolderRecords(self.out)
        for channel in channels:
            if getattr(channel, "url", None):
                announce(f"Teaching page (open it to start): {channel.url}")
        keys = setup_run_keys(config, config.setup(SETUP), [0])
        self.cleaning = MakeCleaningDiagram(
            config,
            SETUP,
            [0],
            meshcat=meshcat,
            human={
                "channels": channels,
                "announce": announce,
                "clock": clock,
                "records": self.records,
                "explored": explore_flags(keys, config.learner.epsilon),
            },
        )
        self.teacher = self.cleaning.diagram.GetSubsystemByName("human_teacher")
        self._written_sequence = -1
        self._episodes_kept = 0

    def _write(self, state, plot: bool) -> None:
        from apprentice.experiment import episodes_csv

        finished = int(state.episode[0])
        actions = state.episode_actions[:, :finished]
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
        new_episode = finished > self._episodes_kept
        if new_episode:
            np.save(self.out / "qtables" / f"episode_{finished:04d}.npy", state.q[0])
            self._announce(f"episode {finished}: {int(actions[0, -1])} actions")
            self._episodes_kept = finished
        if plot or new_episode:
            write_atomically(
                self.out / "actions_per_episode.png",
                actions_plot_png(actions[0], self.records.advice, self.records.decisions),
            )

    def run(self) -> SessionResult:
        """Step until every episode is done, the person stops, or Ctrl-C; keep the results."""
        from pydrake.systems.analysis import Simulator

        from apprentice.diagrams.run_until import AdvanceUntilDone

        simulator = Simulator(self.cleaning.diagram)
        learner = self.cleaning.learner
        desk = self.teacher.desk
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
            self.records.event(desk.seconds(desk.clock.now()), "interrupt", "Ctrl-C")
        except Exception as error:
            self.records.event(desk.seconds(desk.clock.now()), "error", repr(error)[:500])
            raise
        finally:
            desk.close()
            self.records.event(desk.seconds(desk.clock.now()), "end", ended)
            self.records.close()
        # The learner state of the last finished step (an event interrupted half-way leaves
        # the context as it was).
        state = learner.learner_state(learner.GetMyContextFromRoot(simulator.get_context()))
        self._write(state, plot=True)
        advice = self.records.advice
        return SessionResult(
            episode_actions=state.episode_actions[0, : int(state.episode[0])].copy(),
            advice=sum(1 for record in advice if record.understood),
            followed=sum(1 for record in advice if record.followed),
            ended=ended,
            out=self.out,
            records=self.records,
        )


def _version() -> str:
    from apprentice import __version__

    return __version__
