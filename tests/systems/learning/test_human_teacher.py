"""The human teacher's core: waiting for the person, the busy rule, pause/stop, the records."""

import pytest

from apprentice.systems.errors import UsageError
from apprentice.systems.learning.human_teacher import PAUSE, RESUME, STOP, HumanAdvice, TeachingDesk
from apprentice.systems.task.task_model import ACTIONS, GET_SPONGE, GO_LEFT, GO_RIGHT, START


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now

    def sleep(self, seconds):
        self.now += max(seconds, 0.01)


class QueueChannel:
    """Hands out what the test queued, at the clock time it was scheduled for."""

    name = "test"

    def __init__(self, clock):
        self.clock = clock
        self.scheduled = []  # (time, HumanAdvice-kwargs)
        self.polls = []

    def say(self, at, **kwargs):
        self.scheduled.append((at, kwargs))

    def poll(self, state):
        self.polls.append(state)
        due = [item for item in self.scheduled if item[0] <= self.clock.now]
        self.scheduled = [item for item in self.scheduled if item[0] > self.clock.now]
        return [HumanAdvice(channel=self.name, time=at, **kwargs) for at, kwargs in due]

    def close(self):
        pass


def make_desk(pace=2.0):
    clock = FakeClock()
    channel = QueueChannel(clock)
    desk = TeachingDesk([channel], pace, clock=clock, sleep=clock.sleep)
    return desk, channel, clock


def test_waits_the_pace_when_nothing_is_said():
    desk, channel, clock = make_desk(pace=2.0)
    assert desk.decide(START, episode=1, step=2) is None
    assert clock.now == pytest.approx(102.0, abs=0.06)
    assert desk.records == []


def test_stops_waiting_as_soon_as_an_instruction_is_understood():
    desk, channel, clock = make_desk(pace=5.0)
    channel.say(100.5, said="clicked get sponge", action=GET_SPONGE, confidence=1.0)
    advice = desk.decide(START, episode=1, step=2)
    assert advice.action == GET_SPONGE
    assert clock.now < 101.0
    (record,) = desk.records
    assert (record.episode, record.step, record.understood) == (1, 2, "get sponge")
    assert record.state == "hand=home held=free cup=left table=both dirty"


def test_pace_zero_does_not_wait():
    desk, channel, clock = make_desk(pace=0.0)
    assert desk.decide(START, episode=1, step=2) is None
    assert clock.now == 100.0


def test_busy_advice_counts_for_the_next_decision_and_the_newest_wins():
    desk, channel, clock = make_desk(pace=1.0)
    channel.say(99.0, said="go left", action=GO_LEFT, confidence=0.9)
    channel.say(99.5, said="what time is it", reason="a question, not an instruction")
    channel.say(99.8, said="go right", action=GO_RIGHT, confidence=0.8)
    desk.poll_while_busy()
    advice = desk.decide(START, episode=1, step=2)
    assert advice.action == GO_RIGHT
    notes = {record.said: record.note for record in desk.records}
    assert notes["go left"] == "superseded by later advice"
    assert notes["what time is it"] == "not understood: a question, not an instruction"
    assert notes["go right"] == ""
    assert [record.said for record in desk.records] == ["go left", "what time is it", "go right"]


def test_not_understood_advice_does_not_end_the_wait():
    desk, channel, clock = make_desk(pace=1.0)
    channel.say(100.2, said="good job", reason="praise, not an instruction")
    assert desk.decide(START, episode=1, step=2) is None
    assert clock.now == pytest.approx(101.0, abs=0.06)
    assert desk.records[0].understood == "" and not desk.records[0].followed


def test_advice_at_an_episode_start_waits_for_the_next_decision_and_is_dropped_at_its_end():
    desk, channel, clock = make_desk(pace=0.0)
    channel.say(99.0, said="go left", action=GO_LEFT, confidence=1.0)
    desk.skip(START, episode=1, step=1, why="episode start")
    assert desk.records == []
    assert desk.decide(START, episode=1, step=2).action == GO_LEFT
    channel.say(clock.now, said="go right", action=GO_RIGHT, confidence=1.0)
    desk.skip(45, episode=1, step=14, why="dropped: the episode ended")
    assert desk.records[-1].note == "dropped: the episode ended"
    assert desk.decide(START, episode=2, step=2) is None


def test_followed_is_what_the_learner_commanded():
    desk, channel, clock = make_desk(pace=0.0)
    channel.say(99.0, said="go left", action=GO_LEFT, confidence=1.0)
    desk.decide(START, episode=1, step=2)
    desk.learner_acted(GO_LEFT)
    channel.say(clock.now, said="go right", action=GO_RIGHT, confidence=1.0)
    desk.decide(START, episode=1, step=3)
    desk.learner_acted(GET_SPONGE)
    assert [record.followed for record in desk.records] == [True, False]
    assert "not afforded" in desk.records[1].note


def test_pause_holds_the_decision_until_resume_and_stop_ends():
    desk, channel, clock = make_desk(pace=1.0)
    channel.say(100.1, said="clicked pause", control=PAUSE)
    channel.say(160.0, said="clicked resume", control=RESUME)
    assert desk.decide(START, episode=1, step=2) is None
    assert clock.now >= 161.0  # held for the whole pause, then the full pace
    assert not desk.paused
    channel.say(clock.now + 0.2, said="clicked stop", control=STOP)
    desk.decide(START, episode=1, step=3)
    assert desk.stopped
    assert clock.now < 162.0


def test_negative_pace_is_refused():
    with pytest.raises(UsageError, match="pace"):
        TeachingDesk([], -1.0)


def test_records_name_the_classes_by_their_names():
    desk, channel, clock = make_desk(pace=0.0)
    channel.say(99.0, said="clicked clean", action=7, confidence=1.0)
    desk.decide(START, episode=1, step=2)
    assert desk.records[0].understood == ACTIONS[7]
