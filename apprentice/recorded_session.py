"""A teaching session's records read back: ``load_session(folder)``.

Reads what ``apprentice teach --out DIR`` writes (``session.json``, ``decisions.csv``,
``advice.csv``; the columns are in the README's teaching section) into typed rows, and refuses,
in one line naming the file, the line and the column, a folder that is not a session or a
damaged row. ``apprentice replay`` and ``notebooks/05_teaching_session.ipynb`` read sessions
through it.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import typing
from pathlib import Path

from apprentice.systems.errors import UsageError
from apprentice.systems.learning.human_teacher import AdviceRecord, DecisionRecord
from apprentice.systems.task.task_model import ACTIONS, NUM_STATES

DECISION_COLUMNS = DecisionRecord.FIELDS
"""The decision columns, as the session writes them."""
ADVICE_COLUMNS = tuple(
    column for column in AdviceRecord.FIELDS if column not in ("nbest", "detail")
)
"""The advice columns read (the file has more: nbest, detail)."""


class NotASession(UsageError):
    """The folder is not a teaching session, or its records cannot be read."""


@dataclasses.dataclass(frozen=True)
class Decision:
    """One row of ``decisions.csv``."""

    decision: int
    episode: int
    step: int
    state: int
    shown_at: float
    decided_at: float
    action: int
    explored: bool
    advice_applied: int | None
    reward: float


@dataclasses.dataclass(frozen=True)
class Advice:
    """One row of ``advice.csv`` (the columns replay shows, and the reaction time)."""

    advice: int
    arrived_at: float
    channel: str
    said: str
    understood: str
    confidence: float | None
    for_decision: int | None
    applied_to: int | None
    fate: str
    reaction_time: float | None


@dataclasses.dataclass(frozen=True)
class RecordedSession:
    """A session's folder read back: ``session.json`` as a dict, and the rows in file order."""

    folder: Path
    session: dict
    decisions: tuple[Decision, ...]
    advice: tuple[Advice, ...]

    @property
    def robot(self) -> str:
        return str(self.session.get("robot", "symbolic"))


def _rows(path: Path, columns: typing.Sequence[str]) -> list[dict]:
    try:
        with path.open(newline="", encoding="utf-8") as file:
            reader = csv.DictReader(file)
            missing = [c for c in columns if c not in (reader.fieldnames or ())]
            if missing:
                raise NotASession(
                    f"{path} lacks the column(s) {', '.join(missing)}: it was not written by "
                    "apprentice teach"
                )
            return list(reader)
    except UnicodeDecodeError:
        raise NotASession(
            f"{path} is not UTF-8 text: it was not written by apprentice teach"
        ) from None


def _field(path: Path, line: int, column: str, text: str, parse):
    try:
        return parse(text)
    except (TypeError, ValueError):
        raise NotASession(
            f"{path}, line {line}: {column} = {text!r} cannot be read; the record is damaged"
        ) from None


def _optional_int(text: str) -> int | None:
    return int(text) if text.strip() else None


def _optional_float(text: str) -> float | None:
    return float(text) if text.strip() else None


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def _state(text: str) -> int:
    value = int(text)
    if not 0 <= value < NUM_STATES:
        raise ValueError(text)
    return value


def _action(text: str) -> int:
    return ACTIONS.index(text.strip())


def _flag(text: str) -> bool:
    if text.strip() not in ("0", "1"):
        raise ValueError(text)
    return text.strip() == "1"


def load_session(folder: str | Path) -> RecordedSession:
    """Read a session's records; raise ``NotASession`` (one line) for anything else."""
    folder = Path(folder)
    if not folder.is_dir():
        raise NotASession(f"{str(folder)!r} is not a folder: give a folder apprentice teach wrote")
    files = [name for name in ("session.json", "decisions.csv") if not (folder / name).is_file()]
    if files:
        raise NotASession(
            f"{str(folder)!r} is not a teaching session: it has no {' or '.join(files)} "
            "(give the --out folder of apprentice teach)"
        )
    try:
        session = json.loads((folder / "session.json").read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise NotASession(f"{folder / 'session.json'} is not valid JSON ({error})") from None
    if not isinstance(session, dict):
        raise NotASession(f"{folder / 'session.json'} does not hold a JSON object")
    path = folder / "decisions.csv"
    decisions = []
    for line, row in enumerate(_rows(path, DECISION_COLUMNS), start=2):

        def get(column, parse, row=row, line=line):
            return _field(path, line, column, row[column] or "", parse)

        decisions.append(
            Decision(
                decision=get("decision", int),
                episode=get("episode", int),
                step=get("step", int),
                state=get("state", _state),
                shown_at=get("shown_at", _finite),
                decided_at=get("decided_at", _finite),
                action=get("action", _action),
                explored=get("explored", _flag),
                advice_applied=get("advice_applied", _optional_int),
                reward=get("reward", _finite),
            )
        )
    advice = []
    path = folder / "advice.csv"
    if path.is_file():
        for line, row in enumerate(_rows(path, ADVICE_COLUMNS), start=2):

            def get(column, parse, row=row, line=line):
                return _field(path, line, column, row[column] or "", parse)

            advice.append(
                Advice(
                    advice=get("advice", int),
                    arrived_at=get("arrived_at", _finite),
                    channel=row["channel"] or "",
                    said=row["said"] or "",
                    understood=row["understood"] or "",
                    confidence=get("confidence", _optional_float),
                    for_decision=get("for_decision", _optional_int),
                    applied_to=get("applied_to", _optional_int),
                    fate=row["fate"] or "",
                    reaction_time=get("reaction_time", _optional_float),
                )
            )
    return RecordedSession(folder, session, tuple(decisions), tuple(advice))
