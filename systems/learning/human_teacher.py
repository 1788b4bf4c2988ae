"""``HumanTeacher``: a person advises the learner, in the artificial teacher's and hearing's place.

The system's output is the hearing's message, ``HeardInstruction`` on port "heard", so the
``Learner`` is unchanged: advice the learner hears about its current observation replaces its
own choice when it is afforded (Algorithm 1, lines 19-24). The person speaks through channels
(``advice_channels``): Meshcat buttons, a line typed in the terminal, WAV files appearing in a
folder, a microphone. A channel turns what the person did into a ``HumanAdvice``: the class
understood (or ``NO_ACTION`` with a reason when it was not an instruction) and a confidence.

Pacing. The learner decides at mid-period. At a quarter period the teacher looks at the
robot's observation; when it is fresh and the learner will take advice on it, the teacher waits
up to ``pace`` seconds of wall-clock time for advice (0: no waiting), and stops waiting as soon
as an instruction is understood. The teacher relays the observation it has dealt with on its
own "observation" output, and the learner and the affordance predictor read that one: a robot
whose observation changes at any instant (the Baxter station finishes an action when its
physics does) can then never be decided on before the person had their say about it.
"pause" holds the robot before its next decision until "resume"; "stop" ends the session
(``stopped`` becomes True and the owner of the Simulator stops stepping).

The rule for advice that comes while the robot is busy (executing, or while the learner
decides): it is kept and counts for the robot's next decision at which the learner takes
advice, in the same episode. Of several pieces of advice that count for one decision the
newest instruction understood wins; the earlier ones are logged as superseded. Advice that was
not understood is logged and changes nothing. The first action of an episode is the learner's
own (Algorithm 1 takes no advice for it), so advice waiting then counts for the episode's
second action; advice still waiting when an episode ends is logged as dropped.

Everything said, typed or clicked is kept in ``records`` (one ``AdviceRecord`` each), with
whether the learner followed it: the learner's next command equals the advised class exactly
when it followed the advice (it follows afforded advice, and it never chooses an action that is
not afforded).
"""

from __future__ import annotations

import dataclasses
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

PAUSE, RESUME, STOP = "pause", "resume", "stop"
CONTROLS = (PAUSE, RESUME, STOP)
POLL_SECONDS = 0.05
"""How often the channels are polled while the teacher waits."""


@dataclasses.dataclass(frozen=True)
class HumanAdvice:
    """One thing the person did: advice (``action`` a class, or ``NO_ACTION`` when nothing was
    understood, with ``reason``) or a control (``control`` one of pause, resume, stop)."""

    channel: str
    said: str
    action: int = NO_ACTION
    confidence: float = 0.0
    reason: str = ""
    control: str = ""
    time: float = dataclasses.field(default_factory=time.monotonic)


class AdviceChannel(typing.Protocol):
    """Where a person's advice comes from. ``poll`` returns what arrived since the last call
    without blocking; ``state`` is the state code the robot waits in (None while busy)."""

    name: str

    def poll(self, state: int | None) -> list[HumanAdvice]: ...

    def close(self) -> None: ...


@dataclasses.dataclass
class AdviceRecord:
    """One row of ``advice.csv``: what was said, about which decision, and what came of it."""

    time: float  # seconds since the session began
    episode: int  # 1-based
    step: int  # the action of the episode the advice was for (1-based)
    state: str  # the state the robot was in, described
    channel: str
    said: str
    understood: str  # the action class, or "" when not understood
    confidence: float
    followed: bool
    note: str = ""

    FIELDS: typing.ClassVar[tuple[str, ...]] = (
        "time",
        "episode",
        "step",
        "state",
        "channel",
        "said",
        "understood",
        "confidence",
        "followed",
        "note",
    )


