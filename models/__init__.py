"""The project's data: robot and scene models, sentences, weights, microphones, the paper's figures."""

from pathlib import Path

MODELS_DIR = Path(__file__).resolve().parent
"""The installed ``models`` folder (``apprentice.models``): where every shipped file lives."""
