"""``HumanTeacher``: a person advises the learner, in the artificial teacher's and hearing's place.

The system's output is the hearing's message, ``HeardInstruction`` on port "heard", so the
``Learner`` is unchanged: advice the learner hears about its current observation replaces its
own choice when it is afforded (Algorithm 1, lines 19-24). The person speaks through channels
(``advice_channels``, ``teaching_page``); a channel turns what the person did into a
``HumanAdvice``: the class understood (or ``NO_ACTION`` with a reason) and a confidence,
stamped with the time it was given.

Every action the robot takes is a decision with an id, shown to the person; the robot waits
``pace`` seconds (or until advised) for advice at every decision but an episode's first. The
``TeachingDesk`` binds each piece of advice to the decision on show when it was given, less
``PERCEPTION_SECONDS``, and gives it a fate (followed, impossible, replaced, late, not
understood, refused). What happens is kept by a ``SessionRecords`` (the session folder writes
it as CSV, ``apprentice.teaching``). The decisions, the pause/stop controls and the binding rule
in full are in docs/teaching.md (*The human teacher*).
"""

from __future__ import annotations

import collections
import dataclasses
import math
import time
import typing

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.errors import UsageError
from apprentice.systems.task.messages import (
    NO_ACTION,
    RESET,
    ActionCommand,
    HeardInstruction,
    Observation,
)
from apprentice.systems.task.task_model import ACTIONS, FINAL, OPTIMAL_ACTIONS, START, STATES

PAUSE, RESUME, STOP, GO_ON, START_SESSION = "pause", "resume", "stop", "go on", "start"
CONTROLS = (PAUSE, RESUME, STOP, GO_ON, START_SESSION)
UNTIL_ADVISED = "until_advised"
DEFAULT_PACE = 5.0
"""Seconds the robot waits for advice on a decision. Human reaction times, from the
keystroke-level model (Card, Moran and Newell, "The keystroke-level model for user performance
time with interactive systems", Communications of the ACM 23(7), 1980): mental preparation
M = 1.35 s, pointing with the mouse P = 1.1 s, a button press 0.2 s, so a considered click takes
about 2.65 s after the state is read; scripted persons here click 1.5-4.5 s after a state is
shown. 5 s lets the slowest of them (4.5 s) still land, with half a second to spare."""
MAX_PACE = 600.0
"""The longest wait a pace may ask (10 minutes); use ``until_advised`` to wait for ever."""
CORRECTION_SECONDS = 0.5
"""How long the robot still listens after a click or key press, for a correction (two key
presses of the keystroke-level model). A typed line or an utterance takes seconds to give, so
the robot does not wait for a correction of one."""
CORRECTED_CHANNELS = ("button", "key", "scripted")
PERCEPTION_SECONDS = 0.25
"""No person reacts to a state sooner than this after it is shown (the Model Human
Processor's perceive-decide-move cycle, 100 + 70 + 70 ms: Card, Moran and Newell, The
Psychology of Human-Computer Interaction, 1983): advice that comes sooner after a decision is
shown is for the one before. A channel with ``reaction_floor = 0`` (a program) is exempt."""
POLL_SECONDS = 0.05
"""How often the channels are polled while the teacher waits."""
FATES = ("followed", "impossible", "refused", "not_understood", "late", "replaced")


def check_pace(pace) -> float | str:
    """``pace`` as the desk uses it: seconds in [0, ``MAX_PACE``] or ``UNTIL_ADVISED``."""
    if isinstance(pace, str):
        text = pace.strip().lower().replace("-", "_").replace(" ", "_")
        if text == UNTIL_ADVISED:
            return UNTIL_ADVISED
        try:
            pace = float(text)
        except ValueError:
            pace = math.nan
    if isinstance(pace, bool) or not isinstance(pace, (int, float)) or not 0 <= pace <= MAX_PACE:
        raise UsageError(
            f"pace = {pace!r} is invalid: give the seconds the robot waits for advice on each "
            f"decision, from 0 (no waiting) to {MAX_PACE:g}, or {UNTIL_ADVISED!r}"
        )
    return float(pace)