class TeachingDesk:
    """The plain core of the human teacher: collects advice from the channels, applies the
    busy rule, waits for the person, and keeps the records. One robot, one run."""

    def __init__(
        self,
        channels: typing.Sequence[AdviceChannel],
        pace: float,
        announce: typing.Callable[[str], None] | None = None,
        clock: typing.Callable[[], float] = time.monotonic,
        sleep: typing.Callable[[float], None] = time.sleep,
    ):
        if pace < 0:
            raise UsageError(
                f"pace = {pace!r} is invalid: the robot waits at least 0 seconds "
                "for advice (0 = no waiting)"
            )
        self.channels = list(channels)
        self.pace = float(pace)
        self.records: list[AdviceRecord] = []
        self.paused = False
        self.stopped = False
        self.last_advice = ""
        self._announce = announce or (lambda text: None)
        self.on_control: typing.Callable[[], None] = lambda: None
        """Called after pause, resume or stop changed the desk (to redraw a status)."""
        self._clock = clock
        self._sleep = sleep
        self._started = clock()
        self._pending: list[HumanAdvice] = []
        self._awaiting: AdviceRecord | None = None
        self._awaiting_action = NO_ACTION

    def _collect(self, state: int | None) -> None:
        for channel in self.channels:
            for advice in channel.poll(state):
                if advice.control:
                    self._control(advice)
                else:
                    self._pending.append(advice)

    def _control(self, advice: HumanAdvice) -> None:
        if advice.control == STOP and not self.stopped:
            self.stopped = True
            self._announce(f"stop ({advice.channel}): the session ends")
        elif advice.control == PAUSE and not self.paused:
            self.paused = True
            self._announce(f"paused ({advice.channel}): resume to go on")
        elif advice.control == RESUME and self.paused:
            self.paused = False
            self._announce(f"resumed ({advice.channel})")
        else:
            return
        self.on_control()

    def _record(self, advice: HumanAdvice, decision: tuple, note: str = "") -> AdviceRecord:
        episode, step, state = decision
        record = AdviceRecord(
            time=round(advice.time - self._started, 3),
            episode=episode,
            step=step,
            state=STATES[state].describe(),
            channel=advice.channel,
            said=advice.said,
            understood=ACTIONS[advice.action] if advice.action >= 0 else "",
            confidence=round(float(advice.confidence), 4),
            followed=False,
            note=note or ("" if advice.action >= 0 else f"not understood: {advice.reason}"),
        )
        self.records.append(record)
        return record

    def poll_while_busy(self) -> None:
        """Collect what arrived while the robot was busy (it counts for the next decision)."""
        self._collect(None)

    def decide(self, state: int, episode: int, step: int) -> HumanAdvice | None:
        """The advice for the decision on action ``step`` of ``episode`` in ``state``: wait up to
        ``pace`` seconds (however long a pause lasts) and apply the busy rule."""
        self._collect(state)
        deadline = self._clock() + self.pace
        waiting_said = False
        while not self.stopped:
            if self.paused:
                self._sleep(POLL_SECONDS)
                self._collect(state)
                deadline = self._clock() + self.pace
                continue
            if any(advice.action >= 0 for advice in self._pending):
                break
            if self._clock() >= deadline:
                break
            if not waiting_said:
                self._announce(
                    f"episode {episode}, action {step}: {STATES[state].describe()}"
                    f" | waiting {self.pace:g} s for advice"
                )
                waiting_said = True
            self._sleep(min(POLL_SECONDS, max(deadline - self._clock(), 0.0)))
            self._collect(state)
        return self._take(state, episode, step)

    def _take(self, state: int, episode: int, step: int) -> HumanAdvice | None:
        decision = (episode, step, state)
        self._pending.sort(key=lambda advice: advice.time)
        understood = [advice for advice in self._pending if advice.action >= 0]
        chosen = understood[-1] if understood else None
        for advice in self._pending:
            if advice is chosen:
                continue
            note = "superseded by later advice" if advice.action >= 0 else ""
            self._record(advice, decision, note)
        self._pending = []
        if chosen is not None:
            self._awaiting = self._record(chosen, decision)
            self._awaiting_action = chosen.action
            self.last_advice = (
                f"{chosen.said} ({chosen.channel}) -> {ACTIONS[chosen.action]}"
                f" {chosen.confidence:.2f}"
            )
            self._announce(
                f"advice: {chosen.said!r} ({chosen.channel}) -> "
                f"{ACTIONS[chosen.action]}, confidence {chosen.confidence:.2f}"
            )
        return chosen

    def skip(self, state: int, episode: int, step: int, why: str) -> None:
        """A decision the learner takes no advice for: drop pending advice at an episode's end
        (``why`` = "dropped: ...") or keep it for the next decision (any other ``why``)."""
        self._collect(None)
        if why.startswith("dropped"):
            for advice in self._pending:
                self._record(advice, (episode, step, state), why)
            self._pending = []

    def learner_acted(self, action: int) -> None:
        """The learner's command for the decision the last advice was for."""
        if self._awaiting is not None:
            self._awaiting.followed = action == self._awaiting_action
            if action == RESET:
                self._awaiting.note = "the episode was cut at its action limit"
            elif not self._awaiting.followed:
                self._awaiting.note = "not afforded here: the learner chose its own action"
            self._awaiting = None

    def close(self) -> None:
        for channel in self.channels:
            channel.close()


