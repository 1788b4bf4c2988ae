"""Figures published in Cruz et al. (IJCNN 2015), used as defaults and printed beside ours."""

from __future__ import annotations

MICROPHONES = ("snowflake", "ub1", "digital", "headset", "pro1")
"""The paper's five microphones, in Table II's order."""

PLACEMENTS = ("normal", "1m")
"""Normal working position of the microphone, or 1 m away from the speaker."""

TABLE_II = {
    # microphone: {placement: (WER %, SER %)}
    "snowflake": {"normal": (0.0, 0.0), "1m": (0.877, 3.03)},
    "ub1": {"normal": (0.0, 0.0), "1m": (1.754, 6.061)},
    "digital": {"normal": (0.877, 3.03), "1m": (1.754, 6.061)},
    "headset": {"normal": (0.877, 3.03), "1m": (3.509, 12.121)},
    "pro1": {"normal": (11.404, 27.273), "1m": (14.912, 30.303)},
}
"""Table II: word and sentence error rates (%) of the paper's recogniser per microphone."""

INTERACTIVE_FEEDBACK_RATE = {("pro1", "1m"): 12.55, ("snowflake", "1m"): 17.45}
"""I = L x C x S_acc (%) as the paper reports it for the two IRL set-ups of Fig. 11."""

FEEDBACK_PROBABILITY = 0.2
CONSISTENCY = 0.9


def sentence_accuracy(microphone: str, placement: str) -> float:
    """S_acc = 1 - SER of Table II for a microphone and placement, with a clear error."""
    if microphone not in TABLE_II:
        raise ValueError(
            f"unknown microphone {microphone!r}; choose one of: {', '.join(MICROPHONES)}"
        )
    if placement not in PLACEMENTS:
        raise ValueError(f"unknown placement {placement!r}; choose one of: {', '.join(PLACEMENTS)}")
    return 1.0 - TABLE_II[microphone][placement][1] / 100.0