class WallClock:
    """The clock of a live session: monotonic seconds, and real sleeping."""

    now = staticmethod(time.monotonic)
    sleep = staticmethod(time.sleep)


class SimulatedClock:
    """A clock whose ``sleep`` only advances its time: a session with scripted persons runs at
    full speed with every wait and reaction time as a live one would have them."""

    def __init__(self, start: float = 0.0):
        self.time = float(start)

    def now(self) -> float:
        return self.time

    def sleep(self, seconds: float) -> None:
        self.time += max(float(seconds), 1e-3)


@dataclasses.dataclass(frozen=True)
class HumanAdvice:
    """One thing a channel reports: advice (``action`` a class, or ``NO_ACTION`` with
    ``reason``; ``refused`` when the input itself was refused before understanding), a control
    (``control`` one of ``CONTROLS``), or a notice that is not advice (``event``:
    ``page_connected`` or ``channel_error``, with ``reason``). ``channel`` is how it came:
    button, key, typed, voice, microphone or scripted. ``time`` is when it was given (the
    desk's clock)."""

    channel: str
    said: str
    action: int = NO_ACTION
    confidence: float = 0.0
    reason: str = ""
    refused: bool = False
    control: str = ""
    event: str = ""
    nbest: tuple[str, ...] = ()
    audio: bytes = b""
    time: float = dataclasses.field(default_factory=time.monotonic)


@dataclasses.dataclass(frozen=True)
class DeskView:
    """What a channel may know when polled: the decision on show (0 before the first), its
    state, when it was shown (clock time), whether it is open for advice (``waiting``: shown,
    not yet taken, and not an episode's first action), and the time."""

    decision: int
    state: int
    shown_at: float
    waiting: bool
    now: float


class AdviceChannel(typing.Protocol):
    """Where a person's advice comes from. ``poll`` returns what arrived since the last call,
    without blocking. A channel with a ``show(status)`` method is also a display."""

    name: str

    def poll(self, view: DeskView) -> list[HumanAdvice]: ...

    def close(self) -> None: ...


@dataclasses.dataclass
class DecisionRecord:
    """One row of ``decisions.csv``: a decision the robot took (times in s since the start)."""

    decision: int
    episode: int
    step: int  # the action of the episode (1-based)
    state: int
    shown_at: float
    decided_at: float | None = None
    action: str = ""
    explored: int | str = ""
    advice_applied: int | str = ""
    reward: float | str = ""

    FIELDS: typing.ClassVar[tuple[str, ...]] = (
        "decision",
        "episode",
        "step",
        "state",
        "shown_at",
        "decided_at",
        "action",
        "explored",
        "advice_applied",
        "reward",
    )


@dataclasses.dataclass
class AdviceRecord:
    """One row of ``advice.csv``: a piece of advice, the decision on show when it came, the
    decision it was applied to, and its fate (``FATES``; ``detail`` says why)."""

    advice: int
    arrived_at: float
    channel: str
    said: str
    nbest: str
    understood: str
    confidence: float | str
    for_decision: int | str
    applied_to: int | str = ""
    fate: str = ""
    reaction_time: float | str = ""
    detail: str = ""
    action: int = dataclasses.field(default=NO_ACTION, repr=False)
    audio: bytes = dataclasses.field(default=b"", repr=False)

    FIELDS: typing.ClassVar[tuple[str, ...]] = (
        "advice",
        "arrived_at",
        "channel",
        "said",
        "nbest",
        "understood",
        "confidence",
        "for_decision",
        "applied_to",
        "fate",
        "reaction_time",
        "detail",
    )

    @property
    def followed(self) -> bool:
        return self.fate == "followed"

    def describe(self) -> str:
        """One line for the person: what was said, understood as what, and what came of it."""
        understood = (
            f" -> {self.understood} {float(self.confidence):.2f}" if self.understood else ""
        )
        fate = {
            "followed": f"followed at decision {self.applied_to}",
            "impossible": f"not possible in this state (decision {self.applied_to})",
            "refused": "refused",
            "not_understood": "not understood",
            "late": "late",
            "replaced": "replaced",
        }.get(self.fate, self.fate)
        detail = f" ({self.detail})" if self.detail else ""
        return f"advice {self.advice} [{self.channel}] {self.said!r}{understood}: {fate}{detail}"


