"""Table II measured on our speech path: WER and SER per microphone and placement.

For each microphone and placement the Table II corpus is every instruction sentence spoken
once by every voice (noise draw 0 of the speech pool). ``raw`` rates score the recogniser's top
hypothesis; the others score the sentence the phonetic post-processing picks (nothing heard
counts as an empty sentence). WER is jiwer's, over the whole corpus; SER is the fraction of
utterances whose sentence is not exactly the one spoken; ``class_error`` the fraction whose
action class is wrong or missing, which is what the learner suffers from.
"""

from __future__ import annotations

import csv
import dataclasses
import io
from pathlib import Path

import numpy as np

from apprentice.diagrams.speech_settings import SpeechSettings
from apprentice.models.paper_numbers import MICROPHONES, PLACEMENTS, TABLE_II
from apprentice.systems.atomic_file import write_atomically
from apprentice.systems.speech.speech_cache import SpeechCache, replay_table


@dataclasses.dataclass(frozen=True)
class Scores:
    utterances: int
    wer_raw: float
    ser_raw: float
    wer: float
    ser: float
    class_error: float


def score(
    references: list[str], top: list[str], picked: list[str], classes_ok: list[bool]
) -> Scores:
    """The six rates (fractions) of one corpus."""
    import jiwer

    def wer(hypotheses: list[str]) -> float:
        return float(jiwer.process_words(references, hypotheses).wer)

    return Scores(
        utterances=len(references),
        wer_raw=wer(top),
        ser_raw=float(np.mean([r != h for r, h in zip(references, top)])),
        wer=wer(picked),
        ser=float(np.mean([r != h for r, h in zip(references, picked)])),
        class_error=1.0 - float(np.mean(classes_ok)),
    )


def evaluate(
    settings: SpeechSettings,
    cache: SpeechCache,
    microphone: str,
    placement: str,
    voices: tuple[int, ...] | None = None,
) -> Scores:
    """Scores of one microphone and placement from the cache (draw 0; all voices unless
    ``voices`` lists the indices to keep)."""
    table = replay_table(
        cache,
        settings.instructions,
        settings.voices,
        settings.microphone_key(microphone, placement),
        1,
        settings.decoder.settings_key,
        settings.matcher,
    )
    references, top, picked, classes_ok = [], [], [], []
    for s, sentence in enumerate(settings.instructions.sentences):
        for v in voices if voices is not None else range(len(settings.voices)):
            hypotheses = table.hypotheses[s, v, 0]
            references.append(sentence)
            top.append(hypotheses[0] if hypotheses else "")
            heard = table.sentence[s, v, 0]
            picked.append(settings.instructions.sentences[heard] if heard >= 0 else "")
            classes_ok.append(bool(table.correct[s, v, 0]))
    return score(references, top, picked, classes_ok)


def write_table(rows: list[dict], path: Path) -> None:
    """The rows as CSV, written whole or not at all."""
    text = io.StringIO(newline="")
    writer = csv.DictWriter(text, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    write_atomically(path, text.getvalue())


def format_beside_paper(rows: list[dict]) -> str:
    """Our WER/SER (raw and after post-processing) beside Table II, in %."""
    lines = [
        f"{'microphone':<10} {'placement':<9} {'n':>4}  {'WER raw':>7} {'SER raw':>7}  "
        f"{'WER':>6} {'SER':>6} {'class':>6}   {'paper WER':>9} {'paper SER':>9}"
    ]
    for row in rows:
        paper_wer, paper_ser = TABLE_II[row["microphone"]][row["placement"]]
        lines.append(
            f"{row['microphone']:<10} {row['placement']:<9} {row['utterances']:>4}  "
            f"{100 * row['wer_raw']:>7.2f} {100 * row['ser_raw']:>7.2f}  {100 * row['wer']:>6.2f}"
            f" {100 * row['ser']:>6.2f} {100 * row['class_error']:>6.2f}   {paper_wer:>9.3f}"
            f" {paper_ser:>9.3f}"
        )
    return "\n".join(lines)


def plot(rows: list[dict], path: Path, title: str) -> None:
    """Bar chart: SER raw, SER after post-processing, and the paper's SER, per microphone."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    width = 0.27
    for axis, placement in zip(axes, PLACEMENTS):
        chosen = {r["microphone"]: r for r in rows if r["placement"] == placement}
        names = [m for m in MICROPHONES if m in chosen]
        x = np.arange(len(names))
        axis.bar(
            x - width,
            [100 * chosen[m]["ser_raw"] for m in names],
            width,
            label="ours, raw top hypothesis",
            color="#bbbbbb",
        )
        axis.bar(
            x,
            [100 * chosen[m]["ser"] for m in names],
            width,
            label="ours, after phonetic post-processing",
            color="#3a76af",
        )
        axis.bar(
            x + width,
            [TABLE_II[m][placement][1] for m in names],
            width,
            label="paper (Google cloud ASR)",
            color="#e08a2c",
        )
        axis.set_xticks(x, names)
        axis.set_title(f"placement: {placement}")
        axis.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("sentence error rate (%)")
    axes[0].legend(loc="upper left", fontsize=8)
    figure.suptitle(title)
    figure.tight_layout()
    image = io.BytesIO()
    figure.savefig(image, format="png", dpi=120)
    plt.close(figure)
    write_atomically(path, image.getvalue())
