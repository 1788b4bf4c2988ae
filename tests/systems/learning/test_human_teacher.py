"""The human teacher's core: the rule that binds advice to decisions, waiting, the records."""

import math

import pytest

from apprentice.systems.errors import UsageError
from apprentice.systems.learning.human_teacher import (
    CORRECTION_SECONDS,
    DEFAULT_PACE,
    GO_ON,
    PAUSE,
    RESUME,
    STOP,
    UNTIL_ADVISED,
    HumanAdvice,
    SimulatedClock,
    TeachingDesk,
    check_pace,
)
from apprentice.systems.task.task_model import (
    ACTIONS,
    DROP_CUP,
    GET_SPONGE,
    GO_HOME,
    GO_LEFT,
    GO_RIGHT,
    START,
)


class QueueChannel:
    """Hands out what the test scheduled, once the clock has reached its time."""

    name = "test"

    def __init__(self, clock):
        self.clock = clock
        self.scheduled = []

    def say(self, at, **kwargs):
        kwargs.setdefault("channel", "key")
        self.scheduled.append((at, kwargs))

    def poll(self, view):
        due = [item for item in self.scheduled if item[0] <= self.clock.now()]
        self.scheduled = [item for item in self.scheduled if item[0] > self.clock.now()]
        return [HumanAdvice(time=at, **kwargs) for at, kwargs in due]

    def close(self):
        pass


def make_desk(pace=DEFAULT_PACE, **kwargs):
    clock = SimulatedClock(100.0)
    channel = QueueChannel(clock)
    desk = TeachingDesk([channel], pace, clock=clock, **kwargs)
    return desk, channel, clock


def fates(desk):
    return {
        record.said: (record.fate, record.for_decision, record.applied_to)
        for record in desk.records
    }


def test_the_default_pace_lets_a_person_of_4_5_seconds_land():
    assert DEFAULT_PACE == 5.0
    desk, channel, clock = make_desk()
    desk.show(START, episode=1, step=2, takes_advice=True)
    channel.say(104.5, said="get sponge", action=GET_SPONGE, confidence=1.0)
    advice = desk.decide()
    assert advice.action == GET_SPONGE
    assert clock.now() == pytest.approx(104.5 + CORRECTION_SECONDS, abs=0.06)
    desk.acted(GET_SPONGE)
    (record,) = desk.records
    assert (record.fate, record.for_decision, record.applied_to) == ("followed", 1, 1)
    assert record.reaction_time == pytest.approx(4.5)


def test_waits_the_pace_when_nothing_is_said():
    desk, channel, clock = make_desk(pace=2.0)
    desk.show(START, episode=1, step=2, takes_advice=True)
    assert desk.decide() is None
    assert clock.now() == pytest.approx(102.0, abs=0.06)
    desk.acted(GO_LEFT)
    desk.outcome(0.0)
    (row,) = desk.log.decisions
    assert (row.decision, row.action, row.advice_applied, row.reward) == (1, "go left", "", 0.0)
    assert row.decided_at == pytest.approx(2.0, abs=0.06)


def test_a_quick_correction_replaces_the_first_advice_and_the_record_says_so():
    desk, channel, clock = make_desk()
    desk.show(START, episode=1, step=2, takes_advice=True)
    channel.say(101.0, said="go home", action=GO_HOME, confidence=0.9)
    channel.say(101.1, said="get the sponge", action=GET_SPONGE, confidence=0.8)
    assert desk.decide().action == GET_SPONGE
    desk.acted(GET_SPONGE)
    first, second = desk.records
    assert (first.fate, first.detail, first.applied_to) == ("replaced", "replaced by advice 2", "")
    assert (second.fate, second.applied_to) == ("followed", 1)


def test_late_advice_is_not_applied_to_a_decision_in_another_state():
    desk, channel, clock = make_desk(pace=3.0)
    desk.show(START, episode=1, step=2, takes_advice=True)
    assert desk.decide() is None  # the person is slower than the pace
    desk.acted(GO_LEFT)
    channel.say(104.0, said="get sponge", action=GET_SPONGE, confidence=1.0)
    clock.sleep(1.5)  # the robot acts; the advice comes meanwhile
    desk.poll_while_busy()
    desk.outcome(0.0)
    desk.show(3, episode=1, step=3, takes_advice=True)
    assert desk.decide() is None
    assert fates(desk) == {"get sponge": ("late", 1, "")}


def test_late_advice_counts_for_the_next_decision_in_the_same_state():
    desk, channel, clock = make_desk(pace=1.0)
    desk.show(START, episode=1, step=2, takes_advice=True)
    desk.decide()
    desk.acted(DROP_CUP)  # say it failed: the state stays
    channel.say(101.5, said="get sponge", action=GET_SPONGE, confidence=1.0)
    clock.sleep(1.0)
    desk.poll_while_busy()
    desk.show(START, episode=1, step=3, takes_advice=True)
    assert desk.decide().action == GET_SPONGE
    desk.acted(GET_SPONGE)
    (record,) = desk.records
    assert (record.fate, record.for_decision, record.applied_to) == ("followed", 1, 2)
    assert "same state" in record.detail