class SessionRecords:
    """What a session did, kept in memory (tests, the final summary); ``apprentice.teaching``
    subclasses it to write each row to the session folder as it comes."""

    def __init__(self):
        self.decisions: list[DecisionRecord] = []
        self.advice: list[AdviceRecord] = []
        self.events: list[tuple[float, str, str]] = []

    def decision(self, record: DecisionRecord) -> None:
        self.decisions.append(record)

    def advice_done(self, record: AdviceRecord) -> None:
        """``record``'s fate is known (its ``audio``, the WAV heard if any, is dropped next)."""
        self.advice.append(record)

    def event(self, at: float, event: str, detail: str = "") -> None:
        self.events.append((at, event, detail))


class TeachingDesk:
    """The plain core of the human teacher: collects what the channels report, binds advice to
    decisions by the rule of the module docstring, waits for the person, keeps the records.
    One robot, one run."""

    def __init__(
        self,
        channels: typing.Sequence[AdviceChannel],
        pace: float | str,
        announce: typing.Callable[[str], None] | None = None,
        clock=None,
        records: SessionRecords | None = None,
        waits_for_start: bool = False,
        correction: float = CORRECTION_SECONDS,
    ):
        self.pace = check_pace(pace)
        self.channels = list(channels)
        self.clock = clock or WallClock()
        self.log = records if records is not None else SessionRecords()
        self.correction = float(correction)
        self.origin = self.clock.now()
        self.started = not waits_for_start
        self.paused = False
        self.stopped = False
        self._announce = announce or (lambda text: None)
        self._displays = [channel for channel in self.channels if hasattr(channel, "show")]
        self._next_advice = 1
        self._next_decision = 1
        self._shown: DecisionRecord | None = None
        self._recent: collections.deque[DecisionRecord] = collections.deque(maxlen=16)
        self._candidate: AdviceRecord | None = None
        self._late: list[AdviceRecord] = []
        self._applied: AdviceRecord | None = None
        self._go_on = False
        self._closed_channels = 0
        self._open = False
        self._waiting = False
        self._deadline: float | None = None
        self._phase = "not started" if waits_for_start else "starting"
        self._last_action = ""
        self._fates: collections.deque[str] = collections.deque(maxlen=8)
        if self.started:
            self._event("start", "at once")

    # -- time and output ---------------------------------------------------------------

    def seconds(self, at: float) -> float:
        """A clock time as seconds since the desk was made (3 decimals)."""
        return round(at - self.origin, 3)

    @property
    def records(self) -> list[AdviceRecord]:
        """The advice whose fate is known, in that order."""
        return self.log.advice

    def _event(self, event: str, detail: str = "") -> None:
        self.log.event(self.seconds(self.clock.now()), event, detail)

    def status(self) -> dict:
        """What the page shows: the decision on show, what the robot does, the countdown, the
        newest fates."""
        shown = self._shown
        remaining = None
        if self._waiting and self._deadline is not None and not self.paused:
            remaining = round(max(self._deadline - self.clock.now(), 0.0), 2)
        if self.stopped:
            phase = "stopped"
        elif self.paused:
            phase = "paused: press resume"
        else:
            phase = self._phase
        return {
            "decision": shown.decision if shown else 0,
            "episode": shown.episode if shown else 0,
            "step": shown.step if shown else 0,
            "state": STATES[shown.state].describe() if shown else "",
            "phase": phase,
            "waiting": self._waiting and not self.paused,
            "remaining": remaining,
            "pace": self.pace,
            "last_action": self._last_action,
            "advice": list(self._fates),
            "started": self.started,
        }

    def _display(self) -> None:
        if self._displays:
            status = self.status()
            for display in self._displays:
                display.show(status)

    def _done(self, record: AdviceRecord) -> None:
        """The fate of ``record`` is known: keep it, and show it on the page and terminal."""
        assert record.fate in FATES, record.fate
        self.log.advice_done(record)
        record.audio = b""
        line = record.describe()
        self._fates.appendleft(line)
        self._announce(line)

    # -- what the channels report --------------------------------------------------------

    def _view(self) -> DeskView:
        shown = self._shown
        return DeskView(
            decision=shown.decision if shown else 0,
            state=shown.state if shown else START,
            shown_at=shown.shown_at + self.origin if shown else self.origin,
            waiting=self._open,
            now=self.clock.now(),
        )

    def _collect(self) -> None:
        view = self._view()
        for channel in self.channels:
            floor = getattr(channel, "reaction_floor", PERCEPTION_SECONDS)
            for advice in channel.poll(view):
                if advice.event:
                    self._notice(advice)
                elif advice.control:
                    self._control(advice)
                else:
                    self._arrive(advice, floor)

    def _notice(self, advice: HumanAdvice) -> None:
        self._event(advice.event, f"{advice.channel}: {advice.reason}".strip(": "))
        self._announce(f"{advice.channel}: {advice.reason or advice.event}")
        if advice.event == "page_connected" and not self.started:
            self._start(f"page connected ({advice.channel})")
        if advice.event == "channel_closed":
            self._closed_channels += 1
            self._stop_if_no_one_can_go_on()

    def _stop_if_no_one_can_go_on(self) -> None:
        """Every channel has closed (piped keyboard input ended) while the robot can only go
        on by someone's word (waiting for the start, or a pace of "until advised"): nobody can
        ever move it again, so the session ends, its records kept."""
        waits_for_word = not self.started or self.pace == UNTIL_ADVISED
        if self._closed_channels >= len(self.channels) and waits_for_word and not self.stopped:
            self.stopped = True
            why = "every channel has closed and the robot waits for a word"
            self._event("stop", why)
            self._announce(f"stop: {why}; the session ends")

    def _start(self, why: str) -> None:
        self.started = True
        self._phase = "starting"
        self._event("start", why)
        self._announce(f"the session starts: {why}")
        self._display()

    def _control(self, advice: HumanAdvice) -> None:
        control = advice.control
        if control == STOP and not self.stopped:
            self.stopped = True
            self._event("stop", advice.channel)
            self._announce(f"stop ({advice.channel}): the session ends")
        elif control == PAUSE and not self.paused:
            self.paused = True
            self._event("pause", advice.channel)
            self._announce(f"paused ({advice.channel}): resume to go on")
        elif control == RESUME and self.paused:
            self.paused = False
            if self._deadline is not None:  # the countdown starts afresh
                self._deadline = self.clock.now() + float(self.pace)
            self._event("resume", advice.channel)
            self._announce(f"resumed ({advice.channel})")
        elif control == START_SESSION and not self.started:
            self._start(f"start ({advice.channel})")
            return
        elif control == GO_ON and self._waiting:
            self._go_on = True
            self._event("go_on", advice.channel)
        else:
            return
        self._display()

    def _decision_at(self, at: float) -> DecisionRecord | None:
        """The decision advice given at clock time ``at`` is for: the newest shown at or
        before it (``at`` is already less the reaction floor)."""
        seconds = self.seconds(at)
        for decision in reversed(self._recent):
            if decision.shown_at <= seconds:
                return decision
        return None

    def _arrive(self, advice: HumanAdvice, floor: float) -> None:
        shown = self._decision_at(advice.time - floor)
        record = AdviceRecord(
            advice=self._next_advice,
            arrived_at=self.seconds(advice.time),
            channel=advice.channel,
            said=advice.said,
            nbest="|".join(advice.nbest),
            understood=ACTIONS[advice.action] if advice.action >= 0 else "",
            confidence=round(float(advice.confidence), 4),
            for_decision=shown.decision if shown else "",
            reaction_time=round(self.seconds(advice.time) - shown.shown_at, 3) if shown else "",
            action=advice.action,
            audio=advice.audio,
        )
        self._next_advice += 1
        if advice.action < 0:
            record.fate = "refused" if advice.refused else "not_understood"
            record.detail = advice.reason
            self._done(record)
        elif shown is None:
            record.fate = "refused"
            record.detail = (
                "no decision was on show" if self.started else "the session had not started"
            )
            self._done(record)
        elif shown is self._shown and self._open:
            self._replace_candidate(record)
        elif shown is self._shown:
            self._late.append(record)  # the next decision's state decides (rule 3)
        else:
            record.fate = "late"
            record.detail = f"decision {shown.decision} was already taken"
            self._done(record)
        self._display()

    def _replace_candidate(self, record: AdviceRecord) -> None:
        if self._candidate is not None:
            old = self._candidate
            old.fate = "replaced"
            old.detail = f"replaced by advice {record.advice}"
            self._done(old)
        self._candidate = record

    # -- the decisions -------------------------------------------------------------------

    def wait_to_start(self) -> None:
        """Hold until the session has started (the page connected, or "start"), or stop."""
        announced = False
        while not self.started and not self.stopped:
            if not announced:
                self._announce("waiting for the teaching page to connect (or type start)")
                self._display()
                announced = True
            self._collect()
            if not self.started:
                self.clock.sleep(POLL_SECONDS)

    def poll_while_busy(self) -> None:
        """Collect what arrived while the robot acts (advice for a decision already taken)."""
        self._collect()

    def show(self, state: int, episode: int, step: int, takes_advice: bool) -> DecisionRecord:
        """A new decision, on show from now: the state the robot is in, action ``step`` of
        ``episode``. Late advice for the previous decision is settled here (rule 3)."""
        self._collect()
        previous = self._shown
        decision = DecisionRecord(
            decision=self._next_decision,
            episode=episode,
            step=step,
            state=state,
            shown_at=self.seconds(self.clock.now()),
        )
        self._next_decision += 1
        self._shown = decision
        self._recent.append(decision)
        self._settle_late(previous, decision if takes_advice else None)
        self._phase = "waiting for advice" if takes_advice else "the robot's own first action"
        self._open = takes_advice
        self._waiting = takes_advice and self.pace != 0
        self._deadline = None
        if self._waiting and self.pace != UNTIL_ADVISED:
            self._deadline = self.clock.now() + float(self.pace)
        wait = (
            f"waiting {self.pace:g} s for advice"
            if isinstance(self.pace, float)
            else "waiting until advised (go on: the robot decides alone)"
        )
        doing = (wait if self.pace != 0 else "not waiting") if takes_advice else "its own action"
        self._announce(
            f"decision {decision.decision} (episode {episode}, action {step}): "
            f"{STATES[state].describe()} | {doing}"
        )
        self._display()
        return decision

    def _settle_late(self, previous: DecisionRecord | None, new: DecisionRecord | None) -> None:
        late, self._late = self._late, []
        carries = (
            new is not None
            and previous is not None
            and previous.state == new.state
            and previous.episode == new.episode
        )
        for record in late:
            if carries:
                record.detail = (
                    f"late for decision {record.for_decision}; decision {new.decision} is in "
                    "the same state"
                )
                self._replace_candidate(record)
            else:
                record.fate = "late"
                record.detail = f"decision {record.for_decision} was already taken"
                self._done(record)

    def decide(self) -> HumanAdvice | None:
        """Wait for advice on the decision on show (see the module docstring); return the
        advice applied to it, or None. Holds however long a pause lasts."""
        decision = self._shown
        while not self.stopped:
            self._collect()
            if self.paused:
                self.clock.sleep(POLL_SECONDS)
                continue
            if not self._waiting or self._go_on:
                break
            now = self.clock.now()
            ends = self._deadline if self._deadline is not None else math.inf
            if self._candidate is not None:
                window = self.correction if self._candidate.channel in CORRECTED_CHANNELS else 0
                ends = min(ends, self._candidate.arrived_at + self.origin + window)
            if now >= ends:
                break
            self.clock.sleep(min(POLL_SECONDS, max(ends - now, 0.0)))
        self._go_on = False
        self._open = self._waiting = False
        decision.decided_at = self.seconds(self.clock.now())
        applied, self._candidate = self._candidate, None
        self._phase = "acting"
        if applied is None:
            self._display()
            return None
        applied.applied_to = decision.decision
        decision.advice_applied = applied.advice
        self._applied = applied
        self._display()
        return HumanAdvice(
            channel=applied.channel,
            said=applied.said,
            action=applied.action,
            confidence=float(applied.confidence),
        )

    def acted(self, action: int, explored: bool | None = None) -> None:
        """The learner's command for the decision on show: settles the applied advice's fate."""
        decision = self._shown
        if decision is None or decision.action:
            return
        followed = self._applied is not None and action == self._applied.action
        decision.action = ACTIONS[action] if action >= 0 else ("reset" if action == RESET else "")
        decision.explored = "" if explored is None else int(bool(explored) and not followed)
        self._last_action = decision.action
        if self._applied is not None:
            record, self._applied = self._applied, None
            if followed:
                record.fate = "followed"
            else:
                record.fate = "impossible"
                record.detail = f"not afforded in this state; the robot chose {decision.action}"
            self._done(record)
        self._display()

    def outcome(self, reward: float) -> None:
        """The reward after the decision on show: its row is complete."""
        decision = self._shown
        if decision is not None and decision.action and decision.reward == "":
            decision.reward = float(reward)
            self.log.decision(decision)

    def episode_ended(self, episode: int, why: str) -> None:
        """No decision follows in this episode (the table is clean, or the episode was cut)."""
        self._collect()
        self._settle_late(self._shown, None)
        self._phase = f"episode {episode} {why}"
        self._event("episode_end", f"episode {episode} {why}")
        self._display()

    def close(self) -> None:
        """Settle what is still open (the last decision's row, late advice) and close the
        channels."""
        self._collect()
        self._settle_late(self._shown, None)
        if self._candidate is not None:
            record, self._candidate = self._candidate, None
            record.fate = "late"
            record.detail = "the session ended before the robot took it"
            self._done(record)
        decision = self._shown
        if decision is not None and decision.action and decision.reward == "":
            self.log.decision(decision)
        self._phase = "ended"
        self._display()
        for channel in self.channels:
            channel.close()


