"""The README's table ("What it gives"): its S_acc and I = L x C x S_acc columns are what the
code computes for the default config (S_acc read from the shipped speech cache, I from the
summary's formula), to the decimal the README reports; its "I, paper" column is the paper's."""

from pathlib import Path

import numpy as np
import pytest

from apprentice.diagrams.config import load_config
from apprentice.experiment import setup_sentence_accuracy
from apprentice.summary import summarise_setup

README = Path(__file__).resolve().parents[2] / "README.md"
ROWS = {"IRL, Pro1 at 1 m": "irl_pro1_1m", "IRL, Snowflake at 1 m": "irl_snowflake_1m"}


def readme_row(label: str) -> dict[str, str]:
    """The README table's row ``label`` by its column headers."""
    lines = README.read_text().splitlines()
    header = next(line for line in lines if line.startswith("| set-up |"))
    row = next(line for line in lines if line.startswith(f"| {label} |"))
    cells = [[cell.strip() for cell in line.strip("|").split("|")] for line in (header, row)]
    return dict(zip(*cells))


def _percent(value: float, decimals: int) -> str:
    return f"{100 * value:.{decimals}f} %"


@pytest.mark.parametrize("label", sorted(ROWS))
def test_the_readmes_sentence_accuracy_and_feedback_rate_are_computed(label):
    config = load_config()
    setup = config.setup(ROWS[label])
    row = readme_row(label)
    accuracy = setup_sentence_accuracy(config, setup.name)
    # The summary's formula column, from arrays that the formula does not read.
    arrays = {
        name: np.ones((1, 1))
        for name in (
            "episode_actions",
            "episode_rewards",
            "decisions",
            "advice_correct",
            "advice_heard",
            "advice_followed",
            "hearing_failures",
        )
    }
    summary = summarise_setup(config, setup, arrays, accuracy)
    assert _percent(summary["sentence_accuracy"], 1) == row["S_acc"]
    assert _percent(summary["interactive_feedback_rate_formula"], 1) == row["I = L x C x S_acc"]
    assert _percent(summary["interactive_feedback_rate_paper"], 2) == row["I, paper"]