def test_advice_right_after_a_new_decision_is_for_the_one_before():
    desk, channel, clock = make_desk(pace=1.0)
    desk.show(START, episode=1, step=2, takes_advice=True)
    desk.decide()
    desk.acted(GO_LEFT)
    desk.show(3, episode=1, step=3, takes_advice=True)
    channel.say(clock.now() + 0.1, said="get sponge", action=GET_SPONGE, confidence=1.0)
    assert desk.decide() is None  # no one reacts to a state in 0.1 s
    assert fates(desk) == {"get sponge": ("late", 1, "")}


def test_advice_at_an_episodes_first_action_is_late():
    desk, channel, clock = make_desk()
    desk.show(START, episode=1, step=1, takes_advice=False)
    channel.say(clock.now() + 1.0, said="go right", action=GO_RIGHT, confidence=1.0)
    assert desk.decide() is None
    desk.acted(GO_LEFT)
    clock.sleep(2.0)
    desk.poll_while_busy()
    desk.show(3, episode=1, step=2, takes_advice=True)
    assert fates(desk) == {"go right": ("late", 1, "")}


def test_not_understood_and_refused_advice_do_not_end_the_wait():
    desk, channel, clock = make_desk(pace=1.0)
    desk.show(START, episode=1, step=2, takes_advice=True)
    channel.say(100.2, said="good job", reason="praise, not an instruction")
    channel.say(100.3, said="\ufffd", reason="not UTF-8 text", refused=True)
    assert desk.decide() is None
    assert clock.now() == pytest.approx(101.0, abs=0.06)
    assert [(r.fate, r.detail) for r in desk.records] == [
        ("not_understood", "praise, not an instruction"),
        ("refused", "not UTF-8 text"),
    ]


def test_advice_not_afforded_is_impossible_and_says_what_the_robot_did():
    desk, channel, clock = make_desk(pace=1.0)
    desk.show(START, episode=1, step=2, takes_advice=True)
    channel.say(100.5, said="drop the cup", action=DROP_CUP, confidence=0.7)
    desk.decide()
    desk.acted(GET_SPONGE)
    (record,) = desk.records
    assert record.fate == "impossible" and "the robot chose get sponge" in record.detail
    assert record.understood == ACTIONS[DROP_CUP] and record.confidence == 0.7


def test_pause_holds_the_decision_until_resume_and_stop_ends():
    desk, channel, clock = make_desk(pace=1.0)
    desk.show(START, episode=1, step=2, takes_advice=True)
    channel.say(100.1, said="p", control=PAUSE)
    channel.say(160.0, said="r", control=RESUME)
    assert desk.decide() is None
    assert clock.now() >= 161.0  # held for the whole pause, then the full pace
    desk.acted(GO_LEFT)
    desk.show(3, episode=1, step=3, takes_advice=True)
    channel.say(clock.now() + 0.2, said="q", control=STOP)
    desk.decide()
    assert desk.stopped
    assert [event for _, event, _ in desk.log.events] == ["start", "pause", "resume", "stop"]


def test_until_advised_waits_for_advice_or_go_on():
    desk, channel, clock = make_desk(pace="until advised")
    desk.show(START, episode=1, step=2, takes_advice=True)
    channel.say(1000.0, said="n", control=GO_ON)
    assert desk.decide() is None
    assert clock.now() == pytest.approx(1000.0, abs=0.06)
    desk.acted(GO_LEFT)
    desk.show(3, episode=1, step=3, takes_advice=True)
    channel.say(2000.0, said="get sponge", action=GET_SPONGE, confidence=1.0)
    assert desk.decide().action == GET_SPONGE


def test_until_advised_ends_the_session_when_every_channel_has_closed():
    desk, channel, clock = make_desk(pace="until advised")
    desk.show(START, episode=1, step=2, takes_advice=True)
    channel.say(105.0, said="", event="channel_closed", reason="the keyboard input ended")
    assert desk.decide() is None
    assert desk.stopped and clock.now() == pytest.approx(105.0, abs=0.15)
    assert [event for _, event, _ in desk.log.events][-2:] == ["channel_closed", "stop"]


def test_a_timed_pace_goes_on_unadvised_when_every_channel_has_closed():
    desk, channel, clock = make_desk(pace=2.0)
    desk.show(START, episode=1, step=2, takes_advice=True)
    channel.say(100.5, said="", event="channel_closed", reason="the keyboard input ended")
    assert desk.decide() is None
    assert not desk.stopped and clock.now() == pytest.approx(102.0, abs=0.06)


def test_the_session_waits_for_the_page_to_connect():
    desk, channel, clock = make_desk(waits_for_start=True)
    channel.say(130.0, channel="button", said="", event="page_connected", reason="a page")
    desk.wait_to_start()
    assert desk.started and clock.now() == pytest.approx(130.0, abs=0.06)
    assert [event for _, event, _ in desk.log.events] == ["page_connected", "start"]


@pytest.mark.parametrize("pace", [-1, 1e308, math.inf, math.nan, "soon", 601, True])
def test_a_pace_out_of_bounds_is_refused(pace):
    with pytest.raises(UsageError, match="pace"):
        check_pace(pace)


def test_a_pace_in_bounds_is_kept():
    assert check_pace("until_advised") == UNTIL_ADVISED
    assert check_pace("2.5") == 2.5 and check_pace(0) == 0.0 and check_pace(600) == 600.0