def explore_flags(keys: np.ndarray, epsilon: float) -> typing.Callable[[int], bool]:
    """Whether the learner of run key ``keys[0]`` explored at the observation ``step`` (its
    epsilon-greedy draw; see ``learning_rules.epsilon_greedy``)."""
    from apprentice.systems.learning.learning_rules import STREAM_EXPLORE
    from apprentice.systems.task import counter_rng

    keys = np.asarray(keys[:1], dtype=np.uint64)

    def explored(step: int) -> bool:
        draw = counter_rng.uniform_streams(keys, np.array([step]), (STREAM_EXPLORE,))
        return bool(draw[0, 0] < epsilon)

    return explored


@dataclasses.dataclass
class _Progress:
    """The teacher's view of the run: the newest observation step handled, the command
    sequence seen, the episode and the action being decided, the step decided on."""

    heard: HeardInstruction
    observation: Observation
    last_step: int = -1
    command_sequence: int = 0
    episode: int = 1
    step: int = 1
    decision_step: int = -1

    def __deepcopy__(self, memo):
        return dataclasses.replace(self)


class HumanTeacher(LeafSystem):
    """Inputs "observation" (the robot's) and "command" (the learner's); outputs "heard" and
    "observation" (the robot's, once the teacher has dealt with it: connect the learner and the
    affordance predictor to it, so the robot is never decided on before the person had their
    say). ``max_actions``: the learner's episode limit (no decision is shown past it);
    ``explored``: the learner's exploration draw per observation step (for the records).
    """

    def __init__(
        self,
        desk: TeachingDesk,
        period: float,
        max_actions: int,
        explored: typing.Callable[[int], bool] | None = None,
    ):
        super().__init__()
        self.desk = desk
        self._max_actions = int(max_actions)
        self._explored = explored
        self._state = self.DeclareAbstractState(
            AbstractValue.Make(
                _Progress(
                    heard=HeardInstruction.silent(1), observation=Observation.initial(1, START)
                )
            )
        )
        self._observation = self.DeclareAbstractInputPort(
            "observation", AbstractValue.Make(Observation.initial(1, START))
        )
        self._command = self.DeclareAbstractInputPort(
            "command", AbstractValue.Make(ActionCommand.initial(1))
        )
        self.DeclareAbstractOutputPort(
            "heard",
            lambda: AbstractValue.Make(HeardInstruction.silent(1)),
            self._calc_heard,
            prerequisites_of_calc={self.abstract_state_ticket(self._state)},
        )
        self.DeclareAbstractOutputPort(
            "observation",
            lambda: AbstractValue.Make(Observation.initial(1, START)),
            self._calc_observation,
            prerequisites_of_calc={self.abstract_state_ticket(self._state)},
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, period / 4, self._listen)
        self.DeclarePeriodicPublishEvent(period, 3 * period / 4, self._after_decision)

    @property
    def stopped(self) -> bool:
        return self.desk.stopped

    def _acted(self, progress: _Progress, command: ActionCommand) -> None:
        action = int(command.action[0])
        explored = None
        if self._explored is not None and action >= 0:
            explored = self._explored(progress.decision_step)
        self.desk.acted(action, explored)

    def _listen(self, context, state) -> None:
        self.desk.wait_to_start()
        progress = dataclasses.replace(context.get_abstract_state(self._state).get_value())
        observation = self._observation.Eval(context)
        command = self._command.Eval(context)
        step = int(observation.step[0])
        if step <= progress.last_step:
            self.desk.poll_while_busy()
            return
        progress.last_step = step
        robot_state = int(observation.state[0])
        if int(command.sequence[0]) > progress.command_sequence:
            progress.command_sequence = int(command.sequence[0])
            self._acted(progress, command)
        self.desk.outcome(float(observation.reward[0]))
        reset = int(command.action[0]) == RESET or step == 0
        if reset and step > 0:
            progress.episode += 1
        if reset:
            progress.step = 1
        heard = HeardInstruction.silent(1)
        if bool(observation.terminated[0]) or robot_state == FINAL:
            self.desk.episode_ended(progress.episode, "finished: the table is clean")
        elif progress.step > self._max_actions:
            self.desk.episode_ended(progress.episode, f"cut at {self._max_actions} actions")
        else:
            self.desk.show(robot_state, progress.episode, progress.step, takes_advice=not reset)
            progress.decision_step = step
            advice = self.desk.decide()
            if advice is not None:
                heard = HeardInstruction(
                    action=np.array([advice.action]),
                    confidence=np.array([float(advice.confidence)]),
                    failure=np.zeros(1, dtype=np.int64),
                    correct=np.array([bool(OPTIMAL_ACTIONS[robot_state, advice.action])]),
                    step=np.array([step]),
                )
            progress.step += 1
        progress.heard = heard
        progress.observation = observation
        state.get_mutable_abstract_state(self._state).set_value(progress)

    def _after_decision(self, context) -> None:
        """Settle the applied advice's fate as soon as the learner has decided."""
        progress = context.get_abstract_state(self._state).get_value()
        command = self._command.Eval(context)
        if int(command.sequence[0]) > progress.command_sequence:
            self._acted(progress, command)

    def _calc_observation(self, context, output) -> None:
        output.set_value(context.get_abstract_state(self._state).get_value().observation)

    def _calc_heard(self, context, output) -> None:
        output.set_value(context.get_abstract_state(self._state).get_value().heard)
