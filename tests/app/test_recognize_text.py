"""``apprentice recognize --text``: one JSON line per typed text, refusals with their reason."""

import json

from apprentice.cli import main


def test_recognize_text_prints_one_json_line_per_text(capsys):
    texts = ["could you grab the sponge", "what time is it", "go to the right"]
    assert main(["recognize", *[a for t in texts for a in ("--text", t)]]) == 0
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["text"] for r in records] == texts
    assert all(set(r) == {"text", "class", "confidence", "reason"} for r in records)
    grab, time, sentence = records
    assert grab["class"] == "get sponge" and 0.5 <= grab["confidence"] < 1
    assert time["class"] is None and "question" in time["reason"]
    assert sentence["class"] == "go right" and sentence["confidence"] == 1.0


def test_recognize_needs_files_or_texts(capsys):
    assert main(["recognize"]) == 2
    assert "--text" in capsys.readouterr().err
