"""The README's learning-rule and Drake-tools examples run as written."""

import re
from pathlib import Path

import pytest

from apprentice.systems.learning.learning_rules import LEARNING_RULES

README = Path(__file__).resolve().parents[2] / "README.md"


def python_blocks(section: str) -> list[str]:
    """The ```python blocks of the README section that starts with the heading ``section``."""
    text = README.read_text()
    start = text.index(f"\n{section}\n")
    end = text.find("\n#", start + len(section) + 2)
    return re.findall(r"```python\n(.*?)```", text[start:end], flags=re.S)


@pytest.fixture
def rules_restored():
    before = dict(LEARNING_RULES)
    yield
    LEARNING_RULES.clear()
    LEARNING_RULES.update(before)


def test_a_rule_of_ones_own_as_the_readme_writes_it(rules_restored):
    from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
    from apprentice.diagrams.config import load_config

    (block,) = python_blocks("### Learning rules")
    exec(compile(block, "README", "exec"), {})
    config = load_config(
        overrides=["learner.algorithm=uniform_mean", "episodes=3", "hearing.mode=channel"]
    )
    cleaning = MakeCleaningDiagram(config, "rl", range(2))
    assert type(cleaning.learner.rule).__name__ == "UniformMean"
    assert SimulateUntilDone(cleaning).all_done()


def test_log_vector_output_as_the_readme_writes_it(capsys):
    (block,) = python_blocks("### Ports that check themselves, and Drake's tools")
    exec(compile(block, "README", "exec"), {})
    assert capsys.readouterr().out.split() == ["[3.", "3.]"]
