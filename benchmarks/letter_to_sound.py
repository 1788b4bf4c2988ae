"""How well our offline letter-to-sound rules pronounce words, measured against CMUdict.

    python benchmarks/letter_to_sound.py            # a few seconds

The rules only serve words CMUdict lacks (the recogniser's dictionary is CMUdict, so its
hypotheses rarely need them); this measures them on a random sample of CMUdict's own
alphabetic words: the phoneme error rate (Levenshtein distance over the reference length)
and the share of words pronounced exactly as CMUdict's first pronunciation.
"""

from __future__ import annotations

import argparse
import random

from calibration import print_calibration
from rapidfuzz.distance import Levenshtein

from apprentice.systems.speech.phonetic_matcher import phoneme_string
from apprentice.systems.speech.pronunciation import _cmudict, letter_to_sound, pronounce


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--words", type=int, default=5000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    print_calibration()
    words = sorted(w for w in _cmudict() if w.isalpha() and w.isascii())
    sample = random.Random(args.seed).sample(words, args.words)
    edits = length = exact = 0
    for word in sample:
        truth, guess = phoneme_string(pronounce(word)), phoneme_string(letter_to_sound(word))
        edits += Levenshtein.distance(truth, guess)
        length += len(truth)
        exact += truth == guess
    print(
        f"{args.words} CMUdict words: phoneme error rate {100 * edits / length:.1f} %, "
        f"words exactly right {100 * exact / args.words:.1f} %"
    )


if __name__ == "__main__":
    main()
