"""The teacher's sentences: load ``models/instructions.yaml`` and check it before anything runs.

The file maps each of the task's 8 action classes to the sentences that ask for it. A class
missing or unknown, a sentence listed twice, or a word that neither CMUdict nor the
letter-to-sound rules can pronounce is an error naming the class, sentence or word: a bad
sentence list would otherwise show up only as puzzling recognition errors much later.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

from apprentice.models import MODELS_DIR
from apprentice.systems.errors import ApprenticeError
from apprentice.systems.speech.pronunciation import pronounce
from apprentice.systems.task.task_model import ACTIONS
from apprentice.systems.yaml_file import read_yaml_file

DEFAULT_INSTRUCTIONS = MODELS_DIR / "instructions.yaml"


class InstructionsError(ApprenticeError, ValueError):
    """The sentence file is missing, malformed or inconsistent; the message names what and where."""


@dataclasses.dataclass(frozen=True)
class Instructions:
    """The sentences, flattened in file order, with their action class codes.

    ``sentences[i]`` asks for action ``classes[i]`` (an index into ``task_model.ACTIONS``);
    ``by_class[a]`` lists the sentence indices of action ``a``.
    """

    sentences: tuple[str, ...]
    classes: tuple[int, ...]
    source: str

    @functools.cached_property
    def by_class(self) -> tuple[tuple[int, ...], ...]:
        return tuple(
            tuple(i for i, c in enumerate(self.classes) if c == a) for a in range(len(ACTIONS))
        )

    @property
    def word_count(self) -> int:
        return sum(len(s.split()) for s in self.sentences)


def normalise(sentence: str) -> str:
    """Lower case, single spaces, no punctuation: the form sentences are compared in."""
    kept = "".join(ch if ch.isalnum() or ch in " '" else " " for ch in sentence.lower())
    return " ".join(kept.split())


def load_instructions(path: str | Path = DEFAULT_INSTRUCTIONS) -> Instructions:
    """Read and validate a sentence file; raise InstructionsError naming the problem."""
    return _load_cached(str(Path(path).resolve()))


@functools.lru_cache(maxsize=8)
def _load_cached(path: str) -> Instructions:
    data = read_yaml_file(path, InstructionsError, "instruction file")
    if not isinstance(data, dict):
        raise InstructionsError(f"{path}: expected a mapping of action class -> sentences")
    unknown = [name for name in data if name not in ACTIONS]
    if unknown:
        raise InstructionsError(
            f"{path}: unknown action class {unknown[0]!r}; the classes are: {', '.join(ACTIONS)}"
        )
    sentences: list[str] = []
    classes: list[int] = []
    seen: dict[str, str] = {}
    for code, action in enumerate(ACTIONS):
        listed = data.get(action)
        if not listed:
            raise InstructionsError(
                f"{path}: action class {action!r} is missing or has no "
                "sentences; give it at least one"
            )
        if not isinstance(listed, list) or not all(isinstance(s, str) for s in listed):
            raise InstructionsError(f"{path}: class {action!r} must be a list of sentences")
        for raw in listed:
            sentence = normalise(raw)
            if not sentence:
                raise InstructionsError(f"{path}: class {action!r} has an empty sentence")
            if sentence in seen:
                raise InstructionsError(
                    f"{path}: sentence {sentence!r} appears twice (in "
                    f"{seen[sentence]!r} and {action!r}); keep one"
                )
            for word in sentence.split():
                try:
                    pronounce(word)
                except ValueError:
                    raise InstructionsError(
                        f"{path}: no pronunciation for the word {word!r} in {sentence!r}; "
                        "spell numbers and symbols out as words"
                    ) from None
            seen[sentence] = action
            sentences.append(sentence)
            classes.append(code)
    return Instructions(sentences=tuple(sentences), classes=tuple(classes), source=path)