@dataclasses.dataclass
class _Progress:
    """The teacher's view of the run: the newest observation step handled, the command
    sequence seen, the episode and the action being decided."""

    heard: HeardInstruction
    observation: Observation
    last_step: int = -1
    command_sequence: int = 0
    episode: int = 1
    step: int = 1
    last_action: str = ""

    def __deepcopy__(self, memo):
        return dataclasses.replace(self)


class HumanTeacher(LeafSystem):
    """Inputs "observation" (the robot's) and "command" (the learner's); outputs "heard" and
    "observation" (the robot's, once the teacher has dealt with it: connect the learner and the
    affordance predictor to it).

    ``status`` (optional) is called with the lines to show the person (e.g. a Meshcat text
    panel's ``SetText``) whenever something changes.
    """

    def __init__(
        self,
        desk: TeachingDesk,
        period: float,
        status: typing.Callable[[list[str]], None] | None = None,
    ):
        super().__init__()
        self.set_name("human_teacher")
        self.desk = desk
        self._status = status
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

    def _listen(self, context, state) -> None:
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
            self.desk.learner_acted(int(command.action[0]))
            progress.last_action = _describe_command(
                int(command.action[0]), bool(observation.succeeded[0])
            )
        reset = int(command.action[0]) == RESET or step == 0
        if reset and step > 0:
            progress.episode += 1
        if reset:
            progress.step = 1
        heard = HeardInstruction.silent(1)
        if bool(observation.terminated[0]) or robot_state == FINAL:
            self.desk.skip(
                robot_state, progress.episode, progress.step, "dropped: the episode ended"
            )
        elif reset:
            self.desk.skip(robot_state, progress.episode, progress.step, "episode start")
            progress.step = 2
        else:
            self.desk.on_control = lambda: self._show(progress, robot_state, waiting=True)
            if self.desk.pace > 0:
                self._show(progress, robot_state, waiting=True)
            advice = self.desk.decide(robot_state, progress.episode, progress.step)
            if advice is not None:
                heard = HeardInstruction(
                    action=np.array([advice.action]),
                    confidence=np.array([float(advice.confidence)]),
                    failure=np.zeros(1, dtype=np.int64),
                    correct=np.array([bool(OPTIMAL_ACTIONS[robot_state, advice.action])]),
                    step=np.array([step]),
                )
            self.desk.on_control = lambda: None
            progress.step += 1
        progress.heard = heard
        progress.observation = observation
        self._show(progress, robot_state, waiting=False)
        state.get_mutable_abstract_state(self._state).set_value(progress)

    def _after_decision(self, context) -> None:
        """Resolve whether the learner followed the last advice as soon as it has decided."""
        progress = context.get_abstract_state(self._state).get_value()
        command = self._command.Eval(context)
        if int(command.sequence[0]) > progress.command_sequence:
            self.desk.learner_acted(int(command.action[0]))

    def _show(self, progress: _Progress, robot_state: int, waiting: bool) -> None:
        if self._status is None:
            return
        if self.desk.stopped:
            doing = "stopped"
        elif self.desk.paused:
            doing = "paused: press resume"
        elif waiting and self.desk.pace > 0:
            doing = f"waiting {self.desk.pace:g} s for advice"
        else:
            doing = "acting"
        self._status(
            [
                f"episode {progress.episode}, action {progress.step}: {doing}",
                f"state: {STATES[robot_state].describe()}",
                f"last action: {progress.last_action or '-'}",
                f"last advice: {self.desk.last_advice or '-'}",
            ]
        )

    def _calc_observation(self, context, output) -> None:
        output.set_value(context.get_abstract_state(self._state).get_value().observation)

    def _calc_heard(self, context, output) -> None:
        output.set_value(context.get_abstract_state(self._state).get_value().heard)


def _describe_command(action: int, succeeded: bool) -> str:
    if action == RESET:
        return "new episode"
    if action < 0:
        return "-"
    return ACTIONS[action] + ("" if succeeded else " (failed)")
